/// @file slurm.hpp
/// A campaign as a Slurm job array: which array indices are still to run (one index per task,
/// or per chunk of consecutive tasks), the `--array` specification for them, and the `sbatch`
/// script each element runs (`afford campaign run-task FILE --index $SLURM_ARRAY_TASK_ID`).
/// Afford has no scheduler of its own: Slurm runs the elements, the results folder on the shared
/// file system is the only state.
///
/// Thread safety: pure functions.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "afford/campaign/collect.hpp"

namespace afford::campaign {

struct SlurmOptions {
  std::string partition;   ///< empty: the cluster's default
  std::string time;        ///< Slurm's --time per element; empty: estimated (see sbatchScript)
  int arrayLimit = 0;      ///< at most this many elements at once (`%K`), 0: no limit
  std::size_t chunk = 1;   ///< tasks per array element, >= 1
  std::string executable;  ///< absolute path of the afford executable the elements run
  std::string account;     ///< empty: the user's default
};

/// The array indices (chunk numbers) that still have a pending, started-but-dead or failed
/// task: every chunk with a task that is not Finished. Precondition: chunk >= 1.
std::vector<std::size_t> unfinishedChunks(const CampaignProgress& progress, std::size_t chunk);

/// Slurm's --array value for `indices` (sorted, distinct): ranges "0-9,12,15-20", then
/// "%K" when `limit` > 0. Throws std::invalid_argument when `indices` is empty.
std::string arraySpec(const std::vector<std::size_t>& indices, int limit);

/// The default --time of one element: chunk × (planning time limit + optimization, at most
/// the time limit again + 60 s of setup), in whole minutes, "D-HH:MM:SS".
std::string estimatedElementTime(const Campaign& campaign, std::size_t chunk);

/// The sbatch script running the elements `indices` of `campaign`'s plan (digest `digest`):
/// job name, array, output files in `<results>/slurm/`, --cpus-per-task = threads, memory,
/// partition, time, then `exec afford campaign run-task`.
std::string sbatchScript(const Campaign& campaign, const SlurmOptions& options,
                         const std::vector<std::size_t>& indices, const std::string& digest);

}  // namespace afford::campaign
