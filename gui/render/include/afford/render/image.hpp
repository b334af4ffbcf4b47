/// @file image.hpp
/// An 8-bit RGBA image in memory and its PNG encoding.
///
/// Thread safety: plain values and pure functions (writePng touches only its file).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace afford::render {

/// Row-major, top row first, 4 bytes (R, G, B, A) per pixel.
struct Image {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgba;

  Image() = default;
  /// Throws std::invalid_argument naming the size when width or height is not positive.
  Image(int width, int height);
  const std::uint8_t* pixel(int x, int y) const { return &rgba[4 * (std::size_t(y) * width + x)]; }
  std::uint8_t* pixel(int x, int y) { return &rgba[4 * (std::size_t(y) * width + x)]; }
};

/// Width and height parsed from "WxH" (e.g. "800x600"), each in [1, 8192]. Throws
/// std::invalid_argument quoting the text otherwise.
struct ImageSize {
  int width = 800;
  int height = 600;
};
ImageSize parseImageSize(const std::string& text);

/// The PNG file (8-bit RGBA, not interlaced) of a non-empty image. Rows are stored unfiltered
/// and deflated by zlib. Precondition: rgba.size() == 4 * width * height (asserted).
std::vector<std::uint8_t> encodePng(const Image& image);
/// Writes encodePng(image) to `path`. Throws std::invalid_argument naming the path when the
/// file cannot be opened or written.
void writePng(const Image& image, const std::string& path);

}  // namespace afford::render
