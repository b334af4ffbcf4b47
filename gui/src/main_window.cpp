#include "afford/gui/main_window.hpp"

#include <QApplication>
#include <QCloseEvent>
#include <QComboBox>
#include <QDockWidget>
#include <QFileDialog>
#include <QFileInfo>
#include <QHeaderView>
#include <QLabel>
#include <QMenuBar>
#include <QMessageBox>
#include <QSettings>
#include <QStatusBar>
#include <QToolBar>
#include <QTreeWidget>
#include <QTreeWidgetItemIterator>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>

#include "afford/cell/examples.hpp"
#include "afford/editor/commands.hpp"
#include "afford/editor/geometry.hpp"
#include "afford/graph/export.hpp"
#include "afford/gui/viewport.hpp"
#include "afford/io/srdf_writer.hpp"
#include "afford/model/kinematics.hpp"
#include "afford/render/collisions.hpp"
#include "afford/render/scene.hpp"
#include "afford/session/trajectory_files.hpp"
#include "afford/storage/project_writer.hpp"
#include "afford/storage/replay.hpp"
#include "export_program_dialog.hpp"
#include "panels.hpp"

namespace afford::gui {
namespace {

constexpr int kRecentFiles = 8;
constexpr int kSelectionRole = Qt::UserRole;

QTreeWidgetItem* addItem(QTreeWidgetItem* parent, const QString& text, Selection::Kind kind,
                         const std::string& part, const std::string& name) {
  auto* item = new QTreeWidgetItem(parent, {text});
  item->setData(0, kSelectionRole, int(kind));
  item->setData(0, kSelectionRole + 1, QString::fromStdString(part));
  item->setData(0, kSelectionRole + 2, QString::fromStdString(name));
  return item;
}

const CellPart* partNamed(const CellDescription& cell, const std::string& prefix) {
  for (const CellPart& p : cell.parts)
    if (p.prefix == prefix) return &p;
  return nullptr;
}

// The floating root joint of an object part of the model, if it has one.
std::optional<JointIndex> floatingRootOf(const Model& model, const std::string& prefix) {
  for (const Part& p : model.parts)
    if (p.prefix == prefix)
      for (JointIndex j : p.joints)
        if (model.joints[std::size_t(j)].type == JointType::Floating) return j;
  return std::nullopt;
}

void writeText(const QString& path, const std::string& text) {
  std::ofstream out(path.toStdString(), std::ios::binary);
  out << text;
  out.close();
  if (!out) throw std::invalid_argument("cannot write '" + path.toStdString() + "'");
}

}  // namespace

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

void MainWindow::rebuildScene() {
  if (!document_) return;
  render::SceneOptions options;
  options.showFrames = showFrames_->isChecked();
  options.showContacts = showContacts_->isChecked();
  options.showApproach = showApproach_->isChecked();
  options.showCollision = showCollision_->isChecked();
  if (showGoal_->isChecked() && !document_->cell().goalJointValues.empty())
    options.ghostConfiguration = document_->goalConfiguration();
  const Vector q =
      replaying_ && scene_ ? scene_->configuration() : document_->initialConfiguration();
  scene_ = std::make_shared<render::Scene>(
      document_->model(),
      q.size() == document_->model()->nq ? q : document_->initialConfiguration(), options);
  if (collisionModelOf_ != document_->model()) {
    collisionData_.reset();
    collisionKinematics_.reset();
    collision_.reset();
    collisionModelOf_ = document_->model();
    // The model's own pair filters (SRDF disabled collisions, adjacent links), no margins:
    // red means the geometries intersect.
    collision_ = std::make_unique<CollisionModel>(collisionModelOf_);
    collisionData_ = std::make_unique<CollisionData>(*collision_);
    collisionKinematics_ = std::make_unique<Data>(*collisionModelOf_);
  }
  updateCollisions();
  updateSelectionGlow();
  viewport_->setScene(scene_);
  updateGizmo();
}

void MainWindow::showConfiguration(const Vector& q) {
  if (!scene_) return;
  scene_->setConfiguration(q);
  updateCollisions();
  updateGizmo();
  viewport_->refresh();
}

void MainWindow::followGripper() {
  if (!scene_) return;
  const Model& model = scene_->model();
  const Data& data = scene_->data();
  // The gripper that moved most since the last frame (the one at work); the same one while
  // none moves.
  std::vector<Vector3> positions;
  for (const GripperAnnotation& g : model.grippers)
    positions.push_back((data.oMf.at(std::size_t(model.frameIndex(g.link))) * g.position).t);
  if (positions.empty()) return;
  if (followed_.size() != positions.size()) {
    followed_ = positions;
    followedIndex_ = 0;
  }
  double moved = 0.0;
  for (std::size_t k = 0; k < positions.size(); ++k) {
    const double d = (positions[k] - followed_[k]).norm();
    if (d > moved + 1e-9) moved = d, followedIndex_ = k;
  }
  followed_ = positions;
  viewport_->centreOn(positions.at(followedIndex_));
}

void MainWindow::updateCollisions() {
  if (!scene_ || !collision_ || &collision_->model() != &scene_->model()) return;
  render::CollidingPairsOptions touching;
  touching.touchTolerance = 1e-6;  // an object resting on its support is not in red
  try {
    const std::string transition = replaying_ ? timeline_->currentTransition() : std::string();
    if (!transition.empty()) {
      if (!replayCollisions_)
        replayCollisions_ = std::make_unique<render::ReplayCollisions>(document_->graphProblem());
      scene_->setHighlightedBodies(replayCollisions_->collidingBodies(
          scene_->model(), scene_->configuration(), transition, touching.touchTolerance));
      return;
    }
    scene_->setHighlightedBodies(render::collidingBodies(render::collidingPairs(
        *collision_, *collisionData_, *collisionKinematics_, scene_->configuration(), touching)));
  } catch (const std::exception& e) {
    scene_->setHighlightedBodies({});
    statusBar()->showMessage(
        tr("Cannot check the collisions: %1").arg(QString::fromStdString(e.what())));
  }
}

void MainWindow::updateSelectionGlow() {
  if (!scene_ || !document_) return;
  const Selection s = inspector_->selection();
  const Model& model = scene_->model();
  std::vector<FrameIndex> bodies;
  auto add = [&](const std::string& frame) {
    if (const auto f = model.findFrame(frame)) bodies.push_back(*f);
  };
  switch (s.kind) {
    case Selection::Kind::Part:
      for (const Part& p : model.parts)
        if (p.prefix == s.part) bodies.insert(bodies.end(), p.bodies.begin(), p.bodies.end());
      break;
    case Selection::Kind::Link:
      add(s.name);
      break;
    case Selection::Kind::Gripper:
    case Selection::Kind::Handle:
    case Selection::Kind::Contact:
      if (const CellPart* part = partNamed(document_->cell(), s.part)) {
        const PartAnnotations a = annotationsOf(*part);
        auto linkOf = [&](const auto& list) {
          for (const auto& x : list)
            if (x.name == s.name) add(s.part + "/" + x.link);
        };
        if (s.kind == Selection::Kind::Gripper) linkOf(a.grippers);
        if (s.kind == Selection::Kind::Handle) linkOf(a.handles);
        if (s.kind == Selection::Kind::Contact) linkOf(a.contacts);
      }
      break;
    case Selection::Kind::None:
      break;
  }
  scene_->setSelectedBodies(bodies);
}

std::optional<SE3> MainWindow::gizmoPose() const {
  if (!document_ || replaying_) return std::nullopt;
  const Selection s = inspector_->selection();
  const CellPart* part = partNamed(document_->cell(), s.part);
  if (!part) return std::nullopt;
  const Model& model = *document_->model();
  if (s.kind == Selection::Kind::Part) {
    if (part->rootJoint == JointType::Fixed) return part->basePose;
    const auto root = floatingRootOf(model, part->prefix);
    if (!root) return std::nullopt;
    const Vector& q = document_->initialConfiguration();
    const int i = model.joints[std::size_t(*root)].idxQ;
    // Floating joint values: x y z, then the quaternion x y z w.
    return SE3(Eigen::Quaterniond(q[i + 6], q[i + 3], q[i + 4], q[i + 5]),
               Vector3(q[i], q[i + 1], q[i + 2]));
  }
  if (s.kind != Selection::Kind::Handle && s.kind != Selection::Kind::Gripper) return std::nullopt;
  const PartAnnotations a = annotationsOf(*part);
  std::optional<std::pair<std::string, SE3>> local;  // link, position
  if (s.kind == Selection::Kind::Handle) {
    for (const HandleAnnotation& h : a.handles)
      if (h.name == s.name) local.emplace(h.link, h.position);
  } else {
    for (const GripperAnnotation& g : a.grippers)
      if (g.name == s.name) local.emplace(g.link, g.position);
  }
  if (!local) return std::nullopt;
  const auto frame = model.findFrame(part->prefix + "/" + local->first);
  if (!frame) return std::nullopt;
  Data data(model);
  framesForwardKinematics(model, data, document_->initialConfiguration());
  return data.oMf[std::size_t(*frame)] * local->second;
}

void MainWindow::updateGizmo() {
  viewport_->setGizmo(gizmoPose(), gizmoLocalAxes_->isChecked());
}

void MainWindow::dragSelectionTo(const SE3& pose) {
  if (!document_) return;
  const Selection s = inspector_->selection();
  const CellPart* part = partNamed(document_->cell(), s.part);
  if (!part) return;
  // The first move of a drag starts a new undo step; the next ones merge into it.
  if (!gizmoDragOpen_) document_->closeMerge();
  gizmoDragOpen_ = true;
  try {
    if (s.kind == Selection::Kind::Part) {
      if (part->rootJoint == JointType::Fixed)
        document_->execute(editor::setBasePose(part->prefix, pose));
      else
        document_->execute(editor::setObjectPose(editor::JointRole::Initial, part->prefix, pose));
    } else if (s.kind == Selection::Kind::Handle || s.kind == Selection::Kind::Gripper) {
      document_->execute(editor::setAnnotationWorldPose(part->prefix,
                                                        s.kind == Selection::Kind::Handle
                                                            ? editor::FrameAnnotation::Handle
                                                            : editor::FrameAnnotation::Gripper,
                                                        s.name, pose));
    }
  } catch (const std::exception& e) {
    statusBar()->showMessage(tr("Move refused: %1").arg(QString::fromStdString(e.what())));
    return;
  }
  updateGizmo();
}

void MainWindow::viewportMenu(QPoint globalPosition) {
  QMenu menu(this);
  menu.setObjectName("viewportMenu");
  menu.addAction(tr("&Fit"), viewport_, &Viewport::fitLastView);
  const Selection s = inspector_->selection();
  const CellPart* object =
      document_ && s.kind == Selection::Kind::Part ? partNamed(document_->cell(), s.part) : nullptr;
  if (object && object->kind == PartKind::Object && !annotationsOf(*object).contacts.empty()) {
    const std::optional<SE3> pose = gizmoPose();
    QMenu* place = menu.addMenu(tr("&Snap onto support"));
    place->setObjectName("snapOntoSupportMenu");
    for (const CellPart& p : document_->cell().parts) {
      if (p.prefix == object->prefix) continue;
      for (const ContactAnnotation& c : annotationsOf(p).contacts) {
        const std::string support = p.prefix + "/" + c.name;
        QAction* a = place->addAction(QString::fromStdString(support), this, [=, this] {
          // Where the object is now, in x and y, keeping its turn about the vertical.
          editor::PlaceRequest request;
          request.object = object->prefix;
          request.support = support;
          if (pose) {
            request.x = pose->t.x();
            request.y = pose->t.y();
            request.yaw = std::atan2(pose->R(1, 0), pose->R(0, 0));
          }
          try {
            document_->execute(editor::placeObject(request));
            statusBar()->showMessage(
                tr("%1 placed on %2.")
                    .arg(QString::fromStdString(request.object), QString::fromStdString(support)));
          } catch (const std::exception& e) {
            statusBar()->showMessage(tr("Place refused: %1").arg(QString::fromStdString(e.what())));
            showError(tr("Cannot place the object"), e);
          }
        });
        a->setObjectName(QString::fromStdString("placeOn:" + support));
      }
    }
    if (place->isEmpty()) place->setEnabled(false);
  }
  menu.exec(globalPosition);
}

void MainWindow::rebuildTree() {
  const QSignalBlocker block(tree_);
  // The current item is found again after the rebuild (by kind, part and name).
  QVariantList current;
  if (QTreeWidgetItem* item = tree_->currentItem())
    for (int k = 0; k < 3; ++k) current << item->data(0, kSelectionRole + k);
  tree_->clear();
  if (!document_) return;
  const CellDescription& cell = document_->cell();
  const Model& model = *document_->model();
  const std::pair<PartKind, QString> groups[] = {{PartKind::Robot, tr("Robots")},
                                                 {PartKind::Object, tr("Objects")},
                                                 {PartKind::Environment, tr("Environment")}};
  for (const auto& [kind, title] : groups) {
    auto* group = new QTreeWidgetItem(tree_, {title});
    group->setData(0, kSelectionRole, int(Selection::Kind::None));
    for (const CellPart& part : cell.parts) {
      if (part.kind != kind) continue;
      auto* p = addItem(group, QString::fromStdString(part.prefix), Selection::Kind::Part,
                        part.prefix, part.prefix);
      auto* links = addItem(p, tr("Links"), Selection::Kind::None, part.prefix, "");
      for (const Part& mp : model.parts)
        if (mp.prefix == part.prefix)
          for (FrameIndex f : mp.bodies)
            addItem(links,
                    QString::fromStdString(model.frames[f].name.substr(part.prefix.size() + 1)),
                    Selection::Kind::Link, part.prefix, model.frames[f].name);
      const PartAnnotations a = annotationsOf(part);
      auto section = [&](const QString& name, Selection::Kind k, const auto& list) {
        if (list.empty()) return;
        auto* s = addItem(p, name, Selection::Kind::None, part.prefix, "");
        for (const auto& x : list)
          addItem(s, QString::fromStdString(x.name), k, part.prefix, x.name);
      };
      section(tr("Grippers"), Selection::Kind::Gripper, a.grippers);
      section(tr("Handles"), Selection::Kind::Handle, a.handles);
      section(tr("Contact surfaces"), Selection::Kind::Contact, a.contacts);
    }
  }
  tree_->expandToDepth(1);
  if (current.isEmpty()) return;
  for (QTreeWidgetItemIterator it(tree_); *it; ++it) {
    bool same = true;
    for (int k = 0; k < 3; ++k) same = same && (*it)->data(0, kSelectionRole + k) == current[k];
    if (same) {
      tree_->setCurrentItem(*it);
      return;
    }
  }
  inspector_->setSelection(Selection());  // the selected item is gone (removed, renamed)
  updateSelectionGlow();
  updateGizmo();
}

void MainWindow::selectTreeItem(QTreeWidgetItem* item) {
  Selection s;
  if (item) {
    s.kind = Selection::Kind(item->data(0, kSelectionRole).toInt());
    s.part = item->data(0, kSelectionRole + 1).toString().toStdString();
    s.name = item->data(0, kSelectionRole + 2).toString().toStdString();
  }
  inspector_->setSelection(s);
  updateSelectionGlow();
  updateGizmo();
  viewport_->refresh();
}

void MainWindow::importDialog(PartKind kind) {
  if (!document_) {
    QMessageBox::information(this, tr("Import"),
                             tr("Open a project or start from an example first: parts are "
                                "imported into the open project."));
    return;
  }
  ImportDialog dialog(kind, this);
  if (dialog.exec() != QDialog::Accepted) return;
  const ImportRequest request = dialog.request();
  std::string prefix;
  try {
    CellPart part = partFor(request);
    prefix = part.prefix;
    document_->execute(editor::importPart(std::move(part)));
  } catch (const std::exception& e) {
    statusBar()->showMessage(tr("Import refused: %1").arg(QString::fromStdString(e.what())));
    showError(tr("Cannot import"), e);
    return;
  }
  selectItem({Selection::Kind::Part, prefix, prefix});
  viewport_->fitLastView();
  statusBar()->showMessage(tr("Imported %1 '%2' from %3.")
                               .arg(toString(kind), QString::fromStdString(prefix),
                                    QString::fromStdString(request.file.string())));
}

void MainWindow::addContactFromFace(const FacePick& pick) {
  if (!document_) return;
  if (pick.face < 0) {
    statusBar()->showMessage(
        tr("%1/%2: no flat face there (a sphere or the side of a cylinder).")
            .arg(QString::fromStdString(pick.part), QString::fromStdString(pick.link)));
    return;
  }
  const CellPart* part = nullptr;
  for (const CellPart& p : document_->cell().parts)
    if (p.prefix == pick.part) part = &p;
  if (!part) return;
  const PartAnnotations a = annotationsOf(*part);
  std::string name = pick.link + "_face";
  auto used = [&a](const std::string& n) {
    return std::any_of(a.contacts.begin(), a.contacts.end(),
                       [&n](const ContactAnnotation& c) { return c.name == n; });
  };
  for (int k = 2; used(name); ++k) name = pick.link + "_face_" + std::to_string(k);
  try {
    document_->execute(editor::addContact(
        pick.part, editor::contactFromFace(*part, pick.link, pick.geometry, pick.face, name)));
  } catch (const std::exception& e) {
    statusBar()->showMessage(tr("Edit refused: %1").arg(QString::fromStdString(e.what())));
    showError(tr("Cannot make a contact from this face"), e);
    return;
  }
  selectItem({Selection::Kind::Contact, pick.part, name});
  statusBar()->showMessage(tr("Contact %1/%2 added (face %3 of collision geometry %4 of %5).")
                               .arg(QString::fromStdString(pick.part), QString::fromStdString(name))
                               .arg(pick.face)
                               .arg(pick.geometry)
                               .arg(QString::fromStdString(pick.link)));
}

void MainWindow::focusSubjects(const QStringList& subjects) {
  if (!document_) return;
  const Model& model = *document_->model();
  // The first subject the scene tree shows is selected; the bodies of every subject framed.
  std::vector<std::string> bodies;
  std::optional<Selection> chosen;
  for (const QString& text : subjects) {
    const std::string subject = text.toStdString();
    std::optional<Selection> s;
    const auto slash = subject.find('/');
    const std::string prefix = subject.substr(0, slash);
    const CellPart* part = nullptr;
    for (const CellPart& p : document_->cell().parts)
      if (p.prefix == prefix) part = &p;
    if (!part) continue;  // "rule N"
    const int partIndex = [&] {
      for (std::size_t k = 0; k < model.parts.size(); ++k)
        if (model.parts[k].prefix == prefix) return int(k);
      return -1;
    }();
    if (slash == std::string::npos) {
      s = Selection{Selection::Kind::Part, prefix, prefix};
      if (partIndex >= 0)
        for (FrameIndex f : model.parts[std::size_t(partIndex)].bodies)
          bodies.push_back(model.frames[std::size_t(f)].name);
    } else {
      const std::string name = subject.substr(slash + 1);
      const PartAnnotations a = annotationsOf(*part);
      auto bodyOfLink = [&](const std::string& link) { bodies.push_back(prefix + "/" + link); };
      auto annotation = [&](const auto& list, Selection::Kind kind) {
        for (const auto& x : list)
          if (!s && x.name == name) {
            s = Selection{kind, prefix, name};
            bodyOfLink(x.link);
          }
      };
      annotation(a.handles, Selection::Kind::Handle);
      annotation(a.grippers, Selection::Kind::Gripper);
      annotation(a.contacts, Selection::Kind::Contact);
      if (!s && model.findFrame(subject)) {
        s = Selection{Selection::Kind::Link, prefix, subject};
        bodies.push_back(subject);
      }
      if (!s && model.findJoint(subject)) {
        // A joint: its part, whose inspector has the joint's slider; the joint's child body.
        s = Selection{Selection::Kind::Part, prefix, prefix};
        const JointIndex j = *model.findJoint(subject);
        for (const Frame& f : model.frames)
          if (f.type == FrameType::Body && f.parentJoint == j) bodies.push_back(f.name);
      }
    }
    if (s && !chosen) chosen = s;
  }
  if (chosen) selectItem(*chosen);
  viewport_->frameBodies(bodies);
}

void MainWindow::selectItem(const Selection& s) {
  for (QTreeWidgetItemIterator it(tree_); *it; ++it)
    if (Selection::Kind((*it)->data(0, kSelectionRole).toInt()) == s.kind &&
        (*it)->data(0, kSelectionRole + 1).toString().toStdString() == s.part &&
        (*it)->data(0, kSelectionRole + 2).toString().toStdString() == s.name) {
      tree_->setCurrentItem(*it);
      tree_->scrollToItem(*it);
      return;
    }
}

void MainWindow::selectBody(const QString& frameName) {
  for (QTreeWidgetItemIterator it(tree_); *it; ++it)
    if (Selection::Kind((*it)->data(0, kSelectionRole).toInt()) == Selection::Kind::Link &&
        (*it)->data(0, kSelectionRole + 2).toString() == frameName) {
      tree_->setCurrentItem(*it);
      statusBar()->showMessage(tr("Selected %1").arg(frameName));
      return;
    }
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
  Selection s;
  if (QTreeWidgetItem* item = tree_->currentItem())
    s.part = item->data(0, kSelectionRole + 1).toString().toStdString();
  const CellPart* part = nullptr;
  for (const CellPart& p : document_->cell().parts)
    if (p.prefix == s.part) part = &p;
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
