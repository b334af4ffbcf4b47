/// @file cell_hash.hpp
/// The fingerprint a run is bound to (schema 6, docs/project-file.md): a SHA-256 over what
/// decides a solve — every part's prefix, kind, root joint, base pose and bounds, URDF and SRDF
/// text, embedded mesh bytes by URI, annotations (its own, else its SRDF's) with finger joints,
/// the initial and goal joint values, the graph rules and weights, and the task model (initial
/// and goal grasps, complete goal configuration, locked joints, state rules, balance,
/// projection settings; each only when it differs from the default TaskModel, so that cells
/// with the default task keep the hash they had before the task model was hashed). The cell's
/// name, summary and the file names and folders the models came from are left out: they change
/// no solve.
///
/// Thread safety: a pure function.
#pragma once

#include <string>

#include "afford/cell/cell.hpp"

namespace afford::storage {

/// 64 lower-case hexadecimal digits. Equal for a cell and the same cell saved and loaded back
/// (ProjectDatabase::loadCell). Throws what annotationsOf throws for a part whose SRDF cannot
/// be parsed.
std::string cellHash(const CellDescription& cell);

}  // namespace afford::storage
