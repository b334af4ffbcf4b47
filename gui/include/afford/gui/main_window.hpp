/// @file main_window.hpp
/// The studio's main window: scene tree, 3D viewport, inspector, and the Task, Graph, Solve,
/// Runs and Timeline panels as dock widgets, around one StudioDocument.
///
/// Errors from the project (a damaged file, a bad edit, a failed export) are caught here, at
/// the GUI boundary, and shown in a message box; nothing below throws into Qt's event loop.
///
/// Thread safety: GUI thread only; the solve runs in a worker thread of its own.
#pragma once

#include <QMainWindow>
#include <QString>
#include <memory>
#include <optional>
#include <vector>

#include "afford/gui/studio_document.hpp"

class QAction;
class QComboBox;
class QMenu;
class QTreeWidget;
class QTreeWidgetItem;
class QLabel;

namespace afford {
class CollisionModel;
class CollisionData;
struct Data;
}  // namespace afford

namespace afford::render {
class Scene;
class ReplayCollisions;
}  // namespace afford::render

namespace afford::gui {

class Viewport;
class Inspector;
class TaskPanel;
class GraphPanel;
class SolvePanel;
class RunsPanel;
class TimelinePanel;
struct Selection;
struct FacePick;

class MainWindow : public QMainWindow {
  Q_OBJECT
 public:
  explicit MainWindow(QWidget* parent = nullptr);
  ~MainWindow() override;

  /// Opens a project; on failure shows an error dialog and keeps the current document.
  /// Returns whether it opened.
  bool openFile(const QString& path);
  /// Saves the document; on failure shows an error dialog. Returns whether it saved.
  bool save();
  StudioDocument* document() const { return document_.get(); }
  Viewport* viewport() const { return viewport_; }
  /// Writes the viewport's picture to a PNG file. Returns whether it was written.
  bool saveViewportImage(const QString& path);
  /// The scene the viewport shows (null without a document).
  const std::shared_ptr<render::Scene>& scene() const { return scene_; }

  /// Interactive (the default): errors open a message box. Not interactive (scripted
  /// screenshots): no modal dialog ever opens; errors go to standard error and lastError().
  void setInteractive(bool interactive) { interactive_ = interactive; }
  bool interactive() const { return interactive_; }
  /// The text of the last error shown (empty when none).
  const QString& lastError() const { return lastError_; }
  /// Selects run `id` in the Runs panel (the timeline and the graph panel follow). Returns
  /// false when the document has no such run.
  bool showRun(qint64 id);
  /// The document's run numbers, for messages ("runs 1, 2, 3" or "no runs").
  QString runList() const;
  /// Moves the timeline to `time` seconds of the run it shows. Returns false when it shows
  /// none.
  bool showRunAt(double time);
  /// Brings the panel `name` (graph, task, solve or runs) to the front. Returns false for
  /// another name.
  bool raisePanel(const QString& name);
  /// File > Export > Trajectory without its file dialog: the latest solved run to `path` as
  /// JSON, or as CSV with the events file beside it (session::writeRunTrajectory, the files
  /// `afford export` writes). Returns whether it was written; errors as showError.
  bool exportTrajectoryTo(const QString& path, bool csv);

 protected:
  void closeEvent(QCloseEvent* event) override;

 private:
  void buildMenus();
  void buildDocks();
  void setDocument(std::unique_ptr<StudioDocument> document);
  void rebuildScene();
  void rebuildTree();
  void selectTreeItem(QTreeWidgetItem* item);
  void selectBody(const QString& frameName);
  /// Contact-from-face tool: a contact surface from the picked face (editor::contactFromFace,
  /// addContact), then selected.
  void addContactFromFace(const FacePick& pick);
  /// A diagnostic's subjects clicked: the first one the tree shows selected, the bodies of all
  /// framed in the viewport.
  void focusSubjects(const QStringList& subjects);
  /// Makes the tree item of `selection` current (the inspector follows); none: no change.
  void selectItem(const Selection& selection);
  void showConfiguration(const Vector& q);
  /// View > Follow the gripper: centres the view on the gripper that moved most since the
  /// last frame.
  void followGripper();
  /// Colliding pairs in red: the bodies of render::collidingPairs at the scene's configuration
  /// (touching within 1e-6 m is not colliding) highlighted; while a run replays, without the
  /// pairs the transition being followed allows (render::ReplayCollisions).
  void updateCollisions();
  /// (Re)builds the collision model of the overlay when the document's model or the task's
  /// margins or disabled pairs changed.
  void refreshCollisionModel();
  /// The selection's bodies glow (a part: all its bodies; a link; an annotation: its link).
  void updateSelectionGlow();
  /// The gizmo at the selection: an object's initial pose, a robot's or environment's base
  /// pose, a handle's or gripper's frame; hidden for anything else and while a run plays. In
  /// the world's axes, or the selection's own with View > Gizmo in local axes.
  void updateGizmo();
  std::optional<SE3> gizmoPose() const;
  /// A gizmo drag moved the selection to `pose`: the editor command for it (merged while the
  /// drag lasts; closeMerge on release).
  void dragSelectionTo(const SE3& pose);
  /// The viewport's context menu: fit, and "Place on" each support for a selected object.
  void viewportMenu(QPoint globalPosition);
  bool maybeSave();
  void addRecentFile(const QString& path);
  void updateRecentMenu();
  void updateTitle();
  void showError(const QString& title, const std::exception& error);
  void openDialog();
  void newFromExample(const QString& example);
  void exportTrajectory(bool csv);
  bool writeTrajectory(const storage::RunRecord& run, const QString& path, bool csv);
  void exportSrdf();
  void exportDot();
  void exportImage();
  /// File > Import: the form, then importPart of the part it describes (selected, framed).
  void importDialog(PartKind kind);

  std::unique_ptr<StudioDocument> document_;
  std::shared_ptr<render::Scene> scene_;
  Viewport* viewport_ = nullptr;
  QTreeWidget* tree_ = nullptr;
  Inspector* inspector_ = nullptr;
  TaskPanel* task_ = nullptr;
  GraphPanel* graph_ = nullptr;
  SolvePanel* solve_ = nullptr;
  RunsPanel* runs_ = nullptr;
  TimelinePanel* timeline_ = nullptr;
  QMenu* recentMenu_ = nullptr;
  QMenu* viewMenu_ = nullptr;
  QAction* undoAction_ = nullptr;
  QAction* redoAction_ = nullptr;
  QAction* contactFromFace_ = nullptr;
  QAction* showFrames_ = nullptr;
  QAction* showContacts_ = nullptr;
  QAction* showGoal_ = nullptr;
  QAction* showCollision_ = nullptr;
  QAction* showApproach_ = nullptr;
  QAction* gizmoLocalAxes_ = nullptr;
  QAction* followGripper_ = nullptr;
  std::vector<Vector3> followed_;  ///< gripper positions at the last followed frame
  std::size_t followedIndex_ = 0;
  QComboBox* snapTranslation_ = nullptr;
  QComboBox* snapRotation_ = nullptr;
  /// For the colliding pairs: built with the document's model (the same Model pointer) and the
  /// task's margins and disabled pairs (rebuilt when they change).
  std::shared_ptr<const Model> collisionModelOf_;
  CollisionOptions collisionOptionsOf_;
  std::unique_ptr<CollisionModel> collision_;
  std::unique_ptr<CollisionData> collisionData_;
  std::unique_ptr<Data> collisionKinematics_;
  /// Built on the document's graph problem on first replay; dropped when it changes.
  std::unique_ptr<render::ReplayCollisions> replayCollisions_;
  bool gizmoDragOpen_ = false;  ///< a gizmo drag executed a command not yet closed
  QLabel* backendLabel_ = nullptr;
  bool replaying_ = false;  ///< the viewport shows a run's configuration, not the initial one
  bool interactive_ = true;
  QString lastError_;
};

}  // namespace afford::gui
