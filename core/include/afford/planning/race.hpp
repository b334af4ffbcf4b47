/// @file race.hpp
/// N independently seeded planners race on one problem, each in its own thread; the first
/// solution wins and the others are cancelled.
///
/// Thread safety: the problem is shared read-only; each planner lives in one thread.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "afford/planning/planner.hpp"
#include "afford/planning/plugin.hpp"

namespace afford {

struct RaceResult {
  PlannerStatus status = PlannerStatus::IterationLimit;
  /// Index of the winning planner (seed = baseSeed + winner), -1 when none solved.
  int winner = -1;
  /// The planners, one per thread, with their statistics and (the winner) solution.
  std::vector<std::shared_ptr<Planner>> planners;
  std::vector<PlannerStatus> statuses;
  double elapsed = 0.0;  ///< wall-clock seconds until every thread stopped
};

/// Creates `threads` planners `name` from the registry, applies the KEY=VALUE assignments,
/// sets each up with seed baseSeed + i, and solves them concurrently under `stop` (plus a
/// shared cancel flag raised by the first solution, or by stop.cancel). With threads == 1
/// this is a plain solve. Throws std::invalid_argument for threads < 1, an unknown planner or
/// a bad parameter. The progress callback, if any, receives thread 0's reports.
RaceResult raceSolve(const PluginRegistry& registry, const std::string& name,
                     const std::vector<std::string>& assignments,
                     const std::shared_ptr<const Problem>& problem, std::uint64_t baseSeed,
                     int threads, const StopCondition& stop, const ProgressCallback& progress = {});

}  // namespace afford
