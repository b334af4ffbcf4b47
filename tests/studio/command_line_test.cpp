// afford-studio as a command: help and bad arguments without any display, pictures of a run at
// a time with a panel in front, and errors that exit instead of waiting on a dialog.
#include "studio_fixture.hpp"

namespace {

struct Result {
  int status = -1;
  QString output;
  bool finished = false;
};

// Runs afford-studio with `env` changes; `unset` removes variables (no display at all).
Result runStudio(const QStringList& args, const QStringList& unset,
                 const std::map<QString, QString>& set = {}) {
  QProcess p;
  QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
  for (const QString& name : unset) env.remove(name);
  for (const auto& [name, value] : set) env.insert(name, value);
  p.setProcessEnvironment(env);
  p.setProcessChannelMode(QProcess::MergedChannels);
  p.start(AFFORD_STUDIO, args);
  Result r;
  // A bound on a hang (the old modal dialog), not a timing claim.
  r.finished = p.waitForFinished(60000);
  if (!r.finished) p.kill(), p.waitForFinished(5000);
  r.output = QString::fromLocal8Bit(p.readAll());
  r.status = p.exitStatus() == QProcess::NormalExit ? p.exitCode() : -1;
  return r;
}

const QStringList kNoDisplay{"DISPLAY", "WAYLAND_DISPLAY", "QT_QPA_PLATFORM"};

TEST(StudioCommandLine, HelpWorksWithoutADisplay) {
  const Result r = runStudio({"--help"}, kNoDisplay);
  ASSERT_TRUE(r.finished);
  EXPECT_EQ(r.status, 0) << r.output.toStdString();
  for (const char* option : {"--screenshot", "--view-image", "--run", "--time", "--panel"})
    EXPECT_TRUE(r.output.contains(option)) << option << " missing from\n" << r.output.toStdString();
}

TEST(StudioCommandLine, BadArgumentsExitTwoNamingTheValue) {
  struct Case {
    QStringList args;
    const char* said;
  };
  const Case cases[] = {
      {{"--no-such-option"}, "no-such-option"},
      {{"x.afford", "--screenshot", "a.png", "--panel", "timeline"}, "--panel timeline"},
      {{"x.afford", "--screenshot", "a.png", "--run", "zero"}, "--run zero"},
      {{"x.afford", "--screenshot", "a.png", "--time=-1"}, "--time -1"},
      {{"x.afford", "--run", "1"}, "--run is for --screenshot"},
      {{"--screenshot", "a.png"}, "need a project file"},
  };
  for (const Case& c : cases) {
    const Result r = runStudio(c.args, kNoDisplay);
    ASSERT_TRUE(r.finished) << c.args.join(' ').toStdString();
    EXPECT_EQ(r.status, 2) << c.args.join(' ').toStdString() << "\n" << r.output.toStdString();
    EXPECT_TRUE(r.output.contains(c.said)) << r.output.toStdString();
  }
}

TEST_F(StudioTest, AMissingProjectInScreenshotModeExitsTwoWithoutADialog) {
  const QString missing = QString::fromStdString((dir_ / "nothing.afford").string());
  const QString png = QString::fromStdString((dir_ / "out.png").string());
  const Result r = runStudio({missing, "--screenshot", png}, kNoDisplay);
  ASSERT_TRUE(r.finished) << "afford-studio hung (a modal dialog?)";
  EXPECT_EQ(r.status, 2) << r.output.toStdString();
  EXPECT_TRUE(r.output.contains("nothing.afford")) << r.output.toStdString();
  EXPECT_FALSE(fs::exists(dir_ / "out.png"));
}

TEST_F(StudioTest, AScreenshotOfARunAtATimeWithAPanelInFront) {
  {
    const auto w = openWindow();
    ASSERT_TRUE(w);
    ASSERT_TRUE(solveIn(*w));
  }
  const std::string project = project_;
  const QString file = QString::fromStdString(project);
  const auto picture = [&](const QStringList& extra, const std::string& name, int expected) {
    const QString png = QString::fromStdString((dir_ / name).string());
    const Result r = runStudio(QStringList{file, "--view-image", png} + extra, kNoDisplay);
    EXPECT_TRUE(r.finished);
    EXPECT_EQ(r.status, expected) << extra.join(' ').toStdString() << "\n"
                                  << r.output.toStdString();
    return QImage(png);
  };
  const QImage start = picture({"--run", "1", "--time", "0"}, "start.png", 0);
  const QImage middle = picture({"--run", "1", "--time", "2.5"}, "middle.png", 0);
  ASSERT_FALSE(start.isNull());
  ASSERT_FALSE(middle.isNull());
  EXPECT_NE(start, middle) << "--time did not move the arm";
  // The same time twice: the same picture (the run and the time decide it).
  EXPECT_EQ(picture({"--time", "2.5"}, "again.png", 0), middle);
  picture({"--run", "7"}, "none.png", 2);

  for (const char* panel : {"graph", "task", "solve", "runs"}) {
    const QString png = QString::fromStdString((dir_ / (std::string(panel) + ".png")).string());
    const Result r = runStudio({file, "--screenshot", png, "--panel", panel}, kNoDisplay);
    EXPECT_EQ(r.status, 0) << panel << ": " << r.output.toStdString();
    EXPECT_FALSE(QImage(png).isNull()) << panel;
  }
}

}  // namespace
