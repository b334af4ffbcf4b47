/// @file measure.hpp
/// One measured solve, as `afford bench` and every campaign task run it: the solve pipeline
/// (solve_pipeline.hpp) with the planner's progress sampled into a series (what OMPL's benchmark
/// stores in its `progress` table) and the wall time of the whole call. Also how a campaign
/// task turns its problem into a Problem and its solve into a TaskResult.
///
/// Thread safety: reentrant; the registry and the problem are shared read-only.
#pragma once

#include <atomic>
#include <functional>
#include <memory>
#include <vector>

#include "afford/campaign/result.hpp"
#include "afford/cell/cell.hpp"
#include "afford/planning/plugin.hpp"
#include "afford/planning/problem_builder.hpp"
#include "afford/planning/solve_pipeline.hpp"

namespace afford::campaign {

struct Measurement {
  SolveOutcome outcome;
  std::vector<ProgressSample> progress;
  double wallTime = 0.0;  ///< seconds of the whole call: planning and optimizing
};

/// Solves `problem` with `settings` and records a progress sample every `sampleInterval`
/// seconds of planning (the planner reports at least every 100 ms, so samples are no denser
/// than that). `progress`, when given, also receives every report. Throws what
/// solveWithSettings throws (std::invalid_argument for bad settings, unknown plugins).
Measurement measureSolve(const PluginRegistry& registry,
                         const std::shared_ptr<const Problem>& problem,
                         const SolveSettings& settings, double sampleInterval,
                         const std::atomic<bool>* cancel = nullptr,
                         const ProgressCallback& progress = {});

/// The seed every task samples its problem's self-collision matrix with.
inline constexpr std::uint64_t kMatrixSeed = kCollisionMatrixSeed;

/// The cell of a campaign problem: the built-in example, the project's cell or the scene's.
/// Throws ImportError / storage::StorageError / std::invalid_argument naming the file.
CellDescription loadProblemCell(const ProblemSpec& problem);

/// Runs `task` of `campaign` on `problem` (built from the task's problem with the campaign's
/// acm_samples) and returns its result; nullopt when `cancel` was raised (a cancelled task has
/// no result). Bad settings (unknown plugin or parameter) throw std::invalid_argument.
std::optional<TaskResult> runTask(const PluginRegistry& registry, const Campaign& campaign,
                                  const Task& task, const std::shared_ptr<const Problem>& problem,
                                  const std::atomic<bool>* cancel = nullptr);

}  // namespace afford::campaign
