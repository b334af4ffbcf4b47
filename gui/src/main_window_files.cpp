// The studio's main window: the document and its file — open, save, the unsaved-changes
// question, recent files, the title, new projects from the examples, and the exports of the
// File menu (trajectory through session::writeRunTrajectory, SRDF, DOT, PNG).
#include <QCloseEvent>
#include <QFileDialog>
#include <QFileInfo>
#include <QMenu>
#include <QMessageBox>
#include <QSettings>
#include <QStatusBar>
#include <QTreeWidget>
#include <fstream>

#include "afford/cell/cell.hpp"
#include "afford/cell/examples.hpp"
#include "afford/graph/export.hpp"
#include "afford/gui/main_window.hpp"
#include "afford/gui/viewport.hpp"
#include "afford/render/collisions.hpp"
#include "afford/render/scene.hpp"
#include "afford/session/trajectory_files.hpp"
#include "afford/storage/project_writer.hpp"
#include "afford/storage/replay.hpp"
#include "panels.hpp"

namespace afford::gui {
namespace {

constexpr int kRecentFiles = 8;

void writeText(const QString& path, const std::string& text) {
  std::ofstream out(path.toStdString(), std::ios::binary);
  out << text;
  out.close();
  if (!out) throw std::invalid_argument("cannot write '" + path.toStdString() + "'");
}

}  // namespace

bool MainWindow::openFile(const QString& path) {
  if (!maybeSave()) return false;
  try {
    setDocument(StudioDocument::open(path.toStdString()));
  } catch (const std::exception& e) {
    statusBar()->showMessage(tr("Could not open %1").arg(path));
    showError(tr("Cannot open the project"), e);
    return false;
  }
  addRecentFile(QFileInfo(path).absoluteFilePath());
  statusBar()->showMessage(tr("Opened %1: %2 models, %3 runs.")
                               .arg(path)
                               .arg(document_->cell().parts.size())
                               .arg(document_->runs().size()));
  return true;
}

void MainWindow::setDocument(std::unique_ptr<StudioDocument> document) {
  if (solve_->solving()) solve_->cancel();
  replaying_ = false;
  timeline_->clear();
  graph_->setDocument(nullptr);  // forgets the last document's graph and run
  replayCollisions_.reset();
  document_ = std::move(document);
  StudioDocument* d = document_.get();
  connect(d, &StudioDocument::initialConfigurationChanged, this, [this] {
    replaying_ = false;
    showConfiguration(document_->initialConfiguration());
    inspector_->refreshValues();
    task_->refresh();
  });
  connect(d, &StudioDocument::goalChanged, this, [this] {
    if (scene_ && scene_->hasGhost()) scene_->setGhostConfiguration(document_->goalConfiguration());
    viewport_->refresh();
    inspector_->refreshValues();
    task_->refresh();
  });
  connect(d, &StudioDocument::modelChanged, this, [this] {
    replayCollisions_.reset();
    rebuildScene();
    rebuildTree();
    inspector_->refreshValues();
    timeline_->clear();
    try {
      graph_->setDocument(document_.get());
    } catch (const std::exception& e) {
      showError(tr("Graph"), e);
    }
  });
  connect(d, &StudioDocument::taskChanged, this, [this] {
    replayCollisions_.reset();
    graph_->setDocument(document_.get());
    task_->refresh();
    refreshCollisionModel();  // margins and disabled pairs are task statements
    updateCollisions();
    viewport_->refresh();
  });
  connect(d, &StudioDocument::settingsChanged, this, [this] { task_->refresh(); });
  connect(d, &StudioDocument::undoStateChanged, this, [this] {
    undoAction_->setEnabled(document_->canUndo());
    redoAction_->setEnabled(document_->canRedo());
    undoAction_->setText(tr("&Undo %1").arg(document_->undoText()));
    redoAction_->setText(tr("&Redo %1").arg(document_->redoText()));
  });
  connect(d, &StudioDocument::modifiedChanged, this, &MainWindow::updateTitle);
  undoAction_->setEnabled(false);
  redoAction_->setEnabled(false);
  rebuildScene();
  viewport_->fit(render::View::Iso);
  rebuildTree();
  inspector_->setDocument(d);
  selectTreeItem(tree_->currentItem());  // the inspector, the glow and the gizmo follow it
  task_->setDocument(d);
  solve_->setDocument(d);
  runs_->setDocument(d);
  // The latest run is the one a person reopening the project wants to see again: loaded in
  // the timeline at its start, while the view stays on the (editable) initial configuration.
  if (!d->runs().empty()) {
    runs_->selectRun(d->runs().back().id);
    replaying_ = false;
    graph_->setCurrentTransition({});
    showConfiguration(d->initialConfiguration());
  }
  try {
    graph_->setDocument(d);
  } catch (const std::exception& e) {
    showError(tr("Graph"), e);
  }
  updateTitle();
}

bool MainWindow::save() {
  if (!document_) return false;
  try {
    document_->save();
  } catch (const std::exception& e) {
    showError(tr("Cannot save the project"), e);
    return false;
  }
  statusBar()->showMessage(tr("Saved %1").arg(QString::fromStdString(document_->path().string())));
  return true;
}

bool MainWindow::maybeSave() {
  if (!document_ || !document_->isModified()) return true;
  const auto answer = QMessageBox::warning(
      this, tr("Unsaved changes"),
      tr("%1 has unsaved changes.")
          .arg(QString::fromStdString(document_->path().filename().string())),
      QMessageBox::Save | QMessageBox::Discard | QMessageBox::Cancel, QMessageBox::Save);
  if (answer == QMessageBox::Save) return save();
  return answer == QMessageBox::Discard;
}

void MainWindow::closeEvent(QCloseEvent* event) {
  if (maybeSave()) {
    if (solve_->solving()) solve_->cancel();
    event->accept();
  } else {
    event->ignore();
  }
}

void MainWindow::openDialog() {
  const QString path = QFileDialog::getOpenFileName(
      this, tr("Open a project"), QString(), tr("Afford projects (*.afford);;All files (*)"));
  if (!path.isEmpty()) openFile(path);
}

void MainWindow::newFromExample(const QString& example) {
  const QString path = QFileDialog::getSaveFileName(
      this, tr("Write the example as"), example + ".afford", tr("Afford projects (*.afford)"));
  if (path.isEmpty()) return;
  try {
    // The file dialog asked about overwriting already.
    storage::writeProject(exampleCell(example.toStdString()), SolveSettings(), path.toStdString(),
                          true);
  } catch (const std::exception& e) {
    showError(tr("Cannot write the example"), e);
    return;
  }
  openFile(path);
}

void MainWindow::addRecentFile(const QString& path) {
  QSettings settings;
  QStringList files = settings.value("recentFiles").toStringList();
  files.removeAll(path);
  files.prepend(path);
  while (files.size() > kRecentFiles) files.removeLast();
  settings.setValue("recentFiles", files);
  updateRecentMenu();
}

void MainWindow::updateRecentMenu() {
  recentMenu_->clear();
  const QStringList files = QSettings().value("recentFiles").toStringList();
  for (const QString& f : files) recentMenu_->addAction(f, this, [this, f] { openFile(f); });
  recentMenu_->setEnabled(!files.isEmpty());
}

void MainWindow::updateTitle() {
  if (!document_) {
    setWindowTitle(tr("Afford Studio"));
    return;
  }
  setWindowTitle(QString::fromStdString(document_->path().filename().string()) + "[*] — " +
                 QString::fromStdString(document_->cell().name) + " — Afford Studio");
  setWindowModified(document_->isModified());
}

bool MainWindow::saveViewportImage(const QString& path) {
  const QImage image = viewport_->grabFrame();
  return !image.isNull() && image.save(path, "PNG");
}

void MainWindow::exportTrajectory(bool csv) {
  if (!document_) return;
  try {
    const storage::RunRecord run = storage::pickRun(document_->database(), std::nullopt, true);
    const QString path = QFileDialog::getSaveFileName(
        this, tr("Export run %1").arg(run.id), csv ? "trajectory.csv" : "trajectory.json",
        csv ? tr("CSV (*.csv)") : tr("JSON (*.json)"));
    if (!path.isEmpty()) writeTrajectory(run, path, csv);
  } catch (const std::exception& e) {
    showError(tr("Cannot export the trajectory"), e);
  }
}

bool MainWindow::exportTrajectoryTo(const QString& path, bool csv) {
  if (!document_) return false;
  try {
    return writeTrajectory(storage::pickRun(document_->database(), std::nullopt, true), path, csv);
  } catch (const std::exception& e) {
    showError(tr("Cannot export the trajectory"), e);
    return false;
  }
}

bool MainWindow::writeTrajectory(const storage::RunRecord& run, const QString& path, bool csv) {
  try {
    // What `afford export --format json|csv` writes, through the document's connection.
    const session::WrittenTrajectory w = session::writeRunTrajectory(
        document_->database(), run,
        csv ? session::TrajectoryFormat::Csv : session::TrajectoryFormat::Json, path.toStdString());
    statusBar()->showMessage(
        (w.solvedForAnotherCell
             ? tr("Exported run %1 to %2; it was solved for another cell than the saved one, so "
                  "it may not fit the cell.")
             : tr("Exported run %1 to %2."))
            .arg(w.run)
            .arg(path));
    return true;
  } catch (const std::exception& e) {
    showError(tr("Cannot export the trajectory"), e);
    return false;
  }
}

void MainWindow::exportSrdf() {
  if (!document_) return;
  // The part of the tree's current item (a part or any of its items).
  const std::string selected = inspector_->selection().part;
  const CellPart* part = nullptr;
  for (const CellPart& p : document_->cell().parts)
    if (p.prefix == selected) part = &p;
  if (!part) {
    QMessageBox::information(this, tr("Export SRDF"),
                             tr("Select a model (or one of its items) in the scene tree first."));
    return;
  }
  const QString path = QFileDialog::getSaveFileName(
      this, tr("Export the SRDF of %1").arg(QString::fromStdString(part->prefix)),
      QString::fromStdString(part->prefix) + ".srdf", tr("SRDF (*.srdf)"));
  if (path.isEmpty()) return;
  try {
    writeText(path, writePartSrdf(*part));
  } catch (const std::exception& e) {
    showError(tr("Cannot export the SRDF"), e);
  }
}

void MainWindow::exportDot() {
  if (!document_) return;
  const QString path = QFileDialog::getSaveFileName(this, tr("Export the constraint graph"),
                                                    "graph.dot", tr("DOT (*.dot)"));
  if (path.isEmpty()) return;
  try {
    writeText(path, toDot(*document_->graphProblem()->graph));
  } catch (const std::exception& e) {
    showError(tr("Cannot export the graph"), e);
  }
}

void MainWindow::exportImage() {
  const QString path =
      QFileDialog::getSaveFileName(this, tr("Save the view"), "view.png", tr("PNG (*.png)"));
  if (path.isEmpty()) return;
  if (!saveViewportImage(path))
    QMessageBox::critical(this, tr("Cannot save the view"), tr("Could not write %1").arg(path));
}

}  // namespace afford::gui
