#include "afford/storage/solve_run.hpp"

#include <sys/statvfs.h>

#include <algorithm>
#include <fstream>
#include <sstream>

#include "afford/io/urdf.hpp"
#include "afford/planning/problem_builder.hpp"
#include "afford/storage/cell_hash.hpp"
#include "afford/storage/replay.hpp"

namespace afford::storage {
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

namespace {
std::string statusInWords(RunStatus status) {
  switch (status) {
    case RunStatus::Timeout:
      return "No path was found within the time limit.";
    case RunStatus::IterationLimit:
      return "No path was found within the iteration cap.";
    case RunStatus::Cancelled:
      return "The solve was cancelled before a path was found.";
    case RunStatus::InvalidStart:
      return "The initial configuration is invalid: it collides or lies in no state of the "
             "constraint graph (check the object poses and the joint values).";
    case RunStatus::InvalidGoal:
      return "The goal is invalid: no goal configuration satisfies the goal poses (check "
             "them against the contact surfaces).";
    case RunStatus::Failed:
      return "The solve stopped with an error.";
    case RunStatus::Running:
      return "The run is still being written.";
    case RunStatus::Interrupted:
      return "The process writing the run died before completing it.";
    case RunStatus::Solved:
      break;
  }
  return {};
}
}  // namespace

std::vector<std::string> explainOutcome(RunStatus status, const PlannerStatistics& statistics,
                                        std::size_t maxItems) {
  std::vector<std::string> lines;
  if (status == RunStatus::Solved) return lines;
  lines.push_back(statusInWords(status));
  std::vector<const TransitionStatistics*> failing;
  for (const auto& t : statistics.transitions)
    if (t.tries > 0 && t.successes == 0) failing.push_back(&t);
  std::sort(failing.begin(), failing.end(),
            [](const auto* a, const auto* b) { return a->tries > b->tries; });
  if (failing.empty()) {
    if (!statistics.transitions.empty())
      lines.push_back(
          "Every transition that was tried succeeded at least once: the planner "
          "needs more time or iterations to connect them.");
    return lines;
  }
  std::ostringstream head;
  head << failing.size() << " transition" << (failing.size() == 1 ? " was" : "s were")
       << " tried and never succeeded:";
  lines.push_back(head.str());
  for (std::size_t i = 0; i < failing.size() && i < maxItems; ++i) {
    const TransitionStatistics& t = *failing[i];
    const std::int64_t worst =
        std::max({t.projectionFailures, t.continuityFailures, t.collisionFailures});
    std::string cause;
    if (worst == 0)
      cause = "no failure was attributed to a cause";
    else if (worst == t.projectionFailures)
      cause =
          "mostly because its target could not be projected onto the constraints "
          "(unreachable grasp or placement)";
    else if (worst == t.collisionFailures)
      cause =
          "mostly because the motion collided (too little clearance around the handle or "
          "surface)";
    else
      cause = "mostly because the constrained path could not be certified continuous";
    std::ostringstream os;
    os << "'" << t.name << "': " << t.tries << " tries (" << t.projectionFailures << " projection, "
       << t.continuityFailures << " continuity, " << t.collisionFailures << " collision failures), "
       << cause << ".";
    lines.push_back(os.str());
  }
  return lines;
}

}  // namespace afford::storage
