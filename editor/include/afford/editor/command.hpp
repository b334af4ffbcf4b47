/// @file command.hpp
/// Every mutation of a project is a Command (DESIGN §8.9): typed, reversible, atomic (a command
/// that throws leaves the state untouched) and, for continuous drags, mergeable with the next
/// command of the same kind on the same target. Commands know nothing of the undo stack or of
/// views: Project (project.hpp) runs them, keeps the history and notifies.
///
/// Thread safety: a Command is used by one thread at a time, on one ProjectState.
#pragma once

#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "afford/cell/cell.hpp"
#include "afford/planning/solve_settings.hpp"

namespace afford::editor {

/// What a project holds that commands edit: core's cell description and the solve settings.
struct ProjectState {
  CellDescription cell;
  SolveSettings settings;
};

/// What a change is about, for views to decide what to refresh.
enum class ChangeKind {
  Model,       ///< a part was imported, removed, renamed or moved (its base pose)
  Annotation,  ///< a gripper, handle or contact surface of a part
  Task,        ///< initial or goal joint values, graph rules or weights, the cell's name
  Settings,    ///< planner choice and parameters
  Run,         ///< a run was stored (reported by whoever solved, see Project::notifyRunStored)
};
const char* toString(ChangeKind kind);

struct Change {
  ChangeKind kind = ChangeKind::Task;
  /// The prefix of the part it is about (after the change for a rename); empty when it is
  /// not about one part.
  std::string part;
  bool operator==(const Change&) const = default;
};

class Command {
 public:
  virtual ~Command() = default;

  /// The command's name in the log and on the command line, e.g. "set-pose".
  virtual std::string type() const = 0;
  /// Its parameters as logged: commandFromJson({"command": type(), "parameters": ...})
  /// recreates an equivalent command (same result on the same state).
  virtual nlohmann::json parameters() const = 0;
  /// One line for an undo menu or a log listing, e.g. "move part 'box'".
  virtual std::string description() const = 0;

  /// Applies the command. The first call validates and computes the result from `state`
  /// without touching it, then commits; on bad input it throws std::invalid_argument (or
  /// ImportError) naming the value and `state` is unchanged. Later calls (redo, after undo)
  /// commit the same result again. Returns what changed.
  /// Precondition for a later call: `state` is what the command was undone to.
  std::vector<Change> apply(ProjectState& state);
  /// Restores the state the last apply() started from. Precondition: apply() was the last
  /// command run on `state`. Returns what changed.
  std::vector<Change> undo(ProjectState& state);
  bool applied() const { return applied_; }

  /// Folds `next`, already applied right after this one, into this one, so that both undo as
  /// one step (consecutive set-pose of one model during a drag). Returns false, changing
  /// nothing, when the two are not of the same mergeable kind on the same target.
  bool mergeWith(const Command& next);

 protected:
  /// First application: compute from the const state, throw on bad input, then commit.
  virtual std::vector<Change> doApply(ProjectState& state) = 0;
  /// Re-application after an undo (default: doApply).
  virtual std::vector<Change> doRedo(ProjectState& state) { return doApply(state); }
  virtual std::vector<Change> doUndo(ProjectState& state) = 0;
  virtual bool doMergeWith(const Command&) { return false; }

 private:
  bool applied_ = false;
  bool computed_ = false;
};

using CommandPtr = std::unique_ptr<Command>;

/// The log form of a command: {"command": type, "parameters": {...}}.
nlohmann::json toJson(const Command& command);

}  // namespace afford::editor
