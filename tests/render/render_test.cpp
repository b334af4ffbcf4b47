// afford::render with the real OSMesa renderer (no display): what the images contain, the PNG
// bytes, contact sheets and the errors for bad input.
#include <gtest/gtest.h>
#include <zlib.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <set>

#include "afford/cell/examples.hpp"
#include "afford/io/urdf.hpp"
#include "afford/model/builder.hpp"
#include "afford/render/camera.hpp"
#include "afford/render/image.hpp"
#include "afford/render/offscreen_renderer.hpp"
#include "afford/render/scene.hpp"
#include "afford/render/snapshot.hpp"
#include "test_support.hpp"

namespace afford::render {
namespace {

const Cell& pickPlace() {
  static const Cell cell = buildCell(exampleCell("pick-place"), ImportOptions());
  return cell;
}

std::array<std::uint8_t, 4> bytesOf(const Colour& c) {
  std::array<std::uint8_t, 4> out;
  for (int k = 0; k < 4; ++k) out[k] = std::uint8_t(std::lround(255.0 * c[k]));
  return out;
}

bool isBackground(const Image& image, int x, int y, const Colour& background) {
  const auto bg = bytesOf(background);
  const std::uint8_t* p = image.pixel(x, y);
  for (int k = 0; k < 3; ++k)
    if (std::abs(int(p[k]) - int(bg[k])) > 1) return false;
  return true;
}

/// Fraction of pixels in [x0, x1) x [y0, y1) that differ from the background.
double foregroundFraction(const Image& image, const Colour& background, int x0, int y0, int x1,
                          int y1) {
  long count = 0;
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) count += !isBackground(image, x, y, background);
  return double(count) / (double(x1 - x0) * (y1 - y0));
}

std::string readFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

std::uint32_t bigEndian(const std::string& s, std::size_t at) {
  return std::uint32_t(std::uint8_t(s[at])) << 24 | std::uint32_t(std::uint8_t(s[at + 1])) << 16 |
         std::uint32_t(std::uint8_t(s[at + 2])) << 8 | std::uint32_t(std::uint8_t(s[at + 3]));
}

/// Decodes a PNG as encodePng writes it (RGBA 8, filter 0 rows), checking the signature and
/// every chunk's CRC on the way. Fails the test and returns an empty image otherwise.
Image decodeOurPng(const std::string& png) {
  static const std::string signature("\x89PNG\r\n\x1a\n", 8);
  EXPECT_EQ(png.substr(0, 8), signature);
  Image image;
  std::string idat;
  std::size_t at = 8;
  bool ended = false;
  while (at + 12 <= png.size() && !ended) {
    const std::uint32_t length = bigEndian(png, at);
    const std::string type = png.substr(at + 4, 4);
    const std::string data = png.substr(at + 8, length);
    const uLong crc = crc32(0L, reinterpret_cast<const Bytef*>(png.data() + at + 4), 4 + length);
    EXPECT_EQ(bigEndian(png, at + 8 + length), std::uint32_t(crc)) << "CRC of chunk " << type;
    if (type == "IHDR") {
      image.width = int(bigEndian(data, 0));
      image.height = int(bigEndian(data, 4));
      EXPECT_EQ(data.substr(8), std::string("\x08\x06\x00\x00\x00", 5));
    } else if (type == "IDAT") {
      idat += data;
    } else if (type == "IEND") {
      ended = true;
    }
    at += 12 + length;
  }
  EXPECT_TRUE(ended);
  EXPECT_EQ(at, png.size());
  const std::size_t stride = 4 * std::size_t(image.width);
  std::vector<std::uint8_t> raw((stride + 1) * image.height);
  uLongf rawSize = raw.size();
  EXPECT_EQ(uncompress(raw.data(), &rawSize, reinterpret_cast<const Bytef*>(idat.data()),
                       uLong(idat.size())),
            Z_OK);
  EXPECT_EQ(rawSize, raw.size());
  image.rgba.clear();
  for (int y = 0; y < image.height; ++y) {
    EXPECT_EQ(raw[y * (stride + 1)], 0) << "filter of row " << y;
    image.rgba.insert(image.rgba.end(), raw.begin() + y * (stride + 1) + 1,
                      raw.begin() + (y + 1) * (stride + 1));
  }
  return image;
}

/// One free box of the given size, its centre at the origin.
std::shared_ptr<const Model> boxModel(const Vector3& size) {
  RobotDescription robot;
  robot.name = "box";
  robot.rootLink = "base";
  robot.links.push_back(test::boxLink("base", size));
  PartOptions options;
  options.kind = PartKind::Object;
  return ModelBuilder().add("box", robot, nullptr, options).build();
}

TEST(Render, PickPlaceShowsTheCellInTheMiddleAndBackgroundAtTheBorder) {
  SnapshotOptions options;
  options.render.width = 320;
  options.render.height = 240;
  const Image image = renderSnapshot(pickPlace().model, pickPlace().initialConfiguration, options);
  ASSERT_EQ(image.width, 320);
  ASSERT_EQ(image.height, 240);
  const Colour& bg = options.render.background;
  // The cell fills the middle of the picture...
  const double centre = foregroundFraction(image, bg, 80, 60, 240, 180);
  EXPECT_GT(centre, 0.25) << "central region is mostly background: nothing rendered?";
  // ... and the fit leaves a frame of background around it (margin 5 % on each side).
  long borderPixels = 0, borderForeground = 0;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) {
      if (x >= 6 && x < image.width - 6 && y >= 6 && y < image.height - 6) continue;
      ++borderPixels;
      borderForeground += !isBackground(image, x, y, bg);
    }
  EXPECT_LT(double(borderForeground) / borderPixels, 0.05);
  // Shaded, not flat: more than a handful of distinct colours.
  std::set<std::uint32_t> colours;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) {
      const std::uint8_t* p = image.pixel(x, y);
      colours.insert(std::uint32_t(p[0]) << 16 | std::uint32_t(p[1]) << 8 | p[2]);
    }
  EXPECT_GT(colours.size(), 20u);
}

TEST(Render, AnotherArmConfigurationGivesAnotherImage) {
  const Cell& cell = pickPlace();
  Scene scene(cell.model, cell.initialConfiguration);
  OffscreenRenderer renderer(RenderOptions{200, 150});
  const Camera camera = fitCamera(scene.bounds(), 200.0 / 150.0);
  const Image before = renderer.render(*scene.root(), camera);
  Vector q = cell.initialConfiguration;
  const Joint& pan = cell.model->joints[cell.model->jointIndex("arm/shoulder_pan_joint")];
  const Joint& lift = cell.model->joints[cell.model->jointIndex("arm/shoulder_lift_joint")];
  q[pan.idxQ] += 1.5;
  q[lift.idxQ] -= 0.8;
  scene.setConfiguration(q);
  const Image after = renderer.render(*scene.root(), camera);
  long differing = 0;
  for (std::size_t i = 0; i < before.rgba.size(); i += 4)
    differing += before.rgba[i] != after.rgba[i] || before.rgba[i + 1] != after.rgba[i + 1] ||
                 before.rgba[i + 2] != after.rgba[i + 2];
  EXPECT_GT(differing, 200 * 150 / 50) << "moving the arm changed almost no pixel";
  // Same configuration, same image: the update only moved transforms.
  scene.setConfiguration(cell.initialConfiguration);
  EXPECT_EQ(renderer.render(*scene.root(), camera).rgba, before.rgba);
}

TEST(Render, BoxSeenFromTheTopCoversItsProjectedRectangle) {
  // 0.4 x 0.2 x 0.1 box under an orthographic camera of half height 0.5 m over 200 x 200
  // pixels: 200 px per metre, so an 80 x 40 px rectangle centred in the image.
  Scene scene(boxModel(Vector3(0.4, 0.2, 0.1)), Vector::Zero(0));
  RenderOptions options{200, 200};
  OffscreenRenderer renderer(options);
  Camera top;
  top.eye = Vector3(0, 0, 3);
  top.target = Vector3::Zero();
  top.up = Vector3::UnitY();
  top.projection = Projection::Orthographic;
  top.orthoHalfHeight = 0.5;
  const Image image = renderer.render(*scene.root(), top);
  int xMin = image.width, xMax = -1, yMin = image.height, yMax = -1;
  long count = 0;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x)
      if (!isBackground(image, x, y, options.background)) {
        ++count;
        xMin = std::min(xMin, x), xMax = std::max(xMax, x);
        yMin = std::min(yMin, y), yMax = std::max(yMax, y);
      }
  EXPECT_NEAR(double(count), 80.0 * 40.0, 0.06 * 80 * 40);
  EXPECT_NEAR(xMin, 60, 1.5);
  EXPECT_NEAR(xMax, 139, 1.5);
  EXPECT_NEAR(yMin, 80, 1.5);
  EXPECT_NEAR(yMax, 119, 1.5);

  // The fitted top view puts the same box at the full usable width (margin 5 % per side).
  CameraFit fit;
  fit.view = View::Top;
  fit.projection = Projection::Orthographic;
  const Image fitted = renderer.render(*scene.root(), fitCamera(scene.bounds(), 1.0, fit));
  int left = fitted.width, right = -1;
  for (int x = 0; x < fitted.width; ++x)
    if (!isBackground(fitted, x, fitted.height / 2, options.background)) {
      left = std::min(left, x);
      right = std::max(right, x);
    }
  EXPECT_NEAR(right - left + 1, 0.9 * 200, 2.0);
}

TEST(Render, PngDecodesBackToTheSameImage) {
  SnapshotOptions options;
  options.render.width = 96;
  options.render.height = 64;
  options.render.supersampling = 2;
  const Image image = renderSnapshot(pickPlace().model, pickPlace().initialConfiguration, options);
  const auto path = std::filesystem::temp_directory_path() / "afford-render-test.png";
  writePng(image, path.string());
  const Image decoded = decodeOurPng(readFile(path));
  EXPECT_EQ(decoded.width, 96);
  EXPECT_EQ(decoded.height, 64);
  EXPECT_EQ(decoded.rgba, image.rgba);
  std::filesystem::remove(path);
}

TEST(Render, ContactSheetHasOneNonEmptyTilePerFrame) {
  const Cell& cell = pickPlace();
  const Joint& pan = cell.model->joints[cell.model->jointIndex("arm/shoulder_pan_joint")];
  std::vector<TrajectoryFrame> frames;
  for (int i = 0; i < 5; ++i) {
    Vector q = cell.initialConfiguration;
    q[pan.idxQ] += 0.3 * i;
    frames.push_back({q, "t=" + std::to_string(i) + " s"});
  }
  ContactSheetOptions options;
  options.tileWidth = 120;
  options.tileHeight = 90;
  options.spacing = 4;
  const Image sheet = renderContactSheet(cell.model, frames, options);
  // ceil(sqrt(5)) = 3 columns, 2 rows.
  EXPECT_EQ(sheet.width, 3 * (120 + 4) + 4);
  EXPECT_EQ(sheet.height, 2 * (90 + 4) + 4);
  for (int i = 0; i < 6; ++i) {
    const int x0 = 4 + (i % 3) * 124, y0 = 4 + (i / 3) * 94;
    const double inner =
        foregroundFraction(sheet, options.tileBackground, x0 + 30, y0 + 25, x0 + 90, y0 + 65);
    if (i < 5)
      EXPECT_GT(inner, 0.15) << "tile " << i << " is empty";
    else  // no sixth frame: the sheet's own background
      EXPECT_EQ(foregroundFraction(sheet, options.sheetBackground, x0, y0, x0 + 120, y0 + 90), 0.0);
  }
}

TEST(Render, OverlaysAndGhostAddToTheImage) {
  const Cell& cell = pickPlace();
  SnapshotOptions plain;
  plain.render.width = 160;
  plain.render.height = 120;
  SnapshotOptions annotated = plain;
  annotated.scene.showFrames = true;
  annotated.scene.showContacts = true;
  Vector goal = cell.initialConfiguration;
  goal[cell.model->joints[cell.model->jointIndex("arm/shoulder_pan_joint")].idxQ] += 1.0;
  annotated.scene.ghostConfiguration = goal;
  const Image a = renderSnapshot(cell.model, cell.initialConfiguration, plain);
  const Image b = renderSnapshot(cell.model, cell.initialConfiguration, annotated);
  EXPECT_NE(a.rgba, b.rgba);
  Scene scene(cell.model, cell.initialConfiguration, annotated.scene);
  EXPECT_TRUE(scene.hasGhost());
  EXPECT_NO_THROW(scene.setGhostConfiguration(cell.initialConfiguration));
}

TEST(Render, BadArgumentsThrowNamingTheValue) {
  const Cell& cell = pickPlace();
  const auto message = [](auto&& f) {
    try {
      f();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("(no std::invalid_argument)");
  };
  EXPECT_NE(message([] {
              OffscreenRenderer r(RenderOptions{0, 100});
            }).find("0x100"),
            std::string::npos);
  EXPECT_NE(message([] {
              RenderOptions o;
              o.supersampling = 9;
              OffscreenRenderer r(o);
            }).find("9"),
            std::string::npos);
  Vector nan = cell.initialConfiguration;
  nan[3] = std::numeric_limits<double>::quiet_NaN();
  const std::string nanMessage = message([&] { Scene s(cell.model, nan); });
  EXPECT_NE(nanMessage.find("configuration[3]"), std::string::npos) << nanMessage;
  EXPECT_NE(nanMessage.find("nan"), std::string::npos) << nanMessage;
  const std::string sizeMessage = message([&] { Scene s(cell.model, Vector::Zero(3)); });
  EXPECT_NE(sizeMessage.find("3 values"), std::string::npos) << sizeMessage;
  EXPECT_NE(sizeMessage.find(std::to_string(cell.model->nq)), std::string::npos) << sizeMessage;
  Scene scene(cell.model, cell.initialConfiguration);
  EXPECT_NE(message([&] { scene.setConfiguration(Vector::Zero(1)); }).find("1 values"),
            std::string::npos);
  EXPECT_NE(message([&] { scene.setGhostConfiguration(cell.initialConfiguration); }).find("ghost"),
            std::string::npos);
  EXPECT_NE(message([] { parseImageSize("800by600"); }).find("800by600"), std::string::npos);
  EXPECT_NE(message([] { parseImageSize("0x600"); }).find("0x600"), std::string::npos);
  EXPECT_NE(message([] { parseImageSize("800x"); }).find("800x"), std::string::npos);
  EXPECT_EQ(parseImageSize("640x480").width, 640);
  EXPECT_EQ(parseImageSize("640x480").height, 480);
  EXPECT_NE(message([] { parseView("diagonal"); }).find("diagonal"), std::string::npos);
  EXPECT_NE(message([] { fitCamera(AxisAlignedBox(), 1.0); }).find("empty"), std::string::npos);
  EXPECT_NE(message([&] { fitCamera(scene.bounds(), 0.0); }).find("aspect"), std::string::npos);
  EXPECT_NE(message([&] { renderContactSheet(cell.model, {}); }).find("no frames"),
            std::string::npos);
  EXPECT_NE(message([&] {
              renderContactSheet(
                  cell.model, {{cell.initialConfiguration, "start"}, {Vector::Zero(2), "broken"}});
            }).find("frame 1 (broken)"),
            std::string::npos);
  EXPECT_NE(message([] {
              writePng(Image(2, 2), "/nonexistent-dir/x.png");
            }).find("/nonexistent-dir/x.png"),
            std::string::npos);
  OffscreenRenderer renderer(RenderOptions{16, 16});
  Camera degenerate;
  degenerate.target = degenerate.eye;
  EXPECT_NE(message([&] { renderer.render(*scene.root(), degenerate); }).find("coincide"),
            std::string::npos);
}

TEST(Render, UsesMesaThroughOsMesa) {
  OffscreenRenderer renderer(RenderOptions{8, 8});
  EXPECT_FALSE(renderer.glRenderer().empty());
}

}  // namespace
}  // namespace afford::render
