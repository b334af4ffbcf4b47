// Campaign scale (issue targets): `plan` of a 100,000-task campaign under 2 s and `collect` of
// 10,000 task results under 10 s. The results are generated (a realistic size each: about a
// hundred progress samples and a dozen transitions), written once through ResultStore into a
// temporary results folder, then read and merged into the OMPL benchmark database as
// `afford campaign collect` does. Counter: tasks (plan) or runs (collect).
#include <benchmark/benchmark.h>

#include <chrono>
#include <filesystem>
#include <iostream>

#include "afford/campaign/collect.hpp"

namespace afford::campaign {
namespace {
namespace fs = std::filesystem;

// 7 examples × 10 grid points × 1,430 seeds = 100,100 tasks.
const char* kLargeCampaign =
    "problems: [{example: all}]\n"
    "planners:\n"
    "  - planner: mrrt\n"
    "    grid: {goal_bias: [0.05, 0.1, 0.15, 0.2, 0.25], range: [0.1, 0.2]}\n"
    "seeds: 1430\ntime_limit: 60\n";

void BM_Plan100kTasks(benchmark::State& state) {
  std::size_t tasks = 0;
  for (auto _ : state) {
    const Campaign c = parseCampaignString(kLargeCampaign, "large.yaml", fs::temp_directory_path());
    const std::vector<Task> plan = planTasks(c);
    benchmark::DoNotOptimize(planDigest(plan));
    tasks = plan.size();
  }
  state.counters["tasks"] = double(tasks);
}
BENCHMARK(BM_Plan100kTasks)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(1.0);

TaskResult generated(const Campaign& c, const Task& t) {
  TaskResult r = resultSkeleton(c, t);
  r.outcome = t.index % 4 == 0 ? Outcome::TimeLimit : Outcome::Solved;
  r.planningTime = 0.01 * double(t.index % 500);
  r.totalTime = r.planningTime * 1.5;
  r.statistics.nodes = 100 + t.index % 1000;
  r.statistics.iterations = 50 + std::int64_t(t.index % 900);
  r.statistics.leaves = 7;
  r.statistics.eDistribution = 0.001;
  r.statistics.eFoliation = 0.3;
  r.statistics.pathLength = 3.0;
  r.statistics.optimizedLength = 2.0;
  r.statistics.duration = 5.0;
  for (int k = 0; k < 12; ++k)
    r.statistics.transitions.push_back(
        {"transition " + std::to_string(k), 40 + k, 5, 3, 2, 30 + k});
  for (int k = 0; k < 100; ++k)
    r.progress.push_back({0.1 * k, 10 * k, std::size_t(5 * k), std::size_t(1 + k / 10)});
  return r;
}

void BM_Collect10kResults(benchmark::State& state) {
  const fs::path dir = fs::temp_directory_path() / "afford_campaign_bench";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const Campaign c = parseCampaignString(
      "problems: [{example: all}]\nplanners:\n  - planner: mrrt\n"
      "    grid: {goal_bias: [0.1, 0.2]}\nseeds: 715\nresults: results\n",
      "collect.yaml", dir);  // 7 × 2 × 715 = 10,010 tasks
  const std::vector<Task> tasks = planTasks(c);
  const ResultStore store(c.resultsDir);
  for (const Task& t : tasks) store.write(generated(c, t));
  std::size_t runs = 0;
  double readSeconds = 0.0, writeSeconds = 0.0;
  for (auto _ : state) {
    const auto start = std::chrono::steady_clock::now();
    const Collected collected = collectResults(store, tasks);
    const auto read = std::chrono::steady_clock::now();
    writeCampaignDatabase(c, collected.finished, dir / "benchmark.db");
    readSeconds = std::chrono::duration<double>(read - start).count();
    writeSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - read).count();
    runs = collected.finished.size();
  }
  state.counters["tasks"] = double(runs);
  std::cout << "collect (last iteration): reading the results " << readSeconds
            << " s, writing the database " << writeSeconds << " s; " << runs << " runs, database "
            << double(fs::file_size(dir / "benchmark.db")) / (1024.0 * 1024.0) << " MiB\n";
  fs::remove_all(dir);
}
BENCHMARK(BM_Collect10kResults)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);

}  // namespace
}  // namespace afford::campaign

BENCHMARK_MAIN();
