// The studio's panels (private to afford::gui): each one view of the StudioDocument, updated on
// its change signals; every change a panel makes is an editor command given to
// StudioDocument::execute.
#pragma once

#include <QDialog>
#include <QElapsedTimer>
#include <QGraphicsView>
#include <QThread>
#include <QWidget>
#include <array>
#include <atomic>
#include <functional>
#include <optional>
#include <variant>
#include <vector>

#include "afford/editor/geometry.hpp"
#include "afford/graph/graph.hpp"
#include "afford/gui/studio_document.hpp"
#include "afford/planning/diagnostics.hpp"
#include "afford/planning/plugin.hpp"
#include "afford/planning/trajectory_export.hpp"
#include "afford/storage/run.hpp"

class QComboBox;
class QDoubleSpinBox;
class QFormLayout;
class QLabel;
class QLineEdit;
class QListWidget;
class QPlainTextEdit;
class QProgressBar;
class QPushButton;
class QScrollArea;
class QSlider;
class QSpinBox;
class QTableWidget;
class QTabWidget;
class QTimer;
class QToolButton;
class QTreeWidget;
class QGraphicsScene;

namespace afford::gui {

/// What the scene tree or a pick selected.
struct Selection {
  enum class Kind { None, Part, Link, Gripper, Handle, Contact };
  Kind kind = Kind::None;
  std::string part;  ///< prefix
  std::string name;  ///< annotation name or prefixed link (frame) name
};

/// Numeric fields of the selection, each edit an editor command. Joint sliders and object poses
/// edit the initial configuration and the goal; a robot's or environment's base pose; handle,
/// gripper and contact fields (name, pose, clearance, mask) edit the annotation; a link adds
/// handles and grippers and lists handle suggestions; an object is placed on a support; a
/// handle is grasped by a gripper for the initial configuration; Remove buttons remove.
class Inspector : public QWidget {
  Q_OBJECT
 public:
  explicit Inspector(QWidget* parent = nullptr);
  void setDocument(StudioDocument* document);
  void setSelection(const Selection& selection);
  const Selection& selection() const { return selection_; }
  /// Rereads the values of the fields (after an edit, an undo or a redo).
  void refreshValues();
  /// Reports an edit the document refused (the document is unchanged).
  std::function<void(const std::exception&)> onError;
  /// Asks the window to select an item (an annotation just added or renamed).
  std::function<void(const Selection&)> onSelect;

 private:
  void rebuild();
  void populate();
  void addPartFields(const CellPart& part);
  void addPlaceFields(const CellPart& object, JointIndex rootJoint);
  void addLinkFields(const CellPart& part, const std::string& frame);
  void addPoseFields(const QString& key, const std::function<SE3()>& get,
                     const std::function<void(const SE3&)>& set);
  /// A gripper's approach direction (its frame's x-axis) chosen among its link's axes.
  void addApproachChoice(
      const QString& key,
      const std::function<std::variant<HandleAnnotation, GripperAnnotation>()>& current,
      const std::function<bool(std::variant<HandleAnnotation, GripperAnnotation>)>& put);
  /// A gripper's finger joints: open and closed values per joint, a joint to add, and the
  /// fingers the part's SRDF and URDF give (editor::suggestFingers).
  void addFingerFields(const std::string& prefix, const std::string& link,
                       const std::function<GripperAnnotation()>& current,
                       const std::function<bool(GripperAnnotation)>& put);
  /// A number field; without `set`, an input read by a button (not refreshed).
  QDoubleSpinBox* addNumber(const QString& key, const QString& label, double minimum,
                            double maximum, int decimals, const std::function<double()>& get,
                            const std::function<void(double)>& set);
  QPushButton* addButton(const QString& key, const QString& text,
                         const std::function<void()>& onClick);
  QComboBox* addChoice(const QString& key, const QString& label,
                       const std::vector<std::string>& items);
  void addNameField(const QString& key, const std::string& name,
                    const std::function<void(const std::string&)>& rename);
  /// Executes `command`; reports a refusal through onError. Returns whether it applied.
  bool applyEdit(editor::CommandPtr command);
  void select(const Selection& selection);
  void closeMerge() {
    if (document_) document_->closeMerge();
  }
  StudioDocument* document_ = nullptr;
  Selection selection_;
  QScrollArea* scroll_ = nullptr;
  QFormLayout* form_ = nullptr;
  QWidget* body_ = nullptr;
  std::vector<std::function<void()>> updaters_;
  std::vector<editor::HandleProposal> proposals_;
};

/// The task: initial and goal values of the joints the cell lists, the parts' named
/// configurations (SRDF group_states, "arm/home") applied as initial, goal or home values
/// (editor::setNamedState), and the task diagnostics (core's diagnoseCell, as `afford check`
/// runs it), recomputed 300 ms after the edits pause.
/// The Task panel's section for the task's collision statements and preplacement distances
/// (task_collision_box.cpp): a list of the margins by pair type, the margins of parts, links
/// and pairs, the disabled pairs and the preplacement distances; a row to set one (kind, names,
/// value) and to remove the selected one. Every change is an editor command.
class TaskCollisionBox : public QWidget {
  Q_OBJECT
 public:
  explicit TaskCollisionBox(QWidget* parent = nullptr);
  void setDocument(StudioDocument* document);
  /// Reports an edit the document refused (the document is unchanged).
  std::function<void(const std::exception&)> onError;
  /// Rereads the task's statements.
  void refresh();

 private:
  void run(const std::function<editor::CommandPtr()>& make);
  /// The command of the Set button; throws std::invalid_argument for names that do not fit.
  editor::CommandPtr setCommand() const;
  /// The command removing the selected statement; throws when none is selected.
  editor::CommandPtr removeCommand() const;
  StudioDocument* document_ = nullptr;
  QTreeWidget* list_ = nullptr;
  QComboBox* kind_ = nullptr;
  QLineEdit* names_ = nullptr;
  QDoubleSpinBox* value_ = nullptr;
};

class TaskPanel : public QWidget {
  Q_OBJECT
 public:
  explicit TaskPanel(QWidget* parent = nullptr);
  void setDocument(StudioDocument* document);
  /// Reports an edit the document refused (the document is unchanged).
  std::function<void(const std::exception&)> onError;
  /// Rereads the joint values and schedules the diagnostics.
  void refresh();
  /// Recomputes the diagnostics now (the timer's work) and shows them.
  void runDiagnostics();
  /// The document revision the list shows the diagnostics of (none yet: nullopt). Also the
  /// list's "diagnosedRevision" property.
  std::optional<std::uint64_t> diagnosedRevision() const { return diagnosedRevision_; }
  const std::vector<Diagnostic>& diagnostics() const { return diagnostics_; }

 signals:
  /// A diagnostic was clicked: its subjects (prefixed names: parts, links, joints, handles,
  /// grippers, "rule N").
  void subjectsActivated(const QStringList& subjects);

 private:
  /// Refills the named configurations from the document's model.
  void refreshNamedStates();
  StudioDocument* document_ = nullptr;
  QTreeWidget* list_ = nullptr;
  /// The task's velocity and acceleration scaling (set-speed-scaling when applied).
  QDoubleSpinBox* velocityScaling_ = nullptr;
  QDoubleSpinBox* accelerationScaling_ = nullptr;
  /// Refills the joints whose limits can be overridden from the document's model.
  void refreshLimitJoints();
  /// Shows the chosen joint's override (a free root: its bounds) in the limit fields.
  void showLimitsOf(const QString& joint);
  /// A joint's limit override: the joint, and lower, upper, velocity and acceleration as lists
  /// of numbers (empty: the URDF's); set-joint-limits or clear-joint-limits when applied.
  QComboBox* limitJoint_ = nullptr;
  QLineEdit* limitFields_[4] = {nullptr, nullptr, nullptr, nullptr};
  QComboBox* namedState_ = nullptr;
  QComboBox* namedRole_ = nullptr;
  QTreeWidget* diagnosticsList_ = nullptr;
  QLabel* summary_ = nullptr;
  QLabel* detail_ = nullptr;  ///< the clicked diagnostic's message and fix
  QTimer* timer_ = nullptr;
  std::vector<Diagnostic> diagnostics_;
  std::optional<std::uint64_t> diagnosedRevision_;
  TaskCollisionBox* collision_ = nullptr;
};

/// The constraint graph laid out by Graphviz (dot) in a view with zoom (wheel, +/-), pan (drag)
/// and fit; state and transition names at a readable size whatever the zoom, each shown where
/// it covers no other name (more of them as one zooms in). A run's transitions are coloured by its
/// statistics (successes over tries, width by tries) and those of its path drawn thick; during
/// replay the state and transition being followed are outlined in blue. A click on a transition
/// shows its statistics and selects it in the Weights tab (its chain's row) and its deciding rule
/// in the Rules tab. The graph's weights and rules are edited here (setGraphWeight, setGraphRules).
class GraphPanel : public QWidget {
  Q_OBJECT
 public:
  explicit GraphPanel(QWidget* parent = nullptr);
  /// Shows the document's graph (no run highlighted), laid out 300 ms later when the panel is
  /// visible (edits in a row lay out once), else when it is shown.
  void setDocument(StudioDocument* document);
  /// Lays out the graph if it changed since the last layout. Throws what buildProblem throws.
  void ensureLayout();
  /// Highlights the states and transitions `run` went through and shows its statistics.
  void showRun(const storage::RunRecord& run);
  int highlightedStates() const { return highlighted_; }
  /// The transition being followed during replay (graph name; empty or unknown: none): its
  /// state (the one its motion lies in) and its edge are outlined.
  void setCurrentTransition(const std::string& name);
  /// The state outlined as current, -1 when none.
  StateIndex currentState() const { return currentState_; }
  /// As a click on the transition: its statistics under the view, its row in the Weights tab
  /// and its deciding rule in the Rules tab selected. Returns false for a name the graph does
  /// not have.
  bool selectTransition(const std::string& name);
  /// The transition last selected (graph name, empty when none).
  std::string selectedTransition() const;
  /// Fits the whole graph in the view (and keeps it fitted on resize until the next zoom).
  void fitGraph();
  /// The view's scale (1: one scene point per pixel).
  double zoom() const;
  /// Reports an edit of a weight or of the rules the document refused.
  std::function<void(const std::exception&)> onError;

 protected:
  /// Keeps the whole graph in view until the user zooms (the first layout happens before the
  /// dock has a size).
  void resizeEvent(QResizeEvent* event) override;
  void showEvent(QShowEvent* event) override;

 private:
  void layout();
  /// The weights of the graph's transitions and chains, the rules of the cell.
  void fillTables();
  void appendRule(const GraphRule& rule);
  /// Pens of every edge and state from the run's statistics, its path and the current one.
  void applyStyles();
  /// Shows the names that overlap no other shown name on screen (states before transitions).
  void updateLabelVisibility();
  void zoomBy(double factor);
  /// The transition whose edge passes within a few pixels of view point `position`, or -1.
  TransitionIndex transitionNear(QPoint position) const;
  StudioDocument* document_ = nullptr;
  QGraphicsScene* scene_ = nullptr;
  QTableWidget* weights_ = nullptr;
  QTableWidget* rules_ = nullptr;
  QTabWidget* tabs_ = nullptr;
  QLabel* details_ = nullptr;
  bool filling_ = false;
  QGraphicsView* view_ = nullptr;
  QTableWidget* statistics_ = nullptr;
  std::vector<QGraphicsItem*> stateItems_;
  std::vector<std::vector<QGraphicsItem*>> transitionItems_;
  std::vector<QGraphicsItem*> transitionLabels_;
  /// State names with their rank for the overlap test (0: grasp states, 1: waypoints).
  std::vector<std::pair<QGraphicsItem*, int>> stateLabels_;
  /// Of the run shown, per transition (tries 0 when none or not tried).
  std::vector<TransitionStatistics> statisticsOf_;
  std::vector<char> onPath_;
  StateIndex currentState_ = -1;
  TransitionIndex currentTransition_ = -1;
  TransitionIndex selected_ = -1;
  bool fitted_ = true;  ///< the view follows resizes until the user zooms
  int highlighted_ = 0;
  bool stale_ = false;
  QTimer* relayout_ = nullptr;
};

/// The solve worker: builds the problem, solves and stores the run on its own connection.
class SolveWorker : public QThread {
  Q_OBJECT
 public:
  SolveWorker(std::filesystem::path path, CellDescription cell, SolveSettings settings,
              QObject* parent);
  std::atomic<bool> cancel{false};
  /// After finished(): the stored run, or the error text.
  storage::RunId storedRun = 0;
  std::optional<PlannerStatus> status;
  PlannerStatistics statistics;
  std::string planner;  ///< whose statistics these are (SolveOutcome::winningPlanner)
  QString error;

 signals:
  void progress(qint64 iterations, qulonglong nodes, qulonglong leaves, double elapsed);

 protected:
  void run() override;

 private:
  std::filesystem::path path_;
  CellDescription cell_;
  SolveSettings settings_;
  QElapsedTimer lastReport_;
};

/// Planner choice, its parameters (a form generated from the declared parameters), limits,
/// Solve and Cancel with live progress, and the solve log.
class SolvePanel : public QWidget {
  Q_OBJECT
 public:
  explicit SolvePanel(QWidget* parent = nullptr);
  void setDocument(StudioDocument* document);
  bool solving() const { return worker_ != nullptr; }
  /// Starts a solve of the document as saved (asks to save first when modified).
  void solve();
  void cancel();
  std::function<void(const std::exception&)> onError;

 signals:
  /// A run was stored (solved or not).
  void solveFinished(qint64 run, bool solved);

 private:
  void rebuildParameters();
  void storeSettings();
  void finished();
  StudioDocument* document_ = nullptr;
  QComboBox* planner_ = nullptr;
  QFormLayout* parameters_ = nullptr;
  QWidget* parametersBox_ = nullptr;
  QToolButton* advanced_ = nullptr;
  QDoubleSpinBox* timeLimit_ = nullptr;
  QSpinBox* seed_ = nullptr;
  QSpinBox* threads_ = nullptr;
  QPushButton* solveButton_ = nullptr;
  QPushButton* cancelButton_ = nullptr;
  QLabel* progress_ = nullptr;
  QPlainTextEdit* log_ = nullptr;
  SolveWorker* worker_ = nullptr;
  std::vector<std::function<std::string()>> assignments_;
  bool updating_ = false;
};

/// The stored runs with their statistics; picking one plays it, selecting two compares them.
class RunsPanel : public QWidget {
  Q_OBJECT
 public:
  explicit RunsPanel(QWidget* parent = nullptr);
  void setDocument(StudioDocument* document);
  void refresh();
  void selectRun(storage::RunId id);
  /// Shows runs `a` and `b` side by side in the comparison table: status, planner, seed,
  /// statistics, path lengths, duration, and every setting that differs. Throws what loading
  /// a run throws.
  void compare(storage::RunId a, storage::RunId b);
  std::function<void(const std::exception&)> onError;

 signals:
  /// One run selected (several: none picked; Compare takes two).
  void runPicked(qint64 run);

 private:
  StudioDocument* document_ = nullptr;
  QTableWidget* table_ = nullptr;
  QPushButton* compareButton_ = nullptr;
  QTableWidget* comparison_ = nullptr;
};

/// Scrub and play a run's trajectory at a chosen speed, with the transition being followed and
/// the gripper events.
class TimelinePanel : public QWidget {
  Q_OBJECT
 public:
  explicit TimelinePanel(QWidget* parent = nullptr);
  /// Loads `run`'s trajectory for `model`; `graph` (of the same cell; may be null) names its
  /// segments in plain words (segment_labels.hpp), the graph names going to the tooltip.
  /// Throws std::invalid_argument when the run has no trajectory or its coordinates are not
  /// the model's.
  void setRun(std::shared_ptr<const Model> model, const storage::RunRecord& run,
              const Graph* graph = nullptr);
  /// The plain-word label of the segment at the current time (empty without a run).
  QString currentStep() const;
  void clear();
  bool hasRun() const { return trajectory_.has_value(); }
  double duration() const { return trajectory_ ? trajectory_->duration : 0.0; }
  /// Moves to `time` (clamped) and emits configurationAt.
  void seek(double time);
  double currentTime() const { return current_; }
  /// The graph name of the transition followed at the current time (empty when unlabelled or
  /// no run is loaded).
  std::string currentTransition() const;

 signals:
  void configurationAt(const Vector& q);

 private:
  void step();
  std::shared_ptr<const Model> model_;
  std::optional<storage::RunTrajectory> trajectory_;
  TrajectoryExport samples_;        ///< the trajectory's times and segments, for the labels
  std::vector<std::string> steps_;  ///< per sample; empty without a graph
  QSlider* slider_ = nullptr;
  QPushButton* play_ = nullptr;
  QComboBox* speed_ = nullptr;
  QLabel* time_ = nullptr;
  QLabel* segment_ = nullptr;
  QListWidget* events_ = nullptr;
  QTimer* timer_ = nullptr;
  QElapsedTimer clock_;
  double playStart_ = 0.0;
  double current_ = 0.0;
};

/// What File > Import asks for.
struct ImportRequest {
  PartKind kind = PartKind::Robot;
  std::string prefix;          ///< empty: the file's stem
  std::filesystem::path file;  ///< URDF; for an object also a bare mesh (STL, DAE, OBJ, ...)
  std::filesystem::path srdf;  ///< optional
  SE3 pose;                    ///< robots and environments: base pose
  Vector3 lower = Vector3(-2, -2, 0), upper = Vector3(2, 2, 2);  ///< objects: root bounds
};

/// Whether `file` is read as a bare mesh (by its extension).
bool isMeshFile(const std::filesystem::path& file);
/// The part `request` describes, sources read and meshes embedded (editor/import.hpp). Throws
/// ImportError naming an unreadable or malformed file, std::invalid_argument for no file or a
/// mesh given for a robot or an environment.
CellPart partFor(const ImportRequest& request);

/// File > Import's form: name, URDF or mesh, SRDF, base pose or object bounds.
class ImportDialog : public QDialog {
  Q_OBJECT
 public:
  explicit ImportDialog(PartKind kind, QWidget* parent = nullptr);
  ImportRequest request() const;

 private:
  PartKind kind_;
  QLineEdit* prefix_ = nullptr;
  QLineEdit* file_ = nullptr;
  QLineEdit* srdf_ = nullptr;
  std::array<QDoubleSpinBox*, 4> pose_{};
  std::array<QDoubleSpinBox*, 3> lower_{}, upper_{};
};

/// The planner registry of the studio (plugins beside the executable, in the install and in
/// AFFORD_PLUGIN_PATH), loaded once; load errors are kept for the solve log.
const PluginRegistry& studioPlugins(std::vector<std::string>* loadErrors = nullptr);

}  // namespace afford::gui
