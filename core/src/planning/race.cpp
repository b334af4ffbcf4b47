#include "afford/planning/race.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <mutex>
#include <system_error>
#include <thread>

namespace afford {

int maxRaceThreads() {
  const unsigned cores = std::thread::hardware_concurrency();
  return int(std::clamp(4u * cores, 4u, 256u));
}

int capRaceThreads(int requested, std::string* message) {
  const int limit = maxRaceThreads();
  const int capped = std::clamp(requested, 1, limit);
  if (message) {
    message->clear();
    if (capped != requested)
      *message = "threads " + std::to_string(requested) + " is outside 1.." +
                 std::to_string(limit) + " (4 x the " +
                 std::to_string(std::thread::hardware_concurrency()) +
                 " hardware threads, at least 4, at most 256); using " + std::to_string(capped);
  }
  return capped;
}

RaceResult raceSolve(const PluginRegistry& registry, const std::vector<RaceEntrant>& entrants,
                     const std::shared_ptr<const Problem>& problem, const StopCondition& stop,
                     const ProgressCallback& progress) {
  const int threads = int(entrants.size());
  if (threads < 1) throw std::invalid_argument("a race needs at least one planner");
  if (threads > maxRaceThreads())
    throw std::invalid_argument(std::to_string(threads) + " planners: at most " +
                                std::to_string(maxRaceThreads()) +
                                " race on this machine (4 x its hardware threads)");
  RaceResult out;
  out.entrants = entrants;
  for (const RaceEntrant& entrant : entrants) {
    auto p = registry.createPlanner(entrant.planner);
    for (const auto& a : entrant.assignments) p->editParameters().setFromAssignment(a);
    p->setup(problem, entrant.seed);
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
    const PlannerStatus s = out.planners[i]->solve(mine, i == 0 ? progress : ProgressCallback());
    out.statuses[i] = s;
    if (s == PlannerStatus::Solved) {
      int expected = -1;
      winner.compare_exchange_strong(expected, i);
      done = true;
    }
  };
  // One watcher forwards the caller's cancel flag to the shared one the planners poll.
  std::atomic<bool> watcherQuit{false};
  std::thread watcher;
  std::vector<std::thread> pool;
  auto stopAll = [&] {
    done = true;
    for (auto& t : pool) t.join();
    watcherQuit = true;
    if (watcher.joinable()) watcher.join();
  };
  try {
    if (stop.cancel)
      watcher = std::thread([&] {
        while (!watcherQuit.load()) {
          if (stop.cancel->load()) done = true;
          std::this_thread::sleep_for(std::chrono::milliseconds(5));
        }
      });
    if (threads > 1) {
      pool.reserve(std::size_t(threads));
      for (int i = 0; i < threads; ++i) pool.emplace_back(run, i);
    }
  } catch (const std::system_error& e) {
    stopAll();
    throw std::system_error(e.code(), "cannot start planner thread " +
                                          std::to_string(pool.size() + 1) + " of " +
                                          std::to_string(threads) + "; give fewer --threads");
  }
  if (threads == 1) run(0);
  for (auto& t : pool) t.join();
  pool.clear();
  watcherQuit = true;
  if (watcher.joinable()) watcher.join();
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
