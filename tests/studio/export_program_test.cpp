// File > Export > Program for a robot, offscreen: the dialog opened from the main window's menu
// is built from the chosen post-processor's declared parameters; values set in its editors go to
// the program written and to the export recorded in the project. (main() is studio_test.cpp's.)
#include <gtest/gtest.h>

#include <QAction>
#include <QApplication>
#include <QComboBox>
#include <QDialog>
#include <QDoubleSpinBox>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "afford/gui/main_window.hpp"
#include "afford/storage/project_database.hpp"
#include "solved_project.hpp"

namespace {

namespace fs = std::filesystem;

TEST(StudioExportProgram, TheDialogExportsWithTheParametersSetInIt) {
  const fs::path dir = fs::path(testing::TempDir()) / "studio-export-program";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string project = (dir / "pick-place.afford").string();
  ASSERT_NO_FATAL_FAILURE(writeSolvedPickPlace(project));

  afford::gui::MainWindow w;
  w.show();
  ASSERT_TRUE(w.openFile(QString::fromStdString(project)));
  auto* action = w.findChild<QAction*>("actionExportProgram");
  ASSERT_NE(action, nullptr);
  action->trigger();
  QApplication::processEvents();
  auto* dialog = w.findChild<QDialog*>("exportProgramDialog");
  ASSERT_NE(dialog, nullptr);
  auto* post = dialog->findChild<QComboBox*>("postProcessor");
  ASSERT_NE(post, nullptr);
  ASSERT_GE(post->findText("rapid"), 0) << "the rapid plugin is not loaded";
  post->setCurrentText("rapid");
  // The editors are those of rapid's declared parameters.
  auto* zone = dialog->findChild<QDoubleSpinBox*>("param:max_zone");
  auto* signal = dialog->findChild<QLineEdit*>("param:gripper_signal");
  ASSERT_NE(zone, nullptr);
  ASSERT_NE(signal, nullptr);
  EXPECT_EQ(dialog->findChild<QWidget*>("param:period"), nullptr);  // urscript's, not rapid's
  EXPECT_EQ(dialog->findChild<QComboBox*>("robot")->currentText(), "arm");
  zone->setValue(5.0);
  signal->setText("doVacuum");
  dialog->findChild<QLineEdit*>("outputFolder")
      ->setText(QString::fromStdString((dir / "out").string()));
  dialog->findChild<QPushButton*>("exportButton")->click();
  const QString status = dialog->findChild<QLabel*>("exportStatus")->text();
  EXPECT_TRUE(status.startsWith("Wrote")) << status.toStdString();

  std::ifstream in(dir / "out" / "arm.mod");
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_NE(text.str().find("SetDO doVacuum, 1;"), std::string::npos) << text.str().substr(0, 800);
  afford::storage::OpenOptions ro;
  ro.readOnly = true;
  const auto exports = afford::storage::ProjectDatabase::open(project, ro).listExports();
  ASSERT_EQ(exports.size(), 1u);
  EXPECT_EQ(exports[0].postProcessor, "rapid");
  EXPECT_EQ(exports[0].parameters,
            (std::vector<std::string>{"max_zone=5", "gripper_signal=doVacuum"}));

  // A value the post-processor refuses: nothing written, the reason shown.
  signal->setText("not an identifier");
  dialog->findChild<QLineEdit*>("outputFolder")
      ->setText(QString::fromStdString((dir / "bad").string()));
  dialog->findChild<QPushButton*>("exportButton")->click();
  EXPECT_TRUE(dialog->findChild<QLabel*>("exportStatus")->text().startsWith("Nothing written"));
  EXPECT_FALSE(fs::exists(dir / "bad"));
  dialog->close();
  fs::remove_all(dir);
}

}  // namespace
