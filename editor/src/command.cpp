#include "afford/editor/command.hpp"

#include <stdexcept>

namespace afford::editor {

const char* toString(ChangeKind kind) {
  switch (kind) {
    case ChangeKind::Model:
      return "model";
    case ChangeKind::Annotation:
      return "annotation";
    case ChangeKind::Task:
      return "task";
    case ChangeKind::Settings:
      return "settings";
    case ChangeKind::Run:
      return "run";
  }
  return "?";
}

std::vector<Change> Command::apply(ProjectState& state) {
  if (applied_) throw std::logic_error("command '" + type() + "' is already applied");
  std::vector<Change> changes = computed_ ? doRedo(state) : doApply(state);
  computed_ = true;
  applied_ = true;
  return changes;
}

std::vector<Change> Command::undo(ProjectState& state) {
  if (!applied_) throw std::logic_error("command '" + type() + "' is not applied");
  std::vector<Change> changes = doUndo(state);
  applied_ = false;
  return changes;
}

bool Command::mergeWith(const Command& next) {
  if (!applied_ || !next.applied() || type() != next.type()) return false;
  return doMergeWith(next);
}

nlohmann::json toJson(const Command& command) {
  return {{"command", command.type()}, {"parameters", command.parameters()}};
}

}  // namespace afford::editor
