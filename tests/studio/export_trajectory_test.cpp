// File > Export > Trajectory as JSON and as CSV, offscreen (MainWindow::exportTrajectoryTo, the
// menu's action after its file dialog), and session::writeRunTrajectory called directly: both
// write byte for byte what `afford export --format json|csv` writes for the same run, the CSV's
// events file with its plain-word step column included. (main() is studio_test.cpp's.)
#include <gtest/gtest.h>

#include <QApplication>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "afford/gui/main_window.hpp"
#include "afford/session/trajectory_files.hpp"
#include "afford/storage/replay.hpp"
#include "solved_project.hpp"
#include "test_support.hpp"

namespace {

namespace fs = std::filesystem;

std::string bytesOf(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  EXPECT_TRUE(in) << "cannot read " << file;
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

TEST(StudioExportTrajectory, TheStudioAndTheSharedWriterWriteWhatTheCommandLineWrites) {
  const fs::path dir = fs::path(testing::TempDir()) / "studio-export-trajectory";
  fs::remove_all(dir);
  for (const char* sub : {"cli", "studio", "session"}) fs::create_directories(dir / sub);
  const std::string project = (dir / "pick-place.afford").string();
  ASSERT_NO_FATAL_FAILURE(writeSolvedPickPlace(project));
  for (const char* format : {"json", "csv"}) {
    const auto run = afford::test::runCommand(std::string(AFFORD_CLI) + " export " + project +
                                              " --format " + format + " -o " +
                                              (dir / "cli" / "t.").string() + format + " 2>&1");
    ASSERT_EQ(run.status, 0) << run.out;
  }
  {
    afford::storage::OpenOptions ro;
    ro.readOnly = true;
    const auto db = afford::storage::ProjectDatabase::open(project, ro);
    const afford::storage::RunRecord run = afford::storage::pickRun(db, std::nullopt, true);
    const auto json = afford::session::writeRunTrajectory(
        db, run, afford::session::TrajectoryFormat::Json, dir / "session" / "t.json");
    EXPECT_FALSE(json.eventsFile);
    const auto csv = afford::session::writeRunTrajectory(
        db, run, afford::session::TrajectoryFormat::Csv, dir / "session" / "t.csv");
    ASSERT_TRUE(csv.eventsFile);
    EXPECT_EQ(*csv.eventsFile, dir / "session" / "t.events.csv");
    EXPECT_EQ(csv.samples, run.trajectory->size());
    EXPECT_FALSE(csv.solvedForAnotherCell);
  }
  afford::gui::MainWindow w;
  w.setInteractive(false);
  w.show();
  ASSERT_TRUE(w.openFile(QString::fromStdString(project)));
  ASSERT_TRUE(
      w.exportTrajectoryTo(QString::fromStdString((dir / "studio" / "t.json").string()), false))
      << w.lastError().toStdString();
  ASSERT_TRUE(
      w.exportTrajectoryTo(QString::fromStdString((dir / "studio" / "t.csv").string()), true))
      << w.lastError().toStdString();

  for (const char* file : {"t.json", "t.csv", "t.events.csv"}) {
    SCOPED_TRACE(file);
    const std::string cli = bytesOf(dir / "cli" / file);
    ASSERT_FALSE(cli.empty());
    EXPECT_EQ(bytesOf(dir / "studio" / file), cli);
    EXPECT_EQ(bytesOf(dir / "session" / file), cli);
  }
  // The step column the command line writes is in the studio's events file too.
  EXPECT_NE(bytesOf(dir / "studio" / "t.events.csv").find(",step"), std::string::npos);

  // A folder that does not exist: refused, naming the file, nothing thrown into Qt.
  EXPECT_FALSE(
      w.exportTrajectoryTo(QString::fromStdString((dir / "missing" / "t.json").string()), false));
  EXPECT_TRUE(w.lastError().contains("missing")) << w.lastError().toStdString();
  w.close();
  fs::remove_all(dir);
}

}  // namespace
