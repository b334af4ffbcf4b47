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
  SolveSettings settings;
};

Slice capture(const ProjectState& state);
/// Writes the slice back; the sources of the parts stay. Precondition: as many parts.
void restore(ProjectState& state, const Slice& slice);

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

/// Values of the part's floating or planar root joint for world_M_root = worldPose. Throws
/// std::invalid_argument when the part's root is fixed or of another type.
std::vector<double> rootJointValues(const CellPart& part, const SE3& worldPose);

}  // namespace afford::editor
