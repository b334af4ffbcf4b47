// The mrrt planner plugin on the built-in examples, reported like published planner benchmarks:
// for seeds 1..20 (single thread, 60 s per seed), the number of seeds run, the number solved,
// the success fraction, and over solved seeds the mean and median wall time (setup + solve),
// the mean node count and the median iteration count. A waypoints ablation on pick-place
// (GraphOptions::waypoints = false, both sides with discretized validation) gives the ratio of
// medians.
//
// The whole executable is kept to 30 minutes: each benchmark gets an equal share of what
// remains of the global budget (time a benchmark leaves unused goes to the next ones). A seed
// whose time limit was shortened by the budget and that did not solve is not counted; the
// seeds counter says how many seeds were actually run.
#include <benchmark/benchmark.h>
#include "bench_support.hpp"

#include <algorithm>
#include <chrono>
#include <iostream>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "afford/cell/examples.hpp"
#include "afford/planning/plugin.hpp"
#include "afford/planning/problem_builder.hpp"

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
    9;  // registered below: shares of the budget (a filter leaves some unused)

const Clock::time_point kStart = Clock::now();

double secondsSince(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

// Google Benchmark's CSV reporter needs the same counters in every run: all start at 0.
void declareCounters(benchmark::State& state) {
  for (const char* c : {"seeds", "solved", "success", "mean_s", "median_s", "mean_nodes",
                        "median_iterations", "median_ratio_no_waypoints"})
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
};

Summary runSeeds(benchmark::State& state, const std::string& example, bool waypoints,
                 const std::map<std::string, std::string>& params = {}) {
  declareCounters(state);
  if (!registry().hasPlanner("mrrt")) {
    state.SkipWithError("the mrrt plugin is not loaded");
    return {};
  }
  const auto problem = exampleProblem(example, waypoints);  // outside the timed region
  // This benchmark's share of what remains of the global budget.
  const int left = std::max(1, kBenchmarks - benchmarksStarted++);
  const double budget = std::max(0.0, (kTotalBudget - secondsSince(kStart)) / left);

  Summary s;
  std::vector<double> seconds, nodes, iterations;
  for (auto _ : state) {
    const Clock::time_point t0 = Clock::now();
    for (int seed = 1; seed <= kSeeds; ++seed) {
      const double remaining = budget - secondsSince(t0);
      if (remaining <= 0.5) break;
      auto planner = registry().createPlanner("mrrt");
      for (const auto& [k, v] : params) planner->editParameters().set(k, v);
      StopCondition stop;
      stop.timeLimit = std::min(kSeedTimeLimit, remaining);
      const Clock::time_point ts = Clock::now();
      planner->setup(problem, static_cast<std::uint64_t>(seed));
      const PlannerStatus status = planner->solve(stop);
      const double dt = secondsSince(ts);
      // A seed stopped by the budget rather than by its own 60 s is not counted.
      if (status == PlannerStatus::TimeLimit && stop.timeLimit < kSeedTimeLimit) break;
      ++s.seeds;
      if (status != PlannerStatus::Solved) continue;
      ++s.solved;
      seconds.push_back(dt);
      nodes.push_back(static_cast<double>(planner->statistics().nodes));
      iterations.push_back(static_cast<double>(planner->statistics().iterations));
    }
  }
  s.medianSeconds = median(seconds);
  state.counters["seeds"] = s.seeds;
  state.counters["solved"] = s.solved;
  state.counters["success"] = s.seeds > 0 ? static_cast<double>(s.solved) / s.seeds : 0.0;
  state.counters["mean_s"] = mean(seconds);
  state.counters["median_s"] = s.medianSeconds;
  state.counters["mean_nodes"] = mean(nodes);
  state.counters["median_iterations"] = median(iterations);
  return s;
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
double pickPlaceDiscretizedMedian = 0.0;  // 0: not run
const std::map<std::string, std::string> kDiscretized = {{"validation", "discretized"}};
void BM_MrrtPickPlaceDiscretized(benchmark::State& state) {
  pickPlaceDiscretizedMedian = runSeeds(state, "pick-place", true, kDiscretized).medianSeconds;
}
void BM_MrrtPickPlaceNoWaypoints(benchmark::State& state) {
  const Summary s = runSeeds(state, "pick-place", false, kDiscretized);
  if (pickPlaceDiscretizedMedian > 0.0 && s.medianSeconds > 0.0)
    state.counters["median_ratio_no_waypoints"] = s.medianSeconds / pickPlaceDiscretizedMedian;
}

// kBenchmarks above counts these.
BENCHMARK(BM_MrrtPickPlace)->Iterations(1)->UseRealTime()->Unit(benchmark::kSecond);
BENCHMARK(BM_MrrtDrawer)->Iterations(1)->UseRealTime()->Unit(benchmark::kSecond);
BENCHMARK(BM_MrrtFlip)->Iterations(1)->UseRealTime()->Unit(benchmark::kSecond);
BENCHMARK(BM_MrrtFlipCrossed)->Iterations(1)->UseRealTime()->Unit(benchmark::kSecond);
BENCHMARK(BM_MrrtSwap)->Iterations(1)->UseRealTime()->Unit(benchmark::kSecond);
BENCHMARK(BM_MrrtStack)->Iterations(1)->UseRealTime()->Unit(benchmark::kSecond);
BENCHMARK(BM_MrrtHandover)->Iterations(1)->UseRealTime()->Unit(benchmark::kSecond);
BENCHMARK(BM_MrrtPickPlaceDiscretized)->Iterations(1)->UseRealTime()->Unit(benchmark::kSecond);
BENCHMARK(BM_MrrtPickPlaceNoWaypoints)->Iterations(1)->UseRealTime()->Unit(benchmark::kSecond);

}  // namespace
}  // namespace afford

BENCHMARK_MAIN();
