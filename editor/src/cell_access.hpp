// Private helpers of the editor's commands: the Slice of a project state commands save for
// undo (everything but the parts' model sources, which are large and which only import and
// remove change), lookups that throw std::invalid_argument naming what is missing, and prefix
// rewriting.
#pragma once

#include <map>
#include <string>

#include "afford/editor/command.hpp"
#include "afford/io/urdf.hpp"

namespace afford::editor {

struct Slice {
  std::string name, summary;
  /// The parts in order, with empty sources.
  std::vector<CellPart> headers;
  std::map<std::string, std::vector<double>> initialJointValues, goalJointValues;
  std::vector<GraphRule> graphRules;
  std::map<std::string, double> graphWeights;
  TaskModel task;
  SolveSettings settings;
};

Slice capture(const ProjectState& state);
/// Writes the slice back; the sources of the parts stay. Precondition: as many parts.
void restore(ProjectState& state, const Slice& slice);

// Commands that leave the list of parts as it is: they compute the Slice after them from the
// state (throwing on bad input before anything is touched), then commit by restoring it.
// Undo restores the Slice captured before. A Slice holds no model source, so it is cheap.

class SliceCommand : public Command {
 protected:
  /// The state after the command, from the state before; throws on bad input.
  virtual Slice compute(const ProjectState& state) const = 0;
  virtual std::vector<Change> changes() const = 0;

  std::vector<Change> doApply(ProjectState& state) override {
    Slice before = capture(state);
    Slice after = compute(state);
    before_ = std::move(before);
    after_ = std::move(after);
    restore(state, after_);
    return changes();
  }
  std::vector<Change> doRedo(ProjectState& state) override {
    restore(state, after_);
    return changes();
  }
  std::vector<Change> doUndo(ProjectState& state) override {
    restore(state, before_);
    return changes();
  }
  /// For drags: keep the start of this one and the end of `next`.
  void takeEndOf(const SliceCommand& next) { after_ = next.after_; }

  Slice before_, after_;
};

/// Import options for buildCell from embedded sources: no ROS package path lookups.
const ImportOptions& importOptions();

/// Throws std::invalid_argument "the cell has no part 'x'".
std::size_t partIndex(const CellDescription& cell, const std::string& prefix);
/// The part's annotations (its own, else its SRDF's), ready to edit.
PartAnnotations editableAnnotations(const CellPart& part);
/// The part's URDF parsed from its embedded sources.
RobotDescription robotOf(const CellPart& part);
/// The names of the links of `robot`, comma-separated ("none" when it has none), for messages.
std::string linkNames(const RobotDescription& robot);
/// Throws std::invalid_argument naming `who` and the link when the robot has no such link.
void checkLink(const RobotDescription& robot, const std::string& link, const std::string& who);

/// `text` with every "from/" that starts a name (at the start or after a character that
/// cannot be part of a prefix) replaced by "to/".
std::string renamePrefixIn(const std::string& text, const std::string& from, const std::string& to);
/// Whether `text` names something of part `prefix` ("prefix/..." starting a name).
bool mentionsPrefix(const std::string& text, const std::string& prefix);

/// The task with every name of part `from` renamed to `to` / every entry naming part
/// `prefix` removed (grasps, goal configuration values, locked joints).
void renamePrefixInTask(TaskModel& task, const std::string& from, const std::string& to);
void removePrefixFromTask(TaskModel& task, const std::string& prefix);

/// The parameter `name` of a command's log form; throws std::invalid_argument when missing.
const nlohmann::json& parameter(const nlohmann::json& p, const char* name);
/// The task-model commands (task_commands.cpp) from their log form, or nullptr for another
/// type.
CommandPtr taskCommandFromJson(const std::string& type, const nlohmann::json& p);
/// The joint-limit commands (limit_commands.cpp) from their log form, or nullptr for another
/// type.
CommandPtr limitCommandFromJson(const std::string& type, const nlohmann::json& p);
/// The collision and preplacement commands (collision_commands.cpp) likewise.
CommandPtr collisionCommandFromJson(const std::string& type, const nlohmann::json& p);

/// Values of the part's floating or planar root joint for world_M_root = worldPose. Throws
/// std::invalid_argument when the part's root is fixed or of another type.
std::vector<double> rootJointValues(const CellPart& part, const SE3& worldPose);

}  // namespace afford::editor
