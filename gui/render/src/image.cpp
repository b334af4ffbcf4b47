// PNG encoding with zlib rather than osgDB's png plugin: the plugin is found at run time
// through osgDB's library path (a missing or misplaced osgdb_png only shows as a null result
// and a notify message), while this encoder is ~60 lines, has no run-time lookup and is
// tested byte for byte (tests/render). zlib gives deflate and the CRC-32 PNG requires.
#include "afford/render/image.hpp"

#include <zlib.h>

#include <cassert>
#include <charconv>
#include <fstream>
#include <stdexcept>

namespace afford::render {
namespace {

constexpr int kMaxSide = 8192;

void appendBigEndian(std::vector<std::uint8_t>& out, std::uint32_t v) {
  for (int shift = 24; shift >= 0; shift -= 8) out.push_back(std::uint8_t(v >> shift));
}

// length, type, data, CRC-32 of type and data.
void appendChunk(std::vector<std::uint8_t>& out, const char type[4],
                 const std::vector<std::uint8_t>& data) {
  appendBigEndian(out, std::uint32_t(data.size()));
  const std::size_t typeAt = out.size();
  out.insert(out.end(), type, type + 4);
  out.insert(out.end(), data.begin(), data.end());
  const uLong crc = crc32(0L, out.data() + typeAt, uInt(4 + data.size()));
  appendBigEndian(out, std::uint32_t(crc));
}

}  // namespace

Image::Image(int w, int h) : width(w), height(h) {
  if (w <= 0 || h <= 0)
    throw std::invalid_argument("image size " + std::to_string(w) + "x" + std::to_string(h) +
                                ": width and height must be positive");
  rgba.assign(4 * std::size_t(w) * std::size_t(h), 0);
}

ImageSize parseImageSize(const std::string& text) {
  const auto bad = [&](const char* why) {
    return std::invalid_argument("size '" + text + "': " + why +
                                 " (expected WIDTHxHEIGHT, e.g. 800x600, each in [1, " +
                                 std::to_string(kMaxSide) + "])");
  };
  const std::size_t x = text.find('x');
  if (x == std::string::npos || x == 0 || x + 1 >= text.size())
    throw bad("no 'x' between two numbers");
  ImageSize size;
  const char* begin = text.data();
  const char* end = text.data() + text.size();
  auto [p, ec] = std::from_chars(begin, begin + x, size.width);
  if (ec != std::errc() || p != begin + x) throw bad("the width is not a whole number");
  auto [q, ec2] = std::from_chars(begin + x + 1, end, size.height);
  if (ec2 != std::errc() || q != end) throw bad("the height is not a whole number");
  if (size.width < 1 || size.width > kMaxSide || size.height < 1 || size.height > kMaxSide)
    throw bad("out of range");
  return size;
}

std::vector<std::uint8_t> encodePng(const Image& image) {
  assert(image.width > 0 && image.height > 0);
  assert(image.rgba.size() == 4 * std::size_t(image.width) * std::size_t(image.height));
  std::vector<std::uint8_t> out = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};

  std::vector<std::uint8_t> header;
  appendBigEndian(header, std::uint32_t(image.width));
  appendBigEndian(header, std::uint32_t(image.height));
  // bit depth 8, colour type 6 (RGBA), deflate, adaptive filtering method 0, no interlace
  header.insert(header.end(), {8, 6, 0, 0, 0});
  appendChunk(out, "IHDR", header);

  // Every scanline starts with its filter type; 0 (None) throughout.
  const std::size_t stride = 4 * std::size_t(image.width);
  std::vector<std::uint8_t> raw;
  raw.reserve((stride + 1) * image.height);
  for (int y = 0; y < image.height; ++y) {
    raw.push_back(0);
    raw.insert(raw.end(), image.rgba.begin() + y * stride, image.rgba.begin() + (y + 1) * stride);
  }
  uLongf packedSize = compressBound(uLong(raw.size()));
  std::vector<std::uint8_t> packed(packedSize);
  const int status =
      compress2(packed.data(), &packedSize, raw.data(), uLong(raw.size()), Z_DEFAULT_COMPRESSION);
  if (status != Z_OK) throw std::runtime_error("encodePng: zlib compress2 failed");
  packed.resize(packedSize);
  appendChunk(out, "IDAT", packed);
  appendChunk(out, "IEND", {});
  return out;
}

void writePng(const Image& image, const std::string& path) {
  const std::vector<std::uint8_t> bytes = encodePng(image);
  std::ofstream file(path, std::ios::binary | std::ios::trunc);
  if (!file) throw std::invalid_argument("output '" + path + "': cannot open the file for writing");
  file.write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
  file.close();
  if (!file) throw std::invalid_argument("output '" + path + "': writing failed");
}

}  // namespace afford::render
