/// @file project_writer.hpp
/// Writing a whole new project file (a built-in example, an imported scene, a studio "New
/// from example"), atomically: written beside the target and renamed when complete, so a
/// failure or a kill never leaves a half-written project under the target's name.
///
/// Thread safety: touches only its files.
#pragma once

#include <filesystem>

#include "afford/cell/cell.hpp"
#include "afford/planning/solve_settings.hpp"

namespace afford::storage {

/// Creates a project file holding `cell` (meshes embedded from files when not yet) and
/// `settings`. Throws std::invalid_argument when `output` exists and not `overwrite` ("give
/// --force to overwrite it"), or it cannot be renamed into place; what embedMeshes,
/// validate(settings) and the database throw.
void writeProject(const CellDescription& cell, const SolveSettings& settings,
                  const std::filesystem::path& output, bool overwrite);

}  // namespace afford::storage
