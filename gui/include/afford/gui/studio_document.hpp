/// @file studio_document.hpp
/// The studio's one document: a project file opened for editing, adapted to Qt signals.
///
/// Today it wraps what the storage layer loads (the core CellDescription, the SolveSettings and
/// the runs of a storage::ProjectDatabase); when issue 7's afford::editor lands, its Project and
/// commands replace the edit classes below and apply()'s body, and nothing else of the studio
/// changes: every user action that changes the project is a DocumentEdit given to apply()
/// (DESIGN §8.9), and views only listen to the typed change signals (§8.10).
///
/// Thread safety: a StudioDocument lives in the GUI thread. The solve worker never touches it:
/// it gets copies (cell, settings, path) and its own database connection.
#pragma once

#include <QObject>
#include <QString>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "afford/cell/cell.hpp"
#include "afford/planning/planner.hpp"
#include "afford/planning/solve_settings.hpp"
#include "afford/storage/project_database.hpp"

namespace afford::gui {

/// What an edit changed, so each view redraws only what depends on it.
enum class ChangeKind {
  InitialConfiguration,  ///< CellDescription::initialJointValues
  Goal,                  ///< CellDescription::goalJointValues
  Annotations,           ///< grippers, handles, contacts of a part (the model is rebuilt)
  SolveSettings,         ///< planner, parameters, seed, limits
};

/// One undoable change of the project (DESIGN §8.9): typed, reversible, atomic, and mergeable
/// with the next edit of the same thing (a slider drag is one undo step).
class DocumentEdit {
 public:
  virtual ~DocumentEdit() = default;
  /// Menu text: "Undo <text>".
  virtual QString text() const = 0;
  virtual ChangeKind change() const = 0;
  /// Applies the edit to `cell` / `settings`. Throws std::invalid_argument when the edit does
  /// not fit the project (an unknown joint, a value count that does not match).
  virtual void redo(CellDescription& cell, SolveSettings& settings) const = 0;
  virtual void undo(CellDescription& cell, SolveSettings& settings) const = 0;
  /// Absorbs `next` (done right after this one) when both edit the same thing; then this edit
  /// goes from its own `before` to next's `after`.
  virtual bool mergeWith(const DocumentEdit& next) {
    (void)next;
    return false;
  }
};

/// Sets the values of one joint in the initial configuration or in the goal (layout as
/// CellDescription::initialJointValues): joint sliders, object pose fields, goal pose fields.
class SetJointValues : public DocumentEdit {
 public:
  enum class Target { Initial, Goal };
  /// `before` is taken from `cell` (nullopt: the joint was not listed).
  SetJointValues(const CellDescription& cell, Target target, std::string joint,
                 std::vector<double> after);
  QString text() const override;
  ChangeKind change() const override;
  void redo(CellDescription& cell, SolveSettings& settings) const override;
  void undo(CellDescription& cell, SolveSettings& settings) const override;
  bool mergeWith(const DocumentEdit& next) override;

 private:
  Target target_;
  std::string joint_;
  std::optional<std::vector<double>> before_;
  std::vector<double> after_;
};

/// Replaces one handle or gripper annotation of a part (pose, clearance, mask).
class SetAnnotation : public DocumentEdit {
 public:
  /// Throws std::invalid_argument when the part has no handle/gripper `name`.
  SetAnnotation(const CellDescription& cell, const std::string& part, HandleAnnotation after);
  SetAnnotation(const CellDescription& cell, const std::string& part, GripperAnnotation after);
  QString text() const override;
  ChangeKind change() const override { return ChangeKind::Annotations; }
  void redo(CellDescription& cell, SolveSettings& settings) const override;
  void undo(CellDescription& cell, SolveSettings& settings) const override;
  bool mergeWith(const DocumentEdit& next) override;

 private:
  void put(CellDescription& cell, const PartAnnotations& annotations) const;
  std::string part_;
  std::string name_;
  PartAnnotations before_, after_;
};

/// Replaces the solve settings (planner choice, parameters, seed, limits).
class SetSolveSettings : public DocumentEdit {
 public:
  SetSolveSettings(const SolveSettings& before, SolveSettings after);
  QString text() const override { return QStringLiteral("solve settings"); }
  ChangeKind change() const override { return ChangeKind::SolveSettings; }
  void redo(CellDescription& cell, SolveSettings& settings) const override;
  void undo(CellDescription& cell, SolveSettings& settings) const override;

 private:
  SolveSettings before_, after_;
};

class StudioDocument : public QObject {
  Q_OBJECT
 public:
  /// Opens a project file read-write (a file of an older schema is migrated, as by `afford`)
  /// and builds its cell. Throws storage::StorageError for a file that is not a readable
  /// project, io::ImportError / std::invalid_argument when its cell does not build.
  static std::unique_ptr<StudioDocument> open(const std::filesystem::path& path);
  ~StudioDocument() override;

  const std::filesystem::path& path() const { return path_; }
  const CellDescription& cell() const { return cell_; }
  const SolveSettings& settings() const { return settings_; }
  /// The built cell: the Model and the initial configuration (rebuilt after annotation edits).
  const std::shared_ptr<const Model>& model() const { return model_; }
  const Vector& initialConfiguration() const { return initial_; }
  /// The initial configuration with the goal joint values applied (objects at their goals).
  Vector goalConfiguration() const;
  /// The constraint graph's problem (no collision matrix: for views of the graph); built on
  /// first use, dropped when the annotations change. Throws what buildProblem throws.
  std::shared_ptr<const Problem> graphProblem() const;

  /// The stored runs, oldest first (as last read; refreshRuns() rereads).
  const std::vector<storage::RunSummary>& runs() const { return runs_; }
  storage::RunRecord loadRun(storage::RunId id) const;
  /// Rereads the runs (another connection, e.g. the solve worker, completed one) and emits
  /// runsChanged.
  void refreshRuns();

  /// The one entry point of every project change: applies `edit`, pushes it on the undo
  /// stack (merged with the previous edit when it accepts), clears the redo stack and emits
  /// the change signal. Throws what the edit throws; the document is then unchanged.
  void apply(std::unique_ptr<DocumentEdit> edit);
  bool canUndo() const { return !undo_.empty(); }
  bool canRedo() const { return !redo_.empty(); }
  QString undoText() const;
  QString redoText() const;
  void undo();
  void redo();
  /// Whether the cell or settings differ from the file.
  bool isModified() const { return undo_.size() != savedDepth_ || savedDepthLost_; }
  /// Writes the cell and the settings into the project file (runs are stored as they
  /// complete). Throws storage::StorageError.
  void save();

 signals:
  void initialConfigurationChanged();
  void goalChanged();
  /// The Model was rebuilt (annotations); every view of it must rebuild its scene.
  void modelChanged();
  void settingsChanged();
  void runsChanged();
  void undoStateChanged();
  void modifiedChanged(bool modified);

 private:
  explicit StudioDocument(std::filesystem::path path);
  void rebuild();
  void notify(ChangeKind change);

  std::filesystem::path path_;
  std::unique_ptr<storage::ProjectDatabase> db_;
  CellDescription cell_;
  SolveSettings settings_;
  std::shared_ptr<const Model> model_;
  Vector initial_;
  mutable std::shared_ptr<const Problem> graphProblem_;
  std::vector<storage::RunSummary> runs_;
  std::vector<std::unique_ptr<DocumentEdit>> undo_, redo_;
  std::size_t savedDepth_ = 0;
  bool savedDepthLost_ = false;  ///< the saved state was merged into or dropped from the stack
};

/// A joint's values read from `q`, in the layout of CellDescription::initialJointValues (an
/// angle for a continuous joint, x y theta for a planar one).
std::vector<double> jointValues(const Model& model, const Vector& q, JointIndex joint);

}  // namespace afford::gui
