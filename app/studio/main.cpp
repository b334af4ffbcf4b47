// afford-studio [FILE] [--screenshot OUT.png] [--viewport opengl|software]
//
// The graphical workbench. Built twice from this file (app/CMakeLists.txt): afford-studio with
// the OpenGL viewport and afford-studio-software with the OSMesa one. The OpenGL build checks
// at start whether the platform can give it an OpenGL context and, when not (the offscreen
// platform, no display), replaces itself with the software build, same arguments.
#include <unistd.h>

#include <QApplication>
#include <QCommandLineParser>
#include <QDir>
#include <QOffscreenSurface>
#include <QOpenGLContext>
#include <QTimer>
#include <cstdio>
#include <vector>

#include "afford/gui/main_window.hpp"
#include "afford/gui/viewport.hpp"

namespace {

bool openGlAvailable() {
  QOffscreenSurface surface;
  surface.create();
  QOpenGLContext context;
  return surface.isValid() && context.create() && context.makeCurrent(&surface);
}

// Replaces this process with the software build beside it; returns only when that fails.
void execSoftwareBuild(int argc, char** argv) {
  const QByteArray self = QCoreApplication::applicationDirPath().toLocal8Bit();
  const QByteArray software = self + "/afford-studio-software";
  std::vector<char*> args(argv, argv + argc);
  args[0] = const_cast<char*>(software.constData());
  args.push_back(nullptr);
  ::execv(software.constData(), args.data());
  std::perror(("afford-studio: cannot start " + software.toStdString()).c_str());
}

}  // namespace

int main(int argc, char** argv) {
  QApplication app(argc, argv);
  QApplication::setOrganizationName("Afford");
  QApplication::setApplicationName("afford-studio");
  QCommandLineParser parser;
  parser.setApplicationDescription("Afford Studio: manipulation planning workbench");
  parser.addHelpOption();
  parser.addPositionalArgument("file", "Project file (.afford) to open");
  const QCommandLineOption screenshot(
      "screenshot", "Open FILE, write a picture of the window to OUT.png and exit", "OUT.png");
  const QCommandLineOption viewport("viewport",
                                    "Viewport back-end: opengl (default when available) or "
                                    "software (OSMesa)",
                                    "BACKEND");
  parser.addOption(screenshot);
  parser.addOption(viewport);
  parser.process(app);

  using afford::gui::ViewportBackend;
  if (afford::gui::viewportBackend() == ViewportBackend::OpenGL &&
      (parser.value(viewport) == "software" || !openGlAvailable())) {
    execSoftwareBuild(argc, argv);
    return 1;
  }

  afford::gui::MainWindow window;
  window.show();
  if (!parser.positionalArguments().isEmpty())
    window.openFile(parser.positionalArguments().front());
  if (parser.isSet(screenshot)) {
    const QString out = parser.value(screenshot);
    QTimer::singleShot(0, &window, [&window, out] {
      const bool written = window.grab().save(out, "PNG");
      std::fprintf(stderr, "afford-studio: %s %s (viewport: %s)\n",
                   written ? "wrote" : "could not write", out.toLocal8Bit().constData(),
                   afford::gui::toString(window.viewport()->backend()));
      QApplication::exit(written ? 0 : 2);
    });
  }
  return app.exec();
}
