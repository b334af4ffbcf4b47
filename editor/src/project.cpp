#include "afford/editor/project.hpp"

#include <algorithm>
#include <cassert>
#include <map>
#include <stdexcept>

#include "afford/editor/commands.hpp"
#include "afford/editor/serialization.hpp"
#include "afford/storage/storage_error.hpp"

namespace afford::editor {

using nlohmann::json;

namespace {
// The first log entry of a project that was not empty when its log began: the state replays
// start from. Not a command: it is never undone.
constexpr const char* kBase = "base";

// The "command" of a log entry, or "" when the entry is not an object with a string there
// (json::value would throw a type_error, which is not a bad-input error).
std::string commandNameOf(const json& entry) {
  if (!entry.is_object()) return "";
  const auto it = entry.find("command");
  return it != entry.end() && it->is_string() ? it->get<std::string>() : "";
}

bool isEmpty(const ProjectState& s) {
  return s.cell.parts.empty() && s.cell.name.empty() && s.cell.summary.empty() &&
         s.cell.initialJointValues.empty() && s.cell.goalJointValues.empty() &&
         s.cell.graphRules.empty() && s.cell.graphWeights.empty() && s.settings == SolveSettings();
}
}  // namespace

bool ChangeSet::contains(ChangeKind kind) const {
  return std::any_of(changes.begin(), changes.end(),
                     [&](const Change& c) { return c.kind == kind; });
}

Project::Project() = default;

Project::Project(ProjectState state) : state_(std::move(state)) {
  if (!isEmpty(state_)) {
    base_ = toJson(state_);
    storeMeshesByHash(*base_, meshes_);
  }
}

Project Project::load(const storage::ProjectDatabase& db) {
  Project p;
  p.state_.cell = db.loadCell();
  p.state_.settings = db.loadSettings();
  std::vector<storage::CommandLogEntry> log = db.loadCommandLog();
  p.meshes_ = db.loadCommandLogMeshes();
  // Every entry is read as a command now, so that a damaged log is refused when the project
  // opens (the file is damaged) rather than on some later undo.
  const auto damaged = [&](std::size_t k, const std::string& what) {
    return storage::StorageError(db.path().string(), "is damaged: command log entry " +
                                                         std::to_string(k) + " " + what +
                                                         "; restore the file from a backup");
  };
  std::size_t first = 0;
  if (!log.empty()) {
    const json entry = json::parse(log[0].command, nullptr, false);
    if (entry.is_discarded()) throw damaged(0, "is not JSON");
    if (entry.is_object() && entry.value("command", json()) == kBase) {
      if (!entry.contains("parameters")) throw damaged(0, "is a base snapshot without parameters");
      p.base_ = entry.at("parameters");
      try {
        stateFromJson(*p.base_, &p.meshes_);
        // Logs written before schema 8 carry the bytes inline: kept by hash from now on.
        storeMeshesByHash(*p.base_, p.meshes_);
      } catch (const std::exception& e) {
        throw damaged(0, std::string("(the base snapshot) cannot be read: ") + e.what());
      }
      first = 1;
    }
  } else if (!isEmpty(p.state_)) {
    p.base_ = toJson(p.state_);
    storeMeshesByHash(*p.base_, p.meshes_);
  }
  for (std::size_t k = first; k < log.size(); ++k) {
    json entry = json::parse(log[k].command, nullptr, false);
    if (entry.is_discarded()) throw damaged(k, "is not JSON");
    try {
      commandFromJson(entry, &p.meshes_);
      storeMeshesByHash(entry, p.meshes_);
    } catch (const std::exception& e) {
      throw damaged(k, std::string("is not a command: ") + e.what());
    }
    p.entries_.push_back({std::move(entry), nullptr});
    if (!log[k].undone) p.cursor_ = p.entries_.size();
  }
  p.savedCursor_ = p.cursor_;
  return p;
}

void Project::save(storage::ProjectDatabase& db) {
  // Only the meshes the log still refers to (not those of a discarded redo branch).
  std::map<std::string, bool> referenced;
  if (base_) addMeshHashes(json{{"command", kBase}, {"parameters", *base_}}, referenced);
  for (const Entry& e : entries_) addMeshHashes(e.logForm, referenced);
  MeshStore logMeshes;
  for (const auto& [hash, used] : referenced) {
    const auto it = meshes_.find(hash);
    assert(it != meshes_.end() && "every hash in the log was stored with its bytes");
    logMeshes.emplace(hash, it->second);
  }
  db.saveProject(state_.cell, state_.settings, commandLog(), logMeshes);
  savedCursor_ = cursor_;
  savedKnown_ = true;
  mergeOpen_ = false;
}

std::vector<storage::CommandLogEntry> Project::commandLog() const {
  std::vector<storage::CommandLogEntry> out;
  if (base_) out.push_back({json{{"command", kBase}, {"parameters", *base_}}.dump(), false});
  for (std::size_t k = 0; k < entries_.size(); ++k)
    out.push_back({entries_[k].logForm.dump(), k >= cursor_});
  return out;
}

json Project::doneCommands() const {
  json out = json::array();
  for (std::size_t k = 0; k < cursor_; ++k) {
    json entry = entries_[k].logForm;
    inlineMeshes(entry, meshes_);
    out.push_back(std::move(entry));
  }
  return out;
}

void Project::execute(CommandPtr command) {
  if (!command) throw std::invalid_argument("execute: no command");
  std::vector<Change> changes = command->apply(state_);  // throws: nothing changed
  Entry* previous = cursor_ > 0 && cursor_ == entries_.size() ? &entries_[cursor_ - 1] : nullptr;
  if (mergeOpen_ && previous && previous->live && previous->live->mergeWith(*command)) {
    previous->logForm = toJson(*previous->live);
    storeMeshesByHash(previous->logForm, meshes_);
    if (savedCursor_ == cursor_) savedKnown_ = false;  // the saved entry changed
  } else {
    if (savedCursor_ > cursor_) savedKnown_ = false;  // the saved state was on the redo branch
    entries_.resize(cursor_);                         // a new edit discards the redo branch
    json logForm = toJson(*command);
    storeMeshesByHash(logForm, meshes_);
    entries_.push_back({std::move(logForm), std::move(command)});
    cursor_ = entries_.size();
  }
  mergeOpen_ = true;
  notify(std::move(changes));
}

ProjectState Project::baseState() const {
  return base_ ? stateFromJson(*base_, &meshes_) : ProjectState();
}

void Project::undo() {
  if (!canUndo()) throw std::logic_error("nothing to undo");
  Entry& last = entries_[cursor_ - 1];
  std::vector<Change> changes;
  if (last.live && last.live->applied()) {
    changes = last.live->undo(state_);
  } else {
    // An entry of the stored log: rebuild from the base by replaying the entries before it
    // (they become live, so further undos are plain undos). All in a copy: a failing replay
    // leaves the project as it was.
    ProjectState rebuilt = baseState();
    std::vector<CommandPtr> live;
    for (std::size_t k = 0; k + 1 < cursor_; ++k) {
      CommandPtr c = commandFromJson(entries_[k].logForm, &meshes_);
      try {
        c->apply(rebuilt);
      } catch (const std::exception& e) {
        throw std::invalid_argument("undo: replaying command log entry " + std::to_string(k) +
                                    " ('" + commandNameOf(entries_[k].logForm) +
                                    "') failed: " + e.what());
      }
      live.push_back(std::move(c));
    }
    state_ = std::move(rebuilt);
    for (std::size_t k = 0; k + 1 < cursor_; ++k) entries_[k].live = std::move(live[k]);
    last.live.reset();
    for (ChangeKind kind :
         {ChangeKind::Model, ChangeKind::Annotation, ChangeKind::Task, ChangeKind::Settings})
      changes.push_back({kind, ""});
  }
  --cursor_;
  mergeOpen_ = false;
  notify(std::move(changes));
}

void Project::redo() {
  if (!canRedo()) throw std::logic_error("nothing to redo");
  Entry& next = entries_[cursor_];
  if (!next.live) next.live = commandFromJson(next.logForm, &meshes_);
  std::vector<Change> changes = next.live->apply(state_);
  ++cursor_;
  mergeOpen_ = false;
  notify(std::move(changes));
}

std::string Project::undoDescription() const {
  if (!canUndo()) return {};
  const Entry& e = entries_[cursor_ - 1];
  return e.live ? e.live->description() : commandFromJson(e.logForm, &meshes_)->description();
}

std::string Project::redoDescription() const {
  if (!canRedo()) return {};
  const Entry& e = entries_[cursor_];
  return e.live ? e.live->description() : commandFromJson(e.logForm, &meshes_)->description();
}

void Project::replay(const json& log) {
  if (!log.is_array()) throw std::invalid_argument("replay: the command log is not a JSON array");
  for (std::size_t k = 0; k < log.size(); ++k) {
    if (!log[k].is_object())
      throw std::invalid_argument("replay: command log entry " + std::to_string(k) + " is " +
                                  std::string(log[k].type_name()) +
                                  ", not a JSON object with a \"command\"");
    if (commandNameOf(log[k]) == kBase)
      throw std::invalid_argument("replay: entry " + std::to_string(k) +
                                  " is a base snapshot, not a command");
    try {
      closeMerge();
      execute(commandFromJson(log[k], &meshes_));
    } catch (const std::exception& e) {
      throw std::invalid_argument("replay: command log entry " + std::to_string(k) + " ('" +
                                  commandNameOf(log[k]) + "') failed: " + e.what());
    }
  }
  closeMerge();
}

Project::SubscriptionId Project::subscribe(Listener listener) {
  listeners_.emplace_back(nextSubscription_, std::move(listener));
  return nextSubscription_++;
}

void Project::unsubscribe(SubscriptionId id) {
  std::erase_if(listeners_, [&](const auto& l) { return l.first == id; });
}

void Project::notifyRunStored() {
  ++revision_;
  ChangeSet set{{{ChangeKind::Run, ""}}, revision_};
  for (const auto& [id, listener] : std::vector(listeners_)) listener(set);
}

void Project::notify(std::vector<Change> changes) {
  ++revision_;
  const ChangeSet set{std::move(changes), revision_};
  // A copy: a listener may unsubscribe itself.
  for (const auto& [id, listener] : std::vector(listeners_)) listener(set);
}

}  // namespace afford::editor
