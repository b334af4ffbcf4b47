/// @file race.hpp
/// N independently seeded planners (copies of one plugin, or the members of a portfolio, see
/// portfolio.hpp) race on one problem, each in its own thread; the first solution wins and the
/// others are cancelled.
///
/// Thread safety: the problem is shared read-only; each planner lives in one thread.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "afford/planning/planner.hpp"
#include "afford/planning/plugin.hpp"
#include "afford/planning/portfolio.hpp"

namespace afford {

struct RaceResult {
  PlannerStatus status = PlannerStatus::IterationLimit;
  /// Index of the winning planner (its plugin and seed: entrants[winner]), -1 when none solved.
  int winner = -1;
  /// Per thread: the plugin, its assignments and its seed.
  std::vector<RaceEntrant> entrants;
  /// The planners, one per thread, with their statistics and (the winner) solution.
  std::vector<std::shared_ptr<Planner>> planners;
  std::vector<PlannerStatus> statuses;
  double elapsed = 0.0;  ///< wall-clock seconds until every thread stopped
};

/// The most planners a race runs: 4 × std::thread::hardware_concurrency(), at least 4 and at
/// most 256. More threads than cores only slow each planner down; the bound keeps a mistyped
/// `--threads 2000` or a stored `threads = 100000` from exhausting the process's threads.
int maxRaceThreads();

/// `requested` capped to [1, maxRaceThreads()]; `message` (when given) is set to a sentence
/// saying so when it was capped, else cleared.
int capRaceThreads(int requested, std::string* message = nullptr);

/// Creates one planner per entrant from the registry, applies its KEY=VALUE assignments, sets
/// it up with its seed, and solves them concurrently under `stop` (plus a shared cancel flag
/// raised by the first solution, or by stop.cancel). With one entrant this is a plain solve.
/// Throws std::invalid_argument for no entrant or more than maxRaceThreads() (cap them with
/// capRaceThreads), an unknown planner or a bad parameter; std::system_error naming the
/// thread when the system refuses to start one (the threads already started are stopped and
/// joined first). The progress callback, if any, receives thread 0's reports.
RaceResult raceSolve(const PluginRegistry& registry, const std::vector<RaceEntrant>& entrants,
                     const std::shared_ptr<const Problem>& problem, const StopCondition& stop,
                     const ProgressCallback& progress = {});

}  // namespace afford
