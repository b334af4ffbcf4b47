// The scene file's joint limits (`joint_limits`, HPP's setJointBounds and MoveIt's
// joint_limits.yaml) and speed scaling (`speed_scaling`): read with the scene's error quality,
// a free root's bounds written into its part (CellPart::rootLower, where the part's `bounds`
// also go), every other override into the task.
#pragma once

#include <yaml-cpp/yaml.h>

#include <map>
#include <string>
#include <vector>

#include "afford/cell/cell.hpp"
#include "afford/io/import_error.hpp"

namespace afford::detail {

/// Where each entry of the task's jointLimits was written, for the checks against the model.
struct JointLimitEntry {
  std::string joint;
  SourceLocation where;
};

/// Reads `joint_limits` (a list of {joint, lower, upper | bounds, velocity, acceleration}) into
/// `cell`: the bounds of a part's free root into the part (refused when the part gives
/// `bounds` too: `partBounds` maps the prefixes that do to their line), the rest into
/// cell.task.jointLimits with their places in `where`. Throws ImportError at the offending
/// line of `file`.
void readJointLimits(const YAML::Node& n, const std::string& file, CellDescription& cell,
                     const std::map<std::string, int>& partBounds,
                     std::vector<JointLimitEntry>& where);

/// Reads `speed_scaling` ({velocity: s, acceleration: s}, each in (0, 1]) into `task`.
void readSpeedScaling(const YAML::Node& n, const std::string& file, TaskModel& task);

}  // namespace afford::detail
