// The mrrt planner plugin on the built-in examples, reported like published planner benchmarks:
// for seeds 1..20 (single thread, 60 s per seed), the number of seeds run, the number solved,
// the success fraction, and over solved seeds the mean and median wall time (setup + solve),
// the mean node count and the median iteration count. A waypoints ablation on pick-place
// (GraphOptions::waypoints = false, both sides with discretized validation) gives the ratio of
// medians, and docs/examples/ur5-box.yaml runs the same planner on third-party models
// (../shared/data; skipped when absent).
//
// The whole executable is kept to 30 minutes: each benchmark gets an equal share of what
// remains of the global budget (time a benchmark leaves unused goes to the next ones). A seed
// whose time limit was shortened by the budget and that did not solve is not counted; the
// seeds counter says how many seeds were actually run.
#include <benchmark/benchmark.h>
#include "bench_support.hpp"
#include "test_support.hpp"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "afford/cell/examples.hpp"
#include "afford/planning/plugin.hpp"
#include "afford/planning/problem_builder.hpp"
#include "afford/scene/scene_file.hpp"

namespace afford {
namespace {

using bench::mean;
using bench::median;
using bench::registry;

using Clock = std::chrono::steady_clock;

constexpr int kSeeds = 20;
constexpr double kSeedTimeLimit = 60.0;  // seconds
// Seconds, whole executable (problem building included): 20 seeds of every example fit in
// about 6 minutes, and the waypoints ablation, last, gets what is left (up to 60 s per seed).
constexpr double kTotalBudget = 1800.0;
constexpr int kBenchmarks =
    13;  // registered below: shares of the budget (a filter leaves some unused)

const Clock::time_point kStart = Clock::now();

double secondsSince(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

// Google Benchmark's CSV reporter needs the same counters in every run: all start at 0.
void declareCounters(benchmark::State& state) {
  for (const char* c : {"seeds", "solved", "success", "mean_s", "median_s", "median_s_all_seeds",
                        "mean_nodes", "median_iterations", "median_ratio_no_waypoints"})
    state.counters[c] = 0.0;
}

std::shared_ptr<const Problem> exampleProblem(const std::string& name, bool waypoints) {
  static std::map<std::pair<std::string, bool>, std::shared_ptr<const Problem>> cache;
  auto& p = cache[{name, waypoints}];
  if (!p) {
    ProblemOptions o;
    o.acm.samples = 500;
    o.graph.waypoints = waypoints;
    p = buildProblem(exampleCell(name), ImportOptions(), o);
  }
  return p;
}

int benchmarksStarted = 0;

struct Summary {
  int seeds = 0;
  int solved = 0;
  double medianSeconds = 0.0;
  double medianAllSeconds = 0.0;  ///< unsolved seeds counted at the time limit
};

/// Parameters as "KEY=VALUE" (ParameterSet::setFromAssignment).
using Assignments = std::vector<std::string>;

Summary runProblem(benchmark::State& state, const std::shared_ptr<const Problem>& problem,
                   const Assignments& params) {
  // This benchmark's share of what remains of the global budget.
  const int left = std::max(1, kBenchmarks - benchmarksStarted++);
  const double budget = std::max(0.0, (kTotalBudget - secondsSince(kStart)) / left);

  Summary s;
  // allSeconds: every seed run, an unsolved one at its time limit (a censored median: for the
  // ablation, where most seeds do not solve, the median over solved seeds alone says little).
  std::vector<double> seconds, allSeconds, nodes, iterations;
  for (auto _ : state) {
    const Clock::time_point t0 = Clock::now();
    for (int seed = 1; seed <= kSeeds; ++seed) {
      const double remaining = budget - secondsSince(t0);
      if (remaining <= 0.5) break;
      auto planner = registry().createPlanner("mrrt");
      for (const std::string& a : params) planner->editParameters().setFromAssignment(a);
      StopCondition stop;
      stop.timeLimit = std::min(kSeedTimeLimit, remaining);
      const Clock::time_point ts = Clock::now();
      planner->setup(problem, static_cast<std::uint64_t>(seed));
      const PlannerStatus status = planner->solve(stop);
      const double dt = secondsSince(ts);
      // A seed stopped by the budget rather than by its own 60 s is not counted.
      if (status == PlannerStatus::TimeLimit && stop.timeLimit < kSeedTimeLimit) break;
      ++s.seeds;
      allSeconds.push_back(status == PlannerStatus::Solved ? dt : kSeedTimeLimit);
      if (status != PlannerStatus::Solved) continue;
      ++s.solved;
      seconds.push_back(dt);
      nodes.push_back(static_cast<double>(planner->statistics().nodes));
      iterations.push_back(static_cast<double>(planner->statistics().iterations));
    }
  }
  s.medianSeconds = median(seconds);
  s.medianAllSeconds = median(allSeconds);
  state.counters["seeds"] = s.seeds;
  state.counters["solved"] = s.solved;
  state.counters["success"] = s.seeds > 0 ? static_cast<double>(s.solved) / s.seeds : 0.0;
  state.counters["mean_s"] = mean(seconds);
  state.counters["median_s"] = s.medianSeconds;
  state.counters["median_s_all_seeds"] = s.medianAllSeconds;
  state.counters["mean_nodes"] = mean(nodes);
  state.counters["median_iterations"] = median(iterations);
  return s;
}

Summary runSeeds(benchmark::State& state, const std::string& example, bool waypoints,
                 const Assignments& params = {}) {
  declareCounters(state);
  if (!registry().hasPlanner("mrrt")) {
    state.SkipWithError("the mrrt plugin is not loaded");
    return {};
  }
  return runProblem(state, exampleProblem(example, waypoints), params);  // built untimed
}

void BM_MrrtPickPlace(benchmark::State& state) {
  runSeeds(state, "pick-place", true);
}
void BM_MrrtDrawer(benchmark::State& state) {
  runSeeds(state, "drawer", true);
}
void BM_MrrtFlip(benchmark::State& state) {
  runSeeds(state, "flip", true);
}
void BM_MrrtFlipCrossed(benchmark::State& state) {
  runSeeds(state, "flip-crossed", true);
}
void BM_MrrtSwap(benchmark::State& state) {
  runSeeds(state, "swap", true);
}
void BM_MrrtStack(benchmark::State& state) {
  runSeeds(state, "stack", true);
}
void BM_MrrtHandover(benchmark::State& state) {
  runSeeds(state, "handover", true);
}
// The waypoints ablation validates paths by sampling (`validation = discretized`) on both
// sides: without waypoints a carried object starts its transfer touching its support, and the
// progressive validation, which certifies clearance, can never leave that contact (0 seeds
// solved in 60 s); with waypoints the lift edge's collision mask lets it go. HPP's published
// figures (0.12 s vs 26.2 s) were measured with discretized collision checking too.
double pickPlaceDiscretizedMedian = 0.0;  // over all seeds; 0: not run
const Assignments kDiscretized = {"validation=discretized"};
void BM_MrrtPickPlaceDiscretized(benchmark::State& state) {
  pickPlaceDiscretizedMedian = runSeeds(state, "pick-place", true, kDiscretized).medianAllSeconds;
}
void BM_MrrtPickPlaceNoWaypoints(benchmark::State& state) {
  const Summary s = runSeeds(state, "pick-place", false, kDiscretized);
  // Medians over all seeds, unsolved ones at 60 s: a lower bound when half or more do not solve.
  if (pickPlaceDiscretizedMedian > 0.0 && s.medianAllSeconds > 0.0)
    state.counters["median_ratio_no_waypoints"] = s.medianAllSeconds / pickPlaceDiscretizedMedian;
}

// Ablations formerly run in the unit tests (tests/planning/mrrt_test.cpp keeps four seeds of
// the first): leaf tracking on flip-crossed, both sides with goal_bias 0 (a goal-biased
// sample's projection can land in the other component's leaf, which would blur what is
// ablated); goal-leaf bias on stack.
void BM_MrrtFlipCrossedGoalBias0(benchmark::State& state) {
  runSeeds(state, "flip-crossed", true, {"goal_bias=0"});
}
void BM_MrrtFlipCrossedNoLeafTracking(benchmark::State& state) {
  runSeeds(state, "flip-crossed", true, {"goal_bias=0", "leaf_tracking=false"});
}
void BM_MrrtStackNoGoalLeafBias(benchmark::State& state) {
  runSeeds(state, "stack", true, {"goal_leaf_bias=0"});
}

// The same planner on a cell of third-party models: docs/examples/ur5-box.yaml (the UR5 of
// example-robot-data moves the hpp_tutorial box 0.5 m along the hpp_tutorial table), with the
// scene's planner parameters. Skipped when ../shared/data is absent.
void BM_MrrtUr5BoxSharedData(benchmark::State& state) {
  declareCounters(state);
  const auto data = test::sharedDataDir();
  if (!data) {
    state.SkipWithError(
        "../shared/data is absent (beside the project root): the third-party "
        "models of docs/examples/ur5-box.yaml are not available");
    return;
  }
  if (!registry().hasPlanner("mrrt")) {
    state.SkipWithError("the mrrt plugin is not loaded");
    return;
  }
  SceneOptions so;
  so.packageRoots = {*data};
  so.useRosPackagePath = false;
  const SceneFile scene =
      loadSceneFile(std::filesystem::path(AFFORD_SOURCE_DIR) / "docs/examples/ur5-box.yaml", so);
  ImportOptions io;
  io.packageRoots = scene.packageRoots;
  io.useRosPackagePath = false;
  ProblemOptions o;
  o.acm.samples = 500;
  runProblem(state, buildProblem(scene.cell, io, o), scene.settings.plannerParameters);
}

// kBenchmarks above counts these.
BENCHMARK(BM_MrrtPickPlace)->Iterations(1)->UseRealTime()->Unit(benchmark::kSecond);
BENCHMARK(BM_MrrtDrawer)->Iterations(1)->UseRealTime()->Unit(benchmark::kSecond);
BENCHMARK(BM_MrrtFlip)->Iterations(1)->UseRealTime()->Unit(benchmark::kSecond);
BENCHMARK(BM_MrrtFlipCrossed)->Iterations(1)->UseRealTime()->Unit(benchmark::kSecond);
BENCHMARK(BM_MrrtSwap)->Iterations(1)->UseRealTime()->Unit(benchmark::kSecond);
BENCHMARK(BM_MrrtStack)->Iterations(1)->UseRealTime()->Unit(benchmark::kSecond);
BENCHMARK(BM_MrrtHandover)->Iterations(1)->UseRealTime()->Unit(benchmark::kSecond);
BENCHMARK(BM_MrrtUr5BoxSharedData)->Iterations(1)->UseRealTime()->Unit(benchmark::kSecond);
BENCHMARK(BM_MrrtPickPlaceDiscretized)->Iterations(1)->UseRealTime()->Unit(benchmark::kSecond);
BENCHMARK(BM_MrrtPickPlaceNoWaypoints)->Iterations(1)->UseRealTime()->Unit(benchmark::kSecond);
BENCHMARK(BM_MrrtFlipCrossedGoalBias0)->Iterations(1)->UseRealTime()->Unit(benchmark::kSecond);
BENCHMARK(BM_MrrtFlipCrossedNoLeafTracking)->Iterations(1)->UseRealTime()->Unit(benchmark::kSecond);
BENCHMARK(BM_MrrtStackNoGoalLeafBias)->Iterations(1)->UseRealTime()->Unit(benchmark::kSecond);

}  // namespace
}  // namespace afford

BENCHMARK_MAIN();
