// The studio tests' fixture: a pick-place project in a fresh folder, the main window opened
// on it, a solve through the Solve panel, and the helpers every studio test uses (event
// settling, bounded waits, screenshots for docs/images/studio/).
#pragma once

#include <gtest/gtest.h>

#include <QAction>
#include <QApplication>
#include <QCheckBox>
#include <QComboBox>
#include <QContextMenuEvent>
#include <QDialog>
#include <QDockWidget>
#include <QDoubleSpinBox>
#include <QElapsedTimer>
#include <QImage>
#include <QLabel>
#include <QLineEdit>
#include <QListWidget>
#include <QMenu>
#include <QMessageBox>
#include <QMouseEvent>
#include <QProcess>
#include <QPushButton>
#include <QSlider>
#include <QSpinBox>
#include <QStandardPaths>
#include <QStatusBar>
#include <QTableWidget>
#include <QTimer>
#include <QTreeWidget>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>

#include "afford/cell/examples.hpp"
#include "afford/editor/commands.hpp"
#include "afford/editor/geometry.hpp"
#include "afford/graph/graph.hpp"
#include "afford/gui/main_window.hpp"
#include "afford/gui/viewport.hpp"
#include "afford/render/picking.hpp"
#include "afford/storage/project_writer.hpp"
#include "afford/session/solve_and_store.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;
using afford::gui::MainWindow;

// Screenshots for docs/images/studio/ (the studio-screenshots target sets both variables).
inline void keepScreenshot(const QImage& image, const std::string& name) {
  const char* write = std::getenv("AFFORD_WRITE_SCREENSHOTS");
  if (!write || std::string(write) != "1") return;
  const char* dir = std::getenv("AFFORD_SCREENSHOT_DIR");
  const fs::path folder = dir ? fs::path(dir) : fs::path(AFFORD_SOURCE_DIR) / "docs/images/studio";
  fs::create_directories(folder);
  ASSERT_TRUE(image.save(QString::fromStdString((folder / name).string()), "PNG"));
}

// Lets queued events and paints run.
inline void settle() {
  for (int i = 0; i < 5; ++i) {
    QApplication::processEvents();
    QApplication::sendPostedEvents(nullptr, QEvent::DeferredDelete);
  }
}

// Waits until `done` holds, at most `seconds` (a bound on a hung solve, not a timing claim).
template <class Condition>
bool waitFor(Condition done, int seconds) {
  QElapsedTimer clock;
  clock.start();
  while (!done()) {
    if (clock.elapsed() > 1000 * seconds) return false;
    QApplication::processEvents(QEventLoop::AllEvents, 50);
  }
  return true;
}

// Fraction of pixels of the central half of `image` that differ from its corner pixel (the
// background).
inline double centralCoverage(const QImage& image) {
  const QRgb background = image.pixel(1, 1);
  int differ = 0, total = 0;
  for (int y = image.height() / 4; y < 3 * image.height() / 4; ++y)
    for (int x = image.width() / 4; x < 3 * image.width() / 4; ++x, ++total)
      differ += image.pixel(x, y) != background;
  return double(differ) / total;
}

class StudioTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(testing::TempDir()) /
           ("studio-" + std::string(testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    project_ = (dir_ / "pick-place.afford").string();
    afford::storage::writeProject(afford::exampleCell("pick-place"), afford::SolveSettings(),
                                  project_, false);
  }
  void TearDown() override { fs::remove_all(dir_); }

  QTreeWidgetItem* treeItem(MainWindow& w, const QString& text, const QString& parentText) {
    auto* tree = w.findChild<QTreeWidget*>("sceneTree");
    for (QTreeWidgetItemIterator it(tree); *it; ++it)
      if ((*it)->text(0) == text && (*it)->parent() && (*it)->parent()->text(0) == parentText)
        return *it;
    return nullptr;
  }

  // The tree item of a selection (kind as afford::gui::Selection::Kind, part, name).
  QTreeWidgetItem* itemFor(MainWindow& w, int kind, const QString& part, const QString& name) {
    auto* tree = w.findChild<QTreeWidget*>("sceneTree");
    for (QTreeWidgetItemIterator it(tree); *it; ++it)
      if ((*it)->data(0, Qt::UserRole).toInt() == kind &&
          (*it)->data(0, Qt::UserRole + 1).toString() == part &&
          (*it)->data(0, Qt::UserRole + 2).toString() == name)
        return *it;
    return nullptr;
  }
  bool select(MainWindow& w, int kind, const QString& part, const QString& name) {
    QTreeWidgetItem* item = itemFor(w, kind, part, name);
    if (!item) return false;
    w.findChild<QTreeWidget*>("sceneTree")->setCurrentItem(item);
    settle();
    return true;
  }
  template <class T>
  T* field(MainWindow& w, const QString& name) {
    return w.findChild<T*>(name);
  }

  // A main window of `size` shown on `project` (the fixture's by default), settled; null
  // (with the failure recorded) when the project does not open.
  std::unique_ptr<MainWindow> openWindow(const std::string& project = {},
                                         QSize size = QSize(1280, 860)) {
    auto w = std::make_unique<MainWindow>();
    w->resize(size);
    w->show();
    if (!w->openFile(QString::fromStdString(project.empty() ? project_ : project))) {
      ADD_FAILURE() << "cannot open " << (project.empty() ? project_ : project);
      return nullptr;
    }
    settle();
    return w;
  }
  // Solves the window's project with the Solve button and waits for the run (pick-place:
  // seconds). Returns whether a solved run was stored.
  bool solveIn(MainWindow& w) {
    auto* solve = w.findChild<QPushButton*>("solveButton");
    if (!solve) return false;
    // A run is solved from the saved project (unsaved edits would ask first).
    if (w.document()->isModified() && !w.save()) return false;
    const std::size_t before = w.document()->runs().size();
    solve->click();
    if (!waitFor([&] { return solve->isEnabled(); }, 300)) return false;
    settle();
    const auto& runs = w.document()->runs();
    return runs.size() == before + 1 && runs.back().status == afford::storage::RunStatus::Solved;
  }

  fs::path dir_;
  std::string project_;
};

// Selection kinds of the scene tree (afford::gui::Selection::Kind).
inline constexpr int kPart = 1, kLink = 2, kGripper = 3, kHandle = 4, kContact = 5;

inline const afford::HandleAnnotation* handleNamed(const afford::CellDescription& cell,
                                                   const std::string& part, const std::string& name,
                                                   afford::PartAnnotations& storage) {
  for (const auto& p : cell.parts)
    if (p.prefix == part) {
      storage = afford::annotationsOf(p);
      for (const auto& h : storage.handles)
        if (h.name == name) return &h;
    }
  return nullptr;
}

// Runs `action`, which opens a modal message box, and returns the box's text (the box is
// closed from the event loop it runs).
template <class Action>
QString messageBoxTextOf(Action action) {
  QString shown;
  QTimer::singleShot(0, [&] {
    waitFor([] { return qobject_cast<QMessageBox*>(QApplication::activeModalWidget()); }, 30);
    if (auto* box = qobject_cast<QMessageBox*>(QApplication::activeModalWidget())) {
      shown = box->text();
      box->accept();
    }
  });
  action();
  return shown;
}

// An Xvfb of the test's own, on a free display (-displayfd), killed with the test.
class XServer {
 public:
  // Empty when started; else why not.
  std::string start() {
    const QString xvfb = QStandardPaths::findExecutable("Xvfb");
    if (xvfb.isEmpty()) return "Xvfb is not installed (package xvfb)";
    process_.setProcessChannelMode(QProcess::SeparateChannels);
    process_.start(
        xvfb, {"-displayfd", "1", "-screen", "0", "1600x1200x24", "-nolisten", "tcp", "-noreset"});
    if (!process_.waitForStarted(10000))
      return "Xvfb did not start: " + process_.errorString().toStdString();
    // Xvfb writes the display number once it accepts connections.
    QByteArray out;
    while (!out.contains('\n')) {
      if (!process_.waitForReadyRead(20000))
        return "Xvfb gave no display number: " + process_.readAllStandardError().toStdString();
      out += process_.readAllStandardOutput();
    }
    display_ = out.trimmed().toStdString();
    display_.insert(display_.begin(), ':');
    return {};
  }
  ~XServer() {
    if (process_.state() != QProcess::NotRunning) {
      process_.terminate();
      if (!process_.waitForFinished(5000)) process_.kill();
      process_.waitForFinished(5000);
    }
  }
  const std::string& display() const { return display_; }

 private:
  QProcess process_;
  std::string display_;
};
