/// @file outcome_explanation.hpp
/// Why a solve ended without a path, in sentences for the person who asked for it (`afford
/// solve`, the studio's Solve panel): the status in words, then what the planner's statistics
/// (planner.hpp: PlannerStatistics::transitions and ::counters) say happened, in the terms of
/// the planner that ran.
///
/// - "graph-search" (plugins/graph-search/README.md, "Statistics"): the state sequences tried,
///   the stacked waypoint solves and why they were refused (no convergence; waypoints that
///   collide, leave the bounds or their state), the legs planned, and the transitions whose
///   legs were never planned.
/// - Every other planner, "mrrt" among them: the per-transition extension counts — the
///   transitions tried and never extended, each with its dominant failure cause (projection,
///   continuity, collision) — or, when every transition tried was extended at least once, that
///   the planner needs more time or iterations to connect them.
///
/// Thread safety: pure function of its arguments.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "afford/planning/planner.hpp"

namespace afford {

/// The sentences for a solve that ended with `status` after `planner` (the plugin name whose
/// statistics these are: SolveOutcome::winningPlanner, thread 0's when unsolved) measured
/// `statistics`. At most `maxItems` transitions are listed (most tries first). Empty for
/// Solved.
std::vector<std::string> explainOutcome(PlannerStatus status, const std::string& planner,
                                        const PlannerStatistics& statistics,
                                        std::size_t maxItems = 8);

}  // namespace afford
