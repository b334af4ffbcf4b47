#include "afford/planning/solve_pipeline.hpp"

#include <algorithm>

namespace afford {

SolveOutcome solveWithSettings(const PluginRegistry& registry,
                               const std::shared_ptr<const Problem>& problem,
                               const SolveSettings& settings, const std::atomic<bool>* cancel,
                               const ProgressCallback& progress,
                               const std::optional<TimeParametrizationOptions>& timing) {
  validate(settings);
  if (!problem) throw std::invalid_argument("solveWithSettings: the problem is null");
  // Unknown names and misrouted parameters fail here, before any thread starts.
  const std::vector<RaceEntrant> entrants = raceEntrants(registry, settings);
  std::shared_ptr<Optimizer> optimizer;
  if (settings.optimizer != "none") {
    optimizer = registry.createOptimizer(settings.optimizer);
    for (const std::string& a : settings.optimizerParameters)
      optimizer->editParameters().setFromAssignment(a);
  }

  StopCondition stop;
  stop.timeLimit = settings.timeLimit;
  if (settings.maxIterations >= 0) stop.maxIterations = settings.maxIterations;
  stop.cancel = cancel;
  SolveOutcome out;
  out.race = raceSolve(registry, entrants, problem, stop, progress);
  out.status = out.race.status;
  const int shown = std::max(out.race.winner, 0);
  out.statistics = out.race.planners.at(shown)->statistics();
  out.winningPlanner = out.race.entrants.at(shown).planner;
  out.winningSeed = out.race.entrants.at(shown).seed;
  if (out.race.winner < 0) return out;

  std::shared_ptr<const PathVector> path = out.race.planners[out.race.winner]->solution();
  out.statistics.pathLength = path->length();
  if (optimizer) {
    // Optimization gets twice the planning time, at least 2 s, within the time limit: a user
    // who waited 0.1 s for a plan should not wait a minute for its shortcuts.
    StopCondition ostop;
    ostop.timeLimit = std::min(settings.timeLimit, std::max(2.0, 2.0 * out.race.elapsed));
    ostop.cancel = cancel;
    path = optimizer->optimize(*problem, path, out.winningSeed, ostop);
    out.statistics.optimizedLength = path->length();
  }
  out.path = path->flatten();
  TimeParametrizationOptions scaled;
  scaled.velocityScale = problem->velocityScaling;
  scaled.accelerationScale = problem->accelerationScaling;
  out.trajectory = timeParametrize(*out.path, problem->graph.get(), timing ? *timing : scaled);
  out.statistics.duration = out.trajectory->duration;
  return out;
}

}  // namespace afford
