#include "afford/planning/race.hpp"

#include <atomic>
#include <mutex>
#include <thread>

namespace afford {

RaceResult raceSolve(const PluginRegistry& registry, const std::string& name,
                     const std::vector<std::string>& assignments,
                     const std::shared_ptr<const Problem>& problem, std::uint64_t baseSeed,
                     int threads, const StopCondition& stop, const ProgressCallback& progress) {
  if (threads < 1)
    throw std::invalid_argument("--threads " + std::to_string(threads) + ": need at least 1");
  RaceResult out;
  for (int i = 0; i < threads; ++i) {
    auto p = registry.createPlanner(name);
    for (const auto& a : assignments) p->editParameters().setFromAssignment(a);
    p->setup(problem, baseSeed + static_cast<std::uint64_t>(i));
    out.planners.push_back(std::move(p));
  }
  out.statuses.assign(threads, PlannerStatus::Cancelled);
  std::atomic<bool> done{false};
  std::atomic<int> winner{-1};
  // Each thread stops on its own limits, on the caller's cancel flag, or when another wins.
  const StopWatch watch(stop);
  auto run = [&](int i) {
    StopCondition mine = stop;
    mine.cancel = &done;
    std::atomic<bool> stopWatcherQuit{false};
    std::thread watcher;
    if (stop.cancel) {
      watcher = std::thread([&] {
        while (!stopWatcherQuit.load() && !done.load()) {
          if (stop.cancel->load()) done = true;
          std::this_thread::sleep_for(std::chrono::milliseconds(5));
        }
      });
    }
    const PlannerStatus s = out.planners[i]->solve(mine, i == 0 ? progress : ProgressCallback());
    out.statuses[i] = s;
    if (s == PlannerStatus::Solved) {
      int expected = -1;
      winner.compare_exchange_strong(expected, i);
      done = true;
    }
    stopWatcherQuit = true;
    if (watcher.joinable()) watcher.join();
  };
  if (threads == 1) {
    run(0);
  } else {
    std::vector<std::thread> pool;
    for (int i = 0; i < threads; ++i) pool.emplace_back(run, i);
    for (auto& t : pool) t.join();
  }
  out.elapsed = watch.elapsed();
  out.winner = winner.load();
  if (out.winner >= 0) {
    out.status = PlannerStatus::Solved;
  } else {
    // No solution: report why the first planner stopped (all stop for the same reasons).
    out.status = out.statuses[0];
    if (stop.cancel && stop.cancel->load()) out.status = PlannerStatus::Cancelled;
  }
  return out;
}

}  // namespace afford
