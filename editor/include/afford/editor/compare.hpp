/// @file compare.hpp
/// Deep, exact comparison of cell descriptions and project states, field by field: what
/// tests use to check that undo, redo and replay give back the same project, and what a
/// "changed since" indicator can show.
///
/// Thread safety: reentrant.
#pragma once

#include "afford/editor/command.hpp"

namespace afford::editor {

/// One line per differing field ("parts[2].basePose", "goalJointValues['box/root_joint']"),
/// empty when equal. Doubles compare exactly (NaN equal to NaN); annotations compare as set
/// or not set, then element by element.
std::vector<std::string> differences(const CellDescription& a, const CellDescription& b);
std::vector<std::string> differences(const ProjectState& a, const ProjectState& b);

}  // namespace afford::editor
