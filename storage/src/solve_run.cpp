#include "afford/storage/solve_run.hpp"

#include <algorithm>
#include <sstream>

#include "afford/io/urdf.hpp"
#include "afford/planning/problem_builder.hpp"

namespace afford::storage {

StoredSolve solveAndStore(ProjectDatabase& db, const PluginRegistry& registry,
                          const std::shared_ptr<const Problem>& problem,
                          const SolveSettings& settings, const std::atomic<bool>* cancel,
                          const ProgressCallback& progress) {
  StoredSolve stored;
  stored.run = db.beginRun(settings);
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
  if (out.trajectory)
    result.trajectory = recordTrajectory(*out.trajectory, *problem->model, problem->graph.get());
  db.completeRun(stored.run, result);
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
