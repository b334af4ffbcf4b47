/// @file solve_and_store.hpp
/// One solve of a project recorded as a run, exactly as `afford solve FILE` and the studio's
/// Solve button do it (DESIGN §4 step 5): the run is begun (status running) before planning
/// and completed in one transaction with its status, statistics, per-transition counts and
/// trajectory; a solve that throws is stored as failed with the message, then rethrown.
///
/// Thread safety: solveAndStore uses `db` (one connection) on the calling thread for the whole
/// call; give it a connection of its own when the caller's other threads read the file.
/// `cancel` may be raised from any thread.
#pragma once

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "afford/planning/plugin.hpp"
#include "afford/planning/solve_pipeline.hpp"
#include "afford/storage/project_database.hpp"

namespace afford::session {

struct StoredSolve {
  storage::RunId run = 0;
  SolveOutcome outcome;
};

/// Begins a run with `settings` bound to `cell` (cellHash: the cell `problem` was built from),
/// solves with solveWithSettings and completes the run. Throws what solveWithSettings throws
/// (after storing the run as failed) and what the database throws. When the run cannot be
/// completed (a full disk, a file made read-only meanwhile), its solution is first kept in a
/// trajectory file (docs/trajectory-format.md) beside the project or, when that cannot be
/// written either, in the temporary folder; the storage::StorageError thrown then names that
/// file.
StoredSolve solveAndStore(storage::ProjectDatabase& db, const PluginRegistry& registry,
                          const CellDescription& cell,
                          const std::shared_ptr<const Problem>& problem,
                          const SolveSettings& settings, const std::atomic<bool>* cancel = nullptr,
                          const ProgressCallback& progress = {});

/// Free bytes on the file system holding `file`'s folder, or nullopt when it cannot be told.
std::optional<std::uintmax_t> freeBytesBeside(const std::filesystem::path& file);

/// Below this many free bytes beside a project, `afford solve` warns before solving that the
/// run may not be stored (a stored trajectory takes up to a few MiB).
constexpr std::uintmax_t kLowDiskSpaceBytes = 64ull << 20;

}  // namespace afford::session
