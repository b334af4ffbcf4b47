// afford-studio [FILE] [--screenshot OUT.png [--run N] [--time T] [--panel NAME]]
//               [--view-image OUT.png] [--viewport opengl|software]
//
// The graphical workbench. Built twice from this file (app/CMakeLists.txt): afford-studio with
// the OpenGL viewport and afford-studio-software with the OSMesa one. The OpenGL build checks
// at start whether the platform can give it an OpenGL context and, when not (the offscreen
// platform, no display), replaces itself with the software build, same arguments.
//
// The command line is read before any QApplication exists, so --help and bad arguments work
// without a display. In screenshot mode the window never opens a modal dialog: an error is
// printed and the exit status is 2 (bad input) or 1 (the picture could not be written).
#include <unistd.h>

#include <QApplication>
#include <QCommandLineParser>
#include <QOffscreenSurface>
#include <QOpenGLContext>
#include <QTimer>
#include <cstdio>
#include <optional>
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

struct Options {
  std::optional<QString> file;
  std::optional<QString> screenshot, viewImage;
  std::optional<qint64> run;
  std::optional<double> time;
  std::optional<QString> panel;
  QString viewport;
};

void fail(const QString& message) {
  std::fprintf(stderr, "afford-studio: %s\n", message.toLocal8Bit().constData());
}

// Parses argv; nullopt with the exit status in `status` when the process is to end (help,
// version, bad arguments).
std::optional<Options> parse(int argc, char** argv, int& status) {
  QStringList arguments;
  for (int i = 0; i < argc; ++i) arguments << QString::fromLocal8Bit(argv[i]);
  QCommandLineParser parser;
  parser.setApplicationDescription(
      "Afford Studio: manipulation planning workbench.\n"
      "Without a display, run it with QT_QPA_PLATFORM=offscreen (software viewport).");
  const QCommandLineOption help({"h", "help"}, "Show this help and exit.");
  parser.addOption(help);
  parser.addPositionalArgument("file", "Project file (.afford) to open");
  const QCommandLineOption screenshot(
      "screenshot", "Open FILE, write a picture of the window to OUT.png and exit", "OUT.png");
  const QCommandLineOption viewImage(
      "view-image", "Open FILE, write a picture of the 3D view alone to OUT.png and exit",
      "OUT.png");
  const QCommandLineOption run("run", "With a picture: show run N (default: the latest run)", "N");
  const QCommandLineOption time("time",
                                "With a picture: the run's configuration at T seconds "
                                "(default 0)",
                                "T");
  const QCommandLineOption panel("panel",
                                 "With a picture: the panel in front in the right dock: graph, "
                                 "task, solve or runs",
                                 "NAME");
  const QCommandLineOption viewport("viewport",
                                    "Viewport back-end: opengl (default when available) or "
                                    "software (OSMesa)",
                                    "BACKEND");
  for (const auto* o : {&screenshot, &viewImage, &run, &time, &panel, &viewport})
    parser.addOption(*o);
  status = 2;
  if (!parser.parse(arguments)) {
    fail(parser.errorText() + " (see --help)");
    return std::nullopt;
  }
  if (parser.isSet(help)) {
    // No application object exists yet to name the executable.
    std::fputs(
        parser.helpText().replace("<executable_name>", "afford-studio").toLocal8Bit().constData(),
        stdout);
    status = 0;
    return std::nullopt;
  }
  Options o;
  if (parser.positionalArguments().size() > 1) {
    fail("one project file at most, got " + parser.positionalArguments().join(' '));
    return std::nullopt;
  }
  if (!parser.positionalArguments().isEmpty()) o.file = parser.positionalArguments().front();
  if (parser.isSet(screenshot)) o.screenshot = parser.value(screenshot);
  if (parser.isSet(viewImage)) o.viewImage = parser.value(viewImage);
  const bool picture = o.screenshot || o.viewImage;
  for (const auto* needsPicture : {&run, &time, &panel})
    if (parser.isSet(*needsPicture) && !picture) {
      fail("--" + needsPicture->names().front() + " is for --screenshot or --view-image");
      return std::nullopt;
    }
  if (picture && !o.file) {
    fail("--screenshot and --view-image need a project file");
    return std::nullopt;
  }
  if (parser.isSet(run)) {
    bool ok = false;
    o.run = parser.value(run).toLongLong(&ok);
    if (!ok || *o.run < 1) {
      fail("--run " + parser.value(run) + ": expected a run number (1, 2, ...)");
      return std::nullopt;
    }
  }
  if (parser.isSet(time)) {
    bool ok = false;
    o.time = parser.value(time).toDouble(&ok);
    if (!ok || !(*o.time >= 0.0)) {
      fail("--time " + parser.value(time) + ": expected seconds >= 0");
      return std::nullopt;
    }
  }
  if (parser.isSet(panel)) {
    o.panel = parser.value(panel);
    if (!QStringList{"graph", "task", "solve", "runs"}.contains(*o.panel)) {
      fail("--panel " + *o.panel + ": expected graph, task, solve or runs");
      return std::nullopt;
    }
  }
  o.viewport = parser.value(viewport);
  if (!o.viewport.isEmpty() && o.viewport != "opengl" && o.viewport != "software") {
    fail("--viewport " + o.viewport + ": expected opengl or software");
    return std::nullopt;
  }
  return o;
}

// Sets the window up as the options ask; false (error printed) for a run or panel that is not
// there.
bool showRequested(afford::gui::MainWindow& window, const Options& o) {
  if (o.run && !window.showRun(*o.run)) {
    fail("--run " + QString::number(*o.run) + ": the project has no such run (" + window.runList() +
         ")");
    return false;
  }
  if (o.time && !window.showRunAt(*o.time)) {
    fail(
        "--time: no run with a trajectory is shown (solve first, or pick a solved run with "
        "--run)");
    return false;
  }
  if (o.panel) window.raisePanel(*o.panel);
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  int status = 0;
  const std::optional<Options> options = parse(argc, argv, status);
  if (!options) return status;
  if (qEnvironmentVariableIsEmpty("QT_QPA_PLATFORM") && qEnvironmentVariableIsEmpty("DISPLAY") &&
      qEnvironmentVariableIsEmpty("WAYLAND_DISPLAY")) {
    if (!options->screenshot && !options->viewImage) {
      fail(
          "no display (DISPLAY and WAYLAND_DISPLAY are unset): run it on a desktop, under "
          "xvfb-run, or with --screenshot / --view-image to write a picture without one");
      return 2;
    }
    qputenv("QT_QPA_PLATFORM", "offscreen");  // a picture needs no display
  }

  QApplication app(argc, argv);
  QApplication::setOrganizationName("Afford");
  QApplication::setApplicationName("afford-studio");

  using afford::gui::ViewportBackend;
  if (afford::gui::viewportBackend() == ViewportBackend::OpenGL &&
      (options->viewport == "software" || !openGlAvailable())) {
    execSoftwareBuild(argc, argv);
    return 1;
  }

  afford::gui::MainWindow window;
  const bool picture = options->screenshot || options->viewImage;
  window.setInteractive(!picture);
  window.show();
  // The window printed why (not interactive: no dialog).
  if (options->file && !window.openFile(*options->file) && picture) return 2;
  if (picture) {
    if (!showRequested(window, *options)) return 2;
    QTimer::singleShot(0, &window, [&window, &options] {
      bool written = true;
      if (options->screenshot) {
        const bool ok = window.grab().save(*options->screenshot, "PNG");
        std::fprintf(stderr, "afford-studio: %s %s (viewport: %s)\n",
                     ok ? "wrote" : "could not write",
                     options->screenshot->toLocal8Bit().constData(),
                     afford::gui::toString(window.viewport()->backend()));
        written = written && ok;
      }
      if (options->viewImage) {
        const bool ok = window.saveViewportImage(*options->viewImage);
        std::fprintf(stderr, "afford-studio: %s %s (viewport: %s)\n",
                     ok ? "wrote" : "could not write",
                     options->viewImage->toLocal8Bit().constData(),
                     afford::gui::toString(window.viewport()->backend()));
        written = written && ok;
      }
      QApplication::exit(written ? 0 : 1);
    });
  }
  return app.exec();
}
