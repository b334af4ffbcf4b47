/// @file project_writer.hpp
/// Writing a whole new project file (a built-in example, an imported scene, a studio "New
/// from example"), atomically: the new project is written complete in a temporary file beside
/// the target first, so a failure or a kill never leaves a half-written project under the
/// target's name, and an existing project is replaced without ever pairing the new content
/// with the old one's journal (-wal), which SQLite would replay onto it.
///
/// Thread safety: touches only its files. Other processes may be reading or writing the
/// target meanwhile: they see the old project or the new one, never a mix.
#pragma once

#include <filesystem>

#include "afford/cell/cell.hpp"
#include "afford/planning/solve_settings.hpp"

namespace afford::storage {

/// Creates a project file holding `cell` (meshes embedded from files when not yet) and
/// `settings`. When `output` exists (and `overwrite`), its content is replaced in one SQLite
/// write transaction through the backup API, on the file's own connection: its -wal is first
/// recovered or checkpointed by SQLite as the journal of that file, then every page is
/// replaced, so concurrent readers keep a consistent snapshot and nothing of the old project
/// (cell, runs, log) survives. A target that SQLite cannot open as a database is removed with
/// its -wal and -shm and the new file renamed into place. Throws std::invalid_argument when
/// `output` exists and not `overwrite` ("give --force to overwrite it") or it cannot be
/// replaced; StorageError when another writer holds it longer than the busy timeout; what
/// embedMeshes, validate(settings) and the database throw. The target then holds what it held.
void writeProject(const CellDescription& cell, const SolveSettings& settings,
                  const std::filesystem::path& output, bool overwrite);

}  // namespace afford::storage
