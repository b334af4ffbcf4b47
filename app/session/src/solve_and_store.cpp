#include "afford/session/solve_and_store.hpp"

#include <sys/statvfs.h>

#include <fstream>

#include "afford/storage/cell_hash.hpp"
#include "afford/storage/replay.hpp"

namespace afford::session {

using namespace storage;
namespace {

/// Writes the solution of a run the project could not take; the path written, or nullopt when
/// no folder could take it either.
std::optional<std::filesystem::path> keepSolution(const ProjectDatabase& db, RunId run,
                                                  const SolveSettings& settings,
                                                  const RunResult& result,
                                                  const std::string& cellName) {
  RunRecord record;
  record.id = run;
  record.status = result.status;
  record.settings = settings;
  record.affordVersion = AFFORD_VERSION_STRING;
  record.trajectory = result.trajectory;
  const TrajectoryExport data = trajectoryExportOf(record, cellName);
  const std::string name =
      db.path().filename().string() + ".run-" + std::to_string(run) + ".trajectory.json";
  std::error_code ec;
  for (const std::filesystem::path& folder :
       {db.path().parent_path(), std::filesystem::temp_directory_path(ec)}) {
    const std::filesystem::path file = (folder.empty() ? "." : folder) / name;
    std::ofstream out(file);
    if (!out) continue;
    writeTrajectoryJson(out, data);
    out.close();
    if (out) return file;
    std::filesystem::remove(file, ec);
  }
  return std::nullopt;
}

}  // namespace

std::optional<std::uintmax_t> freeBytesBeside(const std::filesystem::path& file) {
  const std::filesystem::path folder = file.parent_path().empty() ? "." : file.parent_path();
  struct statvfs s {};
  if (::statvfs(folder.c_str(), &s) != 0) return std::nullopt;
  return std::uintmax_t(s.f_bavail) * std::uintmax_t(s.f_frsize);
}

StoredSolve solveAndStore(ProjectDatabase& db, const PluginRegistry& registry,
                          const CellDescription& cell,
                          const std::shared_ptr<const Problem>& problem,
                          const SolveSettings& settings, const std::atomic<bool>* cancel,
                          const ProgressCallback& progress) {
  StoredSolve stored;
  stored.run = db.beginRun(settings, cellHash(cell));
  try {
    stored.outcome = solveWithSettings(registry, problem, settings, cancel, progress);
  } catch (const std::exception& e) {
    RunResult failed;
    failed.status = RunStatus::Failed;
    failed.message = e.what();
    db.completeRun(stored.run, failed);
    throw;
  }
  const SolveOutcome& out = stored.outcome;
  RunResult result;
  result.status = runStatusOf(out.status);
  result.statistics = out.statistics;
  if (out.status == PlannerStatus::Solved) {
    result.winningPlanner = out.winningPlanner;
    result.winningSeed = out.winningSeed;
  }
  if (out.trajectory)
    result.trajectory = recordTrajectory(*out.trajectory, *problem->model, problem->graph.get());
  try {
    db.completeRun(stored.run, result);
  } catch (const StorageError& e) {
    const std::string prefix = "project file '" + e.file() + "' ";
    std::string what = std::string(e.what()).substr(prefix.size());
    if (result.trajectory) {
      if (const auto kept = keepSolution(db, stored.run, settings, result, cell.name))
        what += "; the solution of run " + std::to_string(stored.run) + " was kept in '" +
                kept->string() + "' (a trajectory file: docs/trajectory-format.md)";
      else
        what += "; the solution could not be kept in any file either (no free space)";
    } else {
      what += std::string("; the run ended ") + toString(result.status) +
              " without a solution, so nothing else was lost";
    }
    throw StorageError(e.file(), what);
  }
  return stored;
}

}  // namespace afford::session
