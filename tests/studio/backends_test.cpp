// The two viewport back-ends draw the same picture: afford-studio (OpenGL, QOpenGLWidget under
// an X server) and afford-studio-software (OSMesa) write their 3D view of the same project,
// window size and camera, and the images are compared pixel by pixel. Xvfb is started by the
// test (Mesa's GLX then renders on the CPU); without Xvfb, or when it cannot start, the test
// is skipped with the reason.
//
// The images and their difference are kept in AFFORD_BACKEND_IMAGES (a folder of the build
// tree): <scene>-opengl.png, <scene>-software.png, <scene>-difference.png (the per-pixel
// largest channel difference, amplified 4x, on black) and the three side by side.
#include <gtest/gtest.h>

#include <QImage>
#include <QPainter>
#include <QProcess>
#include <QStandardPaths>
#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string>

#include "studio_fixture.hpp"

namespace {

struct Difference {
  double meanAbsolute = 0.0;  ///< mean over pixels and RGB channels, in levels (0..255)
  int maxAbsolute = 0;        ///< largest channel difference
  double fractionOver = 0.0;  ///< pixels with a channel differing by more than the tolerance
  QImage image;               ///< per-pixel largest channel difference, x4
};

Difference compare(const QImage& a, const QImage& b, int tolerance) {
  Difference d;
  d.image = QImage(a.size(), QImage::Format_RGB32);
  const QImage ra = a.convertToFormat(QImage::Format_RGB32);
  const QImage rb = b.convertToFormat(QImage::Format_RGB32);
  double sum = 0.0;
  long over = 0;
  for (int y = 0; y < a.height(); ++y)
    for (int x = 0; x < a.width(); ++x) {
      const QRgb p = ra.pixel(x, y), q = rb.pixel(x, y);
      const int dr = std::abs(qRed(p) - qRed(q)), dg = std::abs(qGreen(p) - qGreen(q)),
                db = std::abs(qBlue(p) - qBlue(q));
      const int m = std::max({dr, dg, db});
      sum += dr + dg + db;
      d.maxAbsolute = std::max(d.maxAbsolute, m);
      over += m > tolerance;
      const int shown = std::min(255, 4 * m);
      d.image.setPixel(x, y, qRgb(shown, shown, shown));
    }
  const double n = double(a.width()) * a.height();
  d.meanAbsolute = sum / (3.0 * n);
  d.fractionOver = over / n;
  return d;
}

int run(const QString& program, const QStringList& args, const std::string& display,
        QString& output) {
  QProcess p;
  QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
  env.insert("DISPLAY", QString::fromStdString(display));
  env.insert("QT_QPA_PLATFORM", "xcb");
  env.remove("WAYLAND_DISPLAY");
  p.setProcessEnvironment(env);
  p.setProcessChannelMode(QProcess::MergedChannels);
  p.start(program, args);
  p.waitForFinished(120000);
  output = QString::fromLocal8Bit(p.readAll());
  return p.exitStatus() == QProcess::NormalExit ? p.exitCode() : -1;
}

class ViewportBackends : public ::testing::TestWithParam<const char*> {
 protected:
  void SetUp() override {
    dir_ = fs::path(testing::TempDir()) / ("backends-" + std::string(GetParam()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    images_ = fs::path(AFFORD_BACKEND_IMAGES);
    fs::create_directories(images_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_, images_;
};

TEST_P(ViewportBackends, OpenGlAndSoftwareDrawTheSamePicture) {
  XServer x;
  if (const std::string why = x.start(); !why.empty())
    GTEST_SKIP() << "no X server for the OpenGL back-end: " << why;
  const std::string scene = GetParam();
  const fs::path project = dir_ / (scene + ".afford");
  afford::storage::writeProject(afford::exampleCell(scene), afford::SolveSettings(),
                                project.string(), false);

  const fs::path gl = images_ / (scene + "-opengl.png");
  const fs::path sw = images_ / (scene + "-software.png");
  fs::remove(gl), fs::remove(sw);
  QString output;
  ASSERT_EQ(run(AFFORD_STUDIO,
                {QString::fromStdString(project.string()), "--view-image",
                 QString::fromStdString(gl.string())},
                x.display(), output),
            0)
      << output.toStdString();
  // The OpenGL build kept OpenGL (it hands over to software only without an OpenGL context).
  ASSERT_TRUE(output.contains("viewport: OpenGL")) << output.toStdString();
  ASSERT_EQ(run(AFFORD_STUDIO_SOFTWARE,
                {QString::fromStdString(project.string()), "--view-image",
                 QString::fromStdString(sw.string())},
                x.display(), output),
            0)
      << output.toStdString();
  ASSERT_TRUE(output.contains("software (OSMesa)")) << output.toStdString();

  const QImage a(QString::fromStdString(gl.string())), b(QString::fromStdString(sw.string()));
  ASSERT_FALSE(a.isNull());
  ASSERT_FALSE(b.isNull());
  ASSERT_EQ(a.size(), b.size()) << "the two windows' 3D views differ in size";
  // Rasterization rules of the two Mesa drivers differ along edges (a pixel more or less of a
  // line or silhouette); colours must agree everywhere else.
  constexpr int kTolerance = 40;
  const Difference d = compare(a, b, kTolerance);
  ASSERT_TRUE(
      d.image.save(QString::fromStdString((images_ / (scene + "-difference.png")).string())));
  // For the record: OpenGL | software | difference, side by side.
  QImage sideBySide(3 * a.width(), a.height(), QImage::Format_RGB32);
  {
    QPainter painter(&sideBySide);
    painter.drawImage(0, 0, a);
    painter.drawImage(a.width(), 0, b);
    painter.drawImage(2 * a.width(), 0, d.image);
  }
  ASSERT_TRUE(
      sideBySide.save(QString::fromStdString((images_ / (scene + "-side-by-side.png")).string())));
  keepScreenshot(sideBySide, "backends-" + scene + ".png");
  std::printf("%s: %dx%d, mean |difference| %.3f levels, max %d, %.3f %% of pixels over %d\n",
              scene.c_str(), a.width(), a.height(), d.meanAbsolute, d.maxAbsolute,
              100.0 * d.fractionOver, kTolerance);
  EXPECT_LT(d.meanAbsolute, 1.0);
  EXPECT_LT(d.fractionOver, 0.005);
}

// Overlays on each: gripper and handle frames, approach axes and clearance spheres, contact
// surfaces, the goal ghost (translucent: blending), several objects.
INSTANTIATE_TEST_SUITE_P(Examples, ViewportBackends,
                         ::testing::Values("pick-place", "swap", "stack", "handover"),
                         [](const auto& info) {
                           std::string name = info.param;
                           std::replace(name.begin(), name.end(), '-', '_');
                           return name;
                         });

}  // namespace
