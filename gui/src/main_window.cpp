// The studio's main window, its set-up: the viewport in the centre, the docks and their
// panels with the signals that tie them together, the menus, tool bar and actions, and the
// window's scripted entry points (showRun, raisePanel). What the actions do lives beside it:
// main_window_files.cpp (the document and its files), main_window_view.cpp (the 3D view:
// scene, collisions, gizmo), main_window_tree.cpp (the scene tree, selection, picks).
#include "afford/gui/main_window.hpp"

#include <QComboBox>
#include <QDockWidget>
#include <QLabel>
#include <QMenuBar>
#include <QMessageBox>
#include <QStatusBar>
#include <QToolBar>
#include <QTreeWidget>
#include <cmath>
#include <cstdio>

#include "afford/cell/examples.hpp"
#include "afford/gui/viewport.hpp"
#include "afford/render/collisions.hpp"
#include "afford/render/scene.hpp"
#include "export_program_dialog.hpp"
#include "panels.hpp"

namespace afford::gui {

MainWindow::MainWindow(QWidget* parent) : QMainWindow(parent) {
  setObjectName("afford-studio");
  resize(1280, 800);
  viewport_ = createViewport(this);
  viewport_->setObjectName("viewport");
  setCentralWidget(viewport_);
  connect(viewport_, &Viewport::bodyPicked, this, &MainWindow::selectBody);
  connect(viewport_, &Viewport::facePicked, this, &MainWindow::addContactFromFace);
  connect(viewport_, &Viewport::facePickMissed, this,
          [this] { statusBar()->showMessage(tr("No collision geometry under the mouse.")); });
  connect(viewport_, &Viewport::gizmoDragged, this, &MainWindow::dragSelectionTo);
  connect(viewport_, &Viewport::gizmoReleased, this, [this] {
    if (document_) document_->closeMerge();
    gizmoDragOpen_ = false;
  });
  connect(viewport_, &Viewport::contextMenuAt, this, &MainWindow::viewportMenu);
  buildDocks();
  buildMenus();
  backendLabel_ = new QLabel(tr("viewport: %1").arg(toString(viewport_->backend())));
  statusBar()->addPermanentWidget(backendLabel_);
  statusBar()->showMessage(
      tr("Open a project (Ctrl+O) or start from an example (File > New "
         "from example)."));
  updateTitle();
}

MainWindow::~MainWindow() {
  if (solve_) solve_->cancel();
}

void MainWindow::buildDocks() {
  auto dock = [this](QWidget* widget, const QString& title, Qt::DockWidgetArea area) {
    auto* d = new QDockWidget(title, this);
    d->setObjectName(title + "Dock");
    d->setWidget(widget);
    addDockWidget(area, d);
    return d;
  };
  tree_ = new QTreeWidget;
  tree_->setObjectName("sceneTree");
  tree_->setHeaderHidden(true);
  connect(tree_, &QTreeWidget::currentItemChanged, this,
          [this](QTreeWidgetItem* item) { selectTreeItem(item); });
  dock(tree_, tr("Scene"), Qt::LeftDockWidgetArea);
  inspector_ = new Inspector;
  inspector_->setObjectName("inspector");
  inspector_->onError = [this](const std::exception& e) {
    statusBar()->showMessage(tr("Edit refused: %1").arg(QString::fromStdString(e.what())));
    showError(tr("Edit refused"), e);
  };
  inspector_->onSelect = [this](const Selection& s) { selectItem(s); };
  dock(inspector_, tr("Inspector"), Qt::LeftDockWidgetArea);
  task_ = new TaskPanel;
  task_->setObjectName("taskPanel");
  task_->onError = [this](const std::exception& e) {
    statusBar()->showMessage(tr("Edit refused: %1").arg(QString::fromStdString(e.what())));
    showError(tr("Edit refused"), e);
  };
  connect(task_, &TaskPanel::subjectsActivated, this, &MainWindow::focusSubjects);
  auto* taskDock = dock(task_, tr("Task"), Qt::RightDockWidgetArea);
  solve_ = new SolvePanel;
  solve_->setObjectName("solvePanel");
  solve_->onError = [this](const std::exception& e) { showError(tr("Solve"), e); };
  auto* solveDock = dock(solve_, tr("Solve"), Qt::RightDockWidgetArea);
  graph_ = new GraphPanel;
  graph_->setObjectName("graphPanel");
  graph_->onError = [this](const std::exception& e) {
    statusBar()->showMessage(tr("Edit refused: %1").arg(QString::fromStdString(e.what())));
    showError(tr("Edit refused"), e);
  };
  auto* graphDock = dock(graph_, tr("Graph"), Qt::RightDockWidgetArea);
  tabifyDockWidget(taskDock, graphDock);
  tabifyDockWidget(graphDock, solveDock);
  runs_ = new RunsPanel;
  runs_->setObjectName("runsPanel");
  runs_->onError = [this](const std::exception& e) { showError(tr("Cannot compare the runs"), e); };
  auto* runsDock = dock(runs_, tr("Runs"), Qt::BottomDockWidgetArea);
  timeline_ = new TimelinePanel;
  timeline_->setObjectName("timelinePanel");
  auto* timelineDock = dock(timeline_, tr("Timeline"), Qt::BottomDockWidgetArea);
  splitDockWidget(runsDock, timelineDock, Qt::Horizontal);
  connect(timeline_, &TimelinePanel::configurationAt, this, [this](const Vector& q) {
    replaying_ = true;
    showConfiguration(q);
    if (followGripper_->isChecked()) followGripper();
    graph_->setCurrentTransition(timeline_->currentTransition());
  });
  connect(runs_, &RunsPanel::runPicked, this, [this](qint64 id) {
    if (!document_) return;
    try {
      const storage::RunRecord run = document_->loadRun(id);
      graph_->showRun(run);
      if (run.trajectory) {
        std::shared_ptr<const Problem> problem;
        try {
          problem = document_->graphProblem();
        } catch (const std::exception&) {
          // A cell whose graph does not build still replays, with the graph's names.
        }
        timeline_->setRun(document_->model(), run, problem ? problem->graph.get() : nullptr);
        statusBar()->showMessage(tr("Run %1 loaded in the timeline.").arg(id));
      } else {
        timeline_->clear();
        statusBar()->showMessage(
            tr("Run %1 is %2: no trajectory to play.").arg(id).arg(storage::toString(run.status)));
      }
    } catch (const std::exception& e) {
      timeline_->clear();
      showError(tr("Cannot play the run"), e);
    }
  });
  connect(solve_, &SolvePanel::solveFinished, this, [this](qint64 run, bool solved) {
    if (run > 0) runs_->selectRun(run);
    statusBar()->showMessage(solved
                                 ? tr("Solved: run %1 stored; press Play in the timeline.").arg(run)
                                 : tr("Not solved; the Solve panel says why."));
  });
  solveDock->raise();
}

void MainWindow::buildMenus() {
  QMenu* file = menuBar()->addMenu(tr("&File"));
  QAction* open = file->addAction(tr("&Open..."), this, &MainWindow::openDialog);
  open->setShortcut(QKeySequence::Open);
  open->setObjectName("actionOpen");
  QMenu* examples = file->addMenu(tr("New from &example"));
  for (const ExampleInfo& e : listExamples()) {
    QAction* a = examples->addAction(
        QString::fromStdString(e.name), this,
        [this, name = QString::fromStdString(e.name)] { newFromExample(name); });
    a->setToolTip(QString::fromStdString(e.summary));
  }
  recentMenu_ = file->addMenu(tr("Open &recent"));
  updateRecentMenu();
  QAction* saveAction = file->addAction(tr("&Save"), this, [this] { save(); });
  saveAction->setShortcut(QKeySequence::Save);
  saveAction->setObjectName("actionSave");
  QMenu* importMenu = file->addMenu(tr("&Import"));
  const std::pair<PartKind, QString> imports[] = {
      {PartKind::Robot, tr("&Robot (URDF + SRDF)...")},
      {PartKind::Object, tr("&Object (URDF + SRDF, or a mesh)...")},
      {PartKind::Environment, tr("&Environment (URDF + SRDF)...")}};
  for (const auto& [kind, text] : imports) {
    QAction* a = importMenu->addAction(text, this, [this, k = kind] { importDialog(k); });
    QString name = QString::fromUtf8(toString(kind));
    name[0] = name[0].toUpper();
    a->setObjectName("actionImport" + name);
  }
  QMenu* exportMenu = file->addMenu(tr("&Export"));
  exportMenu->addAction(tr("Trajectory as &JSON..."), this, [this] { exportTrajectory(false); });
  exportMenu->addAction(tr("Trajectory as &CSV..."), this, [this] { exportTrajectory(true); });
  exportMenu->addAction(tr("Annotations as &SRDF..."), this, &MainWindow::exportSrdf);
  exportMenu->addAction(tr("Constraint graph as &DOT..."), this, &MainWindow::exportDot);
  exportMenu
      ->addAction(tr("P&rogram for a robot..."), this,
                  [this] {
                    if (document_) showExportProgramDialog(this, document_->path());
                  })
      ->setObjectName("actionExportProgram");
  exportMenu->addAction(tr("&PNG snapshot of the view..."), this, &MainWindow::exportImage)
      ->setObjectName("actionExportPng");
  file->addSeparator();
  QAction* quit = file->addAction(tr("&Quit"), this, &QWidget::close);
  quit->setShortcut(QKeySequence::Quit);

  QMenu* edit = menuBar()->addMenu(tr("&Edit"));
  undoAction_ = edit->addAction(tr("&Undo"), this, [this] {
    if (document_) document_->undo();
  });
  undoAction_->setShortcut(QKeySequence::Undo);
  undoAction_->setObjectName("actionUndo");
  redoAction_ = edit->addAction(tr("&Redo"), this, [this] {
    if (document_) document_->redo();
  });
  redoAction_->setShortcut(QKeySequence::Redo);
  redoAction_->setObjectName("actionRedo");
  undoAction_->setEnabled(false);
  redoAction_->setEnabled(false);

  edit->addSeparator();
  contactFromFace_ = edit->addAction(tr("&Contact from face"));
  contactFromFace_->setObjectName("actionContactFromFace");
  contactFromFace_->setCheckable(true);
  contactFromFace_->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_K));
  contactFromFace_->setToolTip(
      tr("Click a flat face of a collision geometry in the 3D view to make it a contact "
         "surface"));
  connect(contactFromFace_, &QAction::toggled, this, [this](bool on) {
    viewport_->setFacePicking(on);
    statusBar()->showMessage(on ? tr("Contact from face: click a flat face in the 3D view.")
                                : tr("Contact from face: off."));
  });
  QToolBar* tools = addToolBar(tr("Tools"));
  tools->setObjectName("toolsToolBar");
  tools->addAction(undoAction_);
  tools->addAction(redoAction_);
  tools->addAction(contactFromFace_);
  // Snapping of gizmo drags.
  tools->addSeparator();
  tools->addWidget(new QLabel(tr(" Snap: move ")));
  snapTranslation_ = new QComboBox;
  snapTranslation_->setObjectName("snapTranslation");
  snapTranslation_->setToolTip(tr("Step of the gizmo's translation arrows"));
  for (const auto& [text, step] : {std::pair(tr("off"), 0.0), std::pair(tr("1 mm"), 0.001),
                                   std::pair(tr("5 mm"), 0.005), std::pair(tr("1 cm"), 0.01)})
    snapTranslation_->addItem(text, step);
  tools->addWidget(snapTranslation_);
  tools->addWidget(new QLabel(tr(" turn ")));
  snapRotation_ = new QComboBox;
  snapRotation_->setObjectName("snapRotation");
  snapRotation_->setToolTip(tr("Step of the gizmo's rotation rings"));
  for (const auto& [text, step] : {std::pair(tr("off"), 0.0), std::pair(tr("5°"), M_PI / 36.0),
                                   std::pair(tr("15°"), M_PI / 12.0)})
    snapRotation_->addItem(text, step);
  tools->addWidget(snapRotation_);
  auto snap = [this] {
    viewport_->setSnapping(snapTranslation_->currentData().toDouble(),
                           snapRotation_->currentData().toDouble());
  };
  connect(snapTranslation_, &QComboBox::currentIndexChanged, this, snap);
  connect(snapRotation_, &QComboBox::currentIndexChanged, this, snap);

  viewMenu_ = menuBar()->addMenu(tr("&View"));
  QAction* fit = viewMenu_->addAction(tr("&Fit"), viewport_, &Viewport::fitLastView);
  fit->setShortcut(QKeySequence(Qt::Key_F));
  const std::pair<render::View, QString> views[] = {{render::View::Iso, tr("&Iso")},
                                                    {render::View::Front, tr("F&ront")},
                                                    {render::View::Side, tr("&Side")},
                                                    {render::View::Top, tr("&Top")}};
  int key = Qt::Key_1;
  for (const auto& [view, name] : views) {
    QAction* a = viewMenu_->addAction(name, this, [this, v = view] { viewport_->fit(v); });
    a->setShortcut(QKeySequence(key++));
  }
  viewMenu_->addSeparator();
  auto toggle = [this](const QString& name, bool on) {
    QAction* a = viewMenu_->addAction(name, this, &MainWindow::rebuildScene);
    a->setCheckable(true);
    a->setChecked(on);
    return a;
  };
  showFrames_ = toggle(tr("Gripper and handle &frames"), true);
  showContacts_ = toggle(tr("&Contact surfaces"), true);
  showGoal_ = toggle(tr("&Goal ghost"), true);
  showApproach_ = toggle(tr("&Approach axes and clearances (with the frames)"), true);
  showApproach_->setObjectName("actionShowApproach");
  showCollision_ = viewMenu_->addAction(tr("C&ollision geometry"));
  showCollision_->setObjectName("actionShowCollision");
  showCollision_->setCheckable(true);
  showCollision_->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_G));
  connect(showCollision_, &QAction::toggled, this, [this](bool on) {
    if (!scene_) return;
    scene_->setCollisionVisible(on);
    viewport_->refresh();
  });
  followGripper_ = viewMenu_->addAction(tr("Follow the &gripper during replay"));
  followGripper_->setObjectName("actionFollowGripper");
  followGripper_->setCheckable(true);
  followGripper_->setToolTip(
      tr("While a run plays, the camera keeps the moving gripper at the centre of the view"));
  connect(followGripper_, &QAction::toggled, this, [this](bool on) {
    followed_.clear();
    if (on && replaying_) followGripper();
  });
  gizmoLocalAxes_ = viewMenu_->addAction(tr("Gizmo in &local axes"));
  gizmoLocalAxes_->setObjectName("actionGizmoLocalAxes");
  gizmoLocalAxes_->setCheckable(true);
  gizmoLocalAxes_->setToolTip(
      tr("Arrows and rings along the axes of the selected object or frame, not the world's"));
  connect(gizmoLocalAxes_, &QAction::toggled, this, [this] { updateGizmo(); });
  viewMenu_->addSeparator();
  viewMenu_->addAction(tr("Show the &initial configuration"), this, [this] {
    replaying_ = false;
    graph_->setCurrentTransition({});
    if (document_) showConfiguration(document_->initialConfiguration());
  });
  viewMenu_->addSeparator();
  for (QDockWidget* d : findChildren<QDockWidget*>()) viewMenu_->addAction(d->toggleViewAction());
}

void MainWindow::showError(const QString& title, const std::exception& error) {
  lastError_ = QString::fromStdString(error.what());
  if (interactive_) {
    QMessageBox::critical(this, title, lastError_);
  } else {
    std::fprintf(stderr, "afford-studio: %s: %s\n", title.toLocal8Bit().constData(),
                 lastError_.toLocal8Bit().constData());
  }
}

bool MainWindow::showRun(qint64 id) {
  if (!document_) return false;
  for (const storage::RunSummary& r : document_->runs())
    if (r.id == id) {
      runs_->selectRun(id);
      return true;
    }
  return false;
}

QString MainWindow::runList() const {
  if (!document_ || document_->runs().empty()) return tr("no runs");
  QStringList ids;
  for (const storage::RunSummary& r : document_->runs()) ids << QString::number(r.id);
  return tr("runs %1").arg(ids.join(", "));
}

bool MainWindow::showRunAt(double time) {
  if (!timeline_->hasRun()) return false;
  timeline_->seek(time);
  return true;
}

bool MainWindow::raisePanel(const QString& name) {
  const std::pair<const char*, QWidget*> panels[] = {
      {"graph", graph_}, {"task", task_}, {"solve", solve_}, {"runs", runs_}};
  for (const auto& [key, widget] : panels)
    if (name == key) {
      for (QWidget* w = widget; w; w = w->parentWidget())
        if (auto* dock = qobject_cast<QDockWidget*>(w)) {
          dock->show();
          dock->raise();
          return true;
        }
    }
  return false;
}

}  // namespace afford::gui
