/// @file studio_document.hpp
/// The studio's one document: a project file opened for editing through afford::editor, its
/// Project's notifications adapted to Qt signals.
///
/// Every user action that changes the project is an editor command given to execute() (DESIGN
/// §8.9): the same commands `afford edit` runs, so the studio holds no edit the command line
/// cannot make. Undo, redo, their menu texts and the unsaved-changes flag are the Project's;
/// Save writes the cell, the settings and the command log (Project::save). Views only listen
/// to the typed change signals (§8.10), emitted after the Project reported a ChangeSet: Model
/// and Annotation changes rebuild the Model first, Task changes the built configurations.
///
/// Thread safety: a StudioDocument lives in the GUI thread. The solve worker never touches it:
/// it gets copies (cell, settings, path) and its own database connection, and the GUI thread
/// calls notifyRunStored() when it finished.
#pragma once

#include <QObject>
#include <QString>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "afford/cell/cell.hpp"
#include "afford/editor/project.hpp"
#include "afford/planning/planner.hpp"
#include "afford/planning/solve_settings.hpp"
#include "afford/storage/project_database.hpp"

namespace afford::gui {

class StudioDocument : public QObject {
  Q_OBJECT
 public:
  /// Opens a project file read-write (a file of an older schema is migrated, as by `afford`),
  /// loads its Project (cell, settings, command log) and builds its cell. Throws
  /// storage::StorageError for a file that is not a readable project, std::invalid_argument
  /// for a command log that is not the editor's, io::ImportError / std::invalid_argument when
  /// its cell does not build.
  static std::unique_ptr<StudioDocument> open(const std::filesystem::path& path);
  ~StudioDocument() override;

  const std::filesystem::path& path() const { return path_; }
  const editor::Project& project() const { return project_; }
  const CellDescription& cell() const { return project_.cell(); }
  const SolveSettings& settings() const { return project_.settings(); }
  /// The built cell: the Model and the initial configuration (rebuilt after Model and
  /// Annotation changes; the configuration after Task changes too).
  const std::shared_ptr<const Model>& model() const { return model_; }
  const Vector& initialConfiguration() const { return initial_; }
  /// The initial configuration with the goal joint values applied (objects at their goals).
  Vector goalConfiguration() const;
  /// The constraint graph's problem (no collision matrix: for views of the graph); built on
  /// first use, dropped when the model, annotations or task change. Throws what buildProblem
  /// throws.
  std::shared_ptr<const Problem> graphProblem() const;

  /// The stored runs, oldest first (as last read; notifyRunStored() rereads).
  const std::vector<storage::RunSummary>& runs() const { return runs_; }
  storage::RunRecord loadRun(storage::RunId id) const;
  /// The document's connection to its file, for reading runs and the stored cell (exports);
  /// edits go through execute() and save().
  const storage::ProjectDatabase& database() const { return *db_; }
  /// Another connection (the solve worker) stored a run: tells the Project (a Run change, not
  /// an edit), which rereads the runs and emits runsChanged.
  void notifyRunStored();

  /// The one entry point of every project change: runs `command` through the Project (merged
  /// with the previous one while a drag is open), rebuilds what depends on it and emits the
  /// change signals. Throws what the command throws (std::invalid_argument, ImportError) with
  /// the document unchanged; when the command applies but the cell then does not build, the
  /// command is undone (it stays on the redo branch) and the build error is thrown.
  void execute(editor::CommandPtr command);
  /// Ends a drag (slider or spin box released): the next command is a new undo step.
  void closeMerge() { project_.closeMerge(); }
  bool canUndo() const { return project_.canUndo(); }
  bool canRedo() const { return project_.canRedo(); }
  /// The description of the command Undo / Redo would act on ("move part 'box'").
  QString undoText() const { return undoText_; }
  QString redoText() const { return redoText_; }
  /// Nothing to undo / redo: no-op. Throws std::invalid_argument when replaying a stored
  /// log entry fails (the document is then unchanged).
  void undo();
  void redo();
  /// Whether the project differs from the file (the Project's dirty flag: undoing back to the
  /// saved state clears it).
  bool isModified() const { return project_.dirty(); }
  /// Writes the cell, the settings and the command log into the project file in one
  /// transaction (runs are stored as they complete). Throws storage::StorageError.
  void save();

 signals:
  /// Task change: the initial joint values (the built configuration was recomputed).
  void initialConfigurationChanged();
  /// Task change: the goal joint values.
  void goalChanged();
  /// Task change: graph rules, weights, the cell's name (the graph problem was dropped).
  void taskChanged();
  /// Model or Annotation change: the Model was rebuilt; every view of it must rebuild its
  /// scene, and the scene tree its items.
  void modelChanged();
  void settingsChanged();
  void runsChanged();
  void undoStateChanged();
  void modifiedChanged(bool modified);

 private:
  explicit StudioDocument(std::filesystem::path path, std::unique_ptr<storage::ProjectDatabase> db,
                          editor::Project project);
  void rebuild();
  void changed(const editor::ChangeSet& changes);
  void updateUndoTexts();

  std::filesystem::path path_;
  std::unique_ptr<storage::ProjectDatabase> db_;
  editor::Project project_;
  std::shared_ptr<const Model> model_;
  Vector initial_;
  mutable std::shared_ptr<const Problem> graphProblem_;
  std::vector<storage::RunSummary> runs_;
  QString undoText_, redoText_;
};

/// A joint's values read from `q`, in the layout of CellDescription::initialJointValues (an
/// angle for a continuous joint, x y theta for a planar one).
std::vector<double> jointValues(const Model& model, const Vector& q, JointIndex joint);

}  // namespace afford::gui
