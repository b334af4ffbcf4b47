#include "afford/campaign/measure.hpp"

#include <algorithm>
#include <chrono>

#include "afford/cell/examples.hpp"
#include "afford/scene/scene_file.hpp"
#include "afford/storage/project_database.hpp"

namespace afford::campaign {

Measurement measureSolve(const PluginRegistry& registry,
                         const std::shared_ptr<const Problem>& problem,
                         const SolveSettings& settings, double sampleInterval,
                         const std::atomic<bool>* cancel, const ProgressCallback& progress) {
  Measurement m;
  double nextSample = 0.0;
  const auto start = std::chrono::steady_clock::now();
  m.outcome = solveWithSettings(registry, problem, settings, cancel, [&](const Progress& p) {
    // Progress comes from the planner's thread 0 only, in time order.
    if (p.elapsed >= nextSample) {
      m.progress.push_back(ProgressSample{p.elapsed, p.iterations, p.nodes, p.connectedComponents});
      nextSample = p.elapsed + sampleInterval;
    }
    if (progress) progress(p);
  });
  m.wallTime = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return m;
}

CellDescription loadProblemCell(const ProblemSpec& problem) {
  switch (problem.kind) {
    case ProblemKind::Example:
      return exampleCell(problem.source);
    case ProblemKind::Project: {
      storage::OpenOptions o;
      o.readOnly = true;
      return storage::ProjectDatabase::open(problem.source, o).loadCell();
    }
    case ProblemKind::Scene:
      return loadSceneFile(problem.source).cell;
  }
  throw std::logic_error("unknown problem kind");
}

std::optional<TaskResult> runTask(const PluginRegistry& registry, const Campaign& campaign,
                                  const Task& task, const std::shared_ptr<const Problem>& problem,
                                  const std::atomic<bool>* cancel) {
  TaskResult r = resultSkeleton(campaign, task);
  const SolveSettings settings = settingsOf(campaign, task);
  // About a hundred samples per run: enough for Planner Arena's progress plots, few enough
  // that a database of many thousand runs stays small.
  const double interval = std::max(0.1, campaign.timeLimit / 100.0);
  const Measurement m = measureSolve(registry, problem, settings, interval, cancel);
  if (m.outcome.status == PlannerStatus::Cancelled) return std::nullopt;
  r.outcome = outcomeOf(m.outcome.status);
  r.planningTime = m.outcome.race.elapsed;
  r.totalTime = m.wallTime;
  r.statistics = m.outcome.statistics;
  r.progress = m.progress;
  return r;
}

}  // namespace afford::campaign
