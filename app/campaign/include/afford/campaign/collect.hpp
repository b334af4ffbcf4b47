/// @file collect.hpp
/// Gathering a campaign's results: the state of every task from the results folder, the
/// finished results in plan order, and the merge of them into one OMPL benchmark database
/// (storage/benchmark_database.hpp: one experiment per problem, one planner configuration per
/// configurationName(), one run per finished task — each task at most once, by its hash).
///
/// Thread safety: reentrant; reads files other processes may be writing (each result appears
/// whole or not at all, see result.hpp).
#pragma once

#include <filesystem>
#include <vector>

#include "afford/campaign/result.hpp"

namespace afford::campaign {

struct CampaignProgress {
  std::vector<TaskState> states;  ///< one per task, in plan order
  std::size_t pending = 0, started = 0, finished = 0, failed = 0;
  std::size_t solved = 0;  ///< finished tasks whose outcome is Solved
};

/// The state of every task of `tasks` in `store`.
CampaignProgress scanProgress(const ResultStore& store, const std::vector<Task>& tasks);

struct Collected {
  std::vector<TaskResult> finished;  ///< in plan order
  std::vector<TaskResult> failed;    ///< Error and Crashed results, in plan order
  std::size_t missing = 0;           ///< tasks without a result
};

/// Reads every task's result from `store` (on several threads).
Collected collectResults(const ResultStore& store, const std::vector<Task>& tasks);

/// Writes the finished results as an OMPL benchmark database at `file` (replaced atomically).
/// Throws storage::StorageError when it cannot be written.
void writeCampaignDatabase(const Campaign& campaign, const std::vector<TaskResult>& finished,
                           const std::filesystem::path& file);

}  // namespace afford::campaign
