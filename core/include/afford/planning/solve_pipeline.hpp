/// @file solve_pipeline.hpp
/// DESIGN §4 steps 3–4 in one call, shared by the CLI and the studio: race the planner plugin
/// (SolveSettings::threads independently seeded copies, or a portfolio: portfolio.hpp), optimize
/// the winner's path with the optimizer plugin, flatten it and time-parametrize it. The statistics
/// returned are the winner's (thread 0's when none solved) with the path lengths and the duration
/// filled in.
///
/// Thread safety: reentrant; the problem and registry are shared read-only; `cancel` may be
/// raised from another thread (a signal handler, a Cancel button).
#pragma once

#include <atomic>
#include <memory>
#include <optional>

#include "afford/planning/path.hpp"
#include "afford/planning/planner.hpp"
#include "afford/planning/plugin.hpp"
#include "afford/planning/race.hpp"
#include "afford/planning/solve_settings.hpp"
#include "afford/planning/time_parametrization.hpp"

namespace afford {

struct SolveOutcome {
  PlannerStatus status = PlannerStatus::IterationLimit;
  RaceResult race;
  /// Winner's statistics (thread 0's when unsolved), pathLength / optimizedLength / duration
  /// filled when solved.
  PlannerStatistics statistics;
  /// The planner and seed that produced the solution (thread 0's when unsolved): solving with
  /// them on one thread replays the run.
  std::string winningPlanner;
  std::uint64_t winningSeed = 0;
  /// The optimized, flattened solution and its timing; null / empty when not solved.
  std::shared_ptr<const PathVector> path;
  std::optional<Trajectory> trajectory;
};

/// Solves `problem` with `settings` (validated first: std::invalid_argument names the bad
/// field; an unknown plugin or parameter throws too, listing the known ones). The optimizer
/// runs for at most twice the planning time (at least 2 s, at most settings.timeLimit). A cancel
/// raised during optimization keeps the planner's path (optimizers return a valid path when
/// stopped). `progress` receives thread 0's reports. The solution is timed with `timing`, by
/// default the default options scaled by the problem's velocity and acceleration scaling
/// (Problem::velocityScaling, the task's).
SolveOutcome solveWithSettings(const PluginRegistry& registry,
                               const std::shared_ptr<const Problem>& problem,
                               const SolveSettings& settings,
                               const std::atomic<bool>* cancel = nullptr,
                               const ProgressCallback& progress = {},
                               const std::optional<TimeParametrizationOptions>& timing = {});

}  // namespace afford
