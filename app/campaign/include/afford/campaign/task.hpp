/// @file task.hpp
/// A campaign's tasks: one per problem × planner configuration × optimizer × seed, in that
/// nesting order (seeds vary fastest), each with a stable hash of everything that decides its
/// result — the problem's content, the planner, its parameters, the optimizer, the seed and the
/// limits. The hash names the task's result file, so a re-run recognises finished work even
/// after tasks were added to or removed from the campaign; the index is only a position in this
/// plan (what a Slurm array element is given).
///
/// Thread safety: pure functions.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "afford/campaign/campaign.hpp"
#include "afford/planning/solve_settings.hpp"

namespace afford::campaign {

struct Task {
  std::size_t index = 0;
  std::size_t problem = 0;    ///< into Campaign::problems
  std::size_t planner = 0;    ///< into Campaign::planners
  std::size_t optimizer = 0;  ///< into Campaign::optimizers
  std::uint64_t seed = 0;
  std::string hash;  ///< 64 lower-case hexadecimal digits (SHA-256)
};

/// Every task of `campaign`, index i at position i.
std::vector<Task> planTasks(const Campaign& campaign);

/// One digest of the whole plan (the hashes in order): what `run-task` checks so that an array
/// element never runs an index of a campaign file edited after submission.
std::string planDigest(const std::vector<Task>& tasks);

/// The solve settings of `task` (planner, parameters, optimizer, seed, limits, threads).
SolveSettings settingsOf(const Campaign& campaign, const Task& task);

/// The planner configuration's name in results and databases: the label, with the optimizer
/// appended ("mrrt+shortcut") when the campaign has several or one that is not "none".
std::string configurationName(const Campaign& campaign, const Task& task);

}  // namespace afford::campaign
