/// @file project.hpp
/// The project document in memory: the cell description and solve settings (ProjectState),
/// the history of the commands that edited it (undo, redo, the command log), a dirty flag, a
/// revision number and typed change notifications that views subscribe to (the studio adapts
/// them to Qt signals; this library has no Qt).
///
/// Undo and redo: commands applied in this session undo through their own undo(). A project
/// loaded from a file also carries the command log stored with it (schema 4): undoing one of
/// those entries rebuilds the state by replaying the log minus that entry from the log's base
/// (the empty project, or the `base` snapshot recorded when a project that was not empty was
/// first edited), which is how `afford edit FILE undo` works across invocations.
///
/// Thread safety: one thread at a time (the GUI thread); listeners run on it, synchronously,
/// after the state changed.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>

#include "afford/editor/command.hpp"
#include "afford/editor/serialization.hpp"
#include "afford/storage/project_database.hpp"

namespace afford::editor {

/// What one notification reports: every change of one execute/undo/redo, and the revision
/// after it.
struct ChangeSet {
  std::vector<Change> changes;
  std::uint64_t revision = 0;
  bool contains(ChangeKind kind) const;
};

class Project {
 public:
  using Listener = std::function<void(const ChangeSet&)>;
  using SubscriptionId = std::uint64_t;

  /// An empty project: no part, default settings, empty history, revision 0, not dirty.
  Project();
  /// A project starting from `state` (e.g. a built-in example): the state becomes the log's
  /// base snapshot.
  explicit Project(ProjectState state);

  /// Reads the cell, the settings and the command log of `db`; every log entry is read as a
  /// command. Throws StorageError for a bad file, a command log entry that is not JSON or not
  /// one of the editor's commands included ("is damaged: command log entry N …").
  static Project load(const storage::ProjectDatabase& db);
  /// Writes cell, settings and command log in one transaction (saveProject), clears the
  /// dirty flag and closes the merge (a drag after a save is a new history entry). Throws
  /// StorageError (the file then holds what it held).
  void save(storage::ProjectDatabase& db);

  const ProjectState& state() const { return state_; }
  const CellDescription& cell() const { return state_.cell; }
  const SolveSettings& settings() const { return state_.settings; }
  /// Increases by one at every execute, merge, undo and redo; never decreases.
  std::uint64_t revision() const { return revision_; }
  /// The state differs from the one loaded, constructed or last saved: undoing (or redoing)
  /// back to that history position clears it, unless the entry there was since discarded
  /// (a new command after undoing past it).
  bool dirty() const { return !savedKnown_ || cursor_ != savedCursor_; }

  /// Applies `command` and records it (discarding the redo branch). When the previous command
  /// is still open for merging (no undo, redo or closeMerge since) and accepts it, the two
  /// become one history entry. Throws what the command throws; the project is then unchanged.
  void execute(CommandPtr command);
  /// Ends the current drag: the next command never merges with the previous one.
  void closeMerge() { mergeOpen_ = false; }

  bool canUndo() const { return cursor_ > 0; }
  bool canRedo() const { return cursor_ < entries_.size(); }
  /// The description() of the command undo() / redo() would act on (for an entry of a stored
  /// log, of the command recreated from it), e.g. "move part 'box'"; empty when there is none.
  std::string undoDescription() const;
  std::string redoDescription() const;
  /// Throws std::logic_error when there is nothing to undo / redo.
  void undo();
  void redo();
  /// The history, oldest first: the log form of every entry (meshes by hash, as stored) and
  /// whether it is undone.
  std::vector<storage::CommandLogEntry> commandLog() const;
  /// The log entries not undone, as one JSON array (what replay takes), meshes inline so that
  /// it replays in any project.
  nlohmann::json doneCommands() const;
  /// Executes each entry of `log` (a JSON array of {"command", "parameters"}) in order, as
  /// one execute each (never merged). Throws at the first entry that fails, naming its index;
  /// the entries before it stay applied.
  void replay(const nlohmann::json& log);

  /// Calls `listener` after every change until unsubscribed.
  SubscriptionId subscribe(Listener listener);
  void unsubscribe(SubscriptionId id);
  /// Tells views that a run was stored in the project file (a Run change; not an edit: no
  /// history entry, the dirty flag is not set).
  void notifyRunStored();

 private:
  struct Entry {
    nlohmann::json logForm;
    CommandPtr live;  ///< null for entries loaded from a file and not yet replayed
  };
  void notify(std::vector<Change> changes);
  ProjectState baseState() const;

  ProjectState state_;
  std::optional<nlohmann::json> base_;  ///< snapshot the log starts from; none: empty project
  /// The bytes of the meshes the log forms (base_, entries_) refer to by hash.
  MeshStore meshes_;
  std::vector<Entry> entries_;
  std::size_t cursor_ = 0;  ///< entries_[0, cursor_) are applied
  bool mergeOpen_ = false;
  std::uint64_t revision_ = 0;
  std::size_t savedCursor_ = 0;  ///< cursor_ when loaded, constructed or saved
  bool savedKnown_ = true;       ///< false once the saved entry was merged into or discarded
  std::vector<std::pair<SubscriptionId, Listener>> listeners_;
  SubscriptionId nextSubscription_ = 1;
};

}  // namespace afford::editor
