#include "afford/campaign/collect.hpp"

#include <algorithm>
#include <map>
#include <set>
#include <thread>

#include "afford/storage/benchmark_database.hpp"

namespace afford::campaign {

CampaignProgress scanProgress(const ResultStore& store, const std::vector<Task>& tasks) {
  CampaignProgress p;
  p.states.reserve(tasks.size());
  for (const Task& t : tasks) {
    TaskState s = TaskState::Pending;
    if (const auto r = store.read(t.hash)) {
      s = isFinished(r->outcome) ? TaskState::Finished : TaskState::Failed;
      if (r->outcome == Outcome::Solved) ++p.solved;
    } else {
      std::error_code ec;
      s = std::filesystem::exists(store.startedPath(t.hash), ec) ? TaskState::Started
                                                                 : TaskState::Pending;
    }
    p.states.push_back(s);
    switch (s) {
      case TaskState::Pending:
        ++p.pending;
        break;
      case TaskState::Started:
        ++p.started;
        break;
      case TaskState::Finished:
        ++p.finished;
        break;
      case TaskState::Failed:
        ++p.failed;
        break;
    }
  }
  return p;
}

Collected collectResults(const ResultStore& store, const std::vector<Task>& tasks) {
  // Reading and parsing thousands of result files is most of a collect: spread it over the
  // cores, each thread filling its own slice, then merge in plan order.
  std::vector<std::optional<TaskResult>> read(tasks.size());
  const std::size_t threads = std::clamp<std::size_t>(std::thread::hardware_concurrency(), 1, 8);
  const std::size_t slice = (tasks.size() + threads - 1) / threads;
  std::vector<std::thread> workers;
  for (std::size_t w = 0; w < threads && w * slice < tasks.size(); ++w)
    workers.emplace_back([&, w] {
      for (std::size_t i = w * slice; i < std::min(tasks.size(), (w + 1) * slice); ++i)
        read[i] = store.read(tasks[i].hash);
    });
  for (std::thread& t : workers) t.join();
  Collected c;
  for (std::optional<TaskResult>& r : read) {
    if (!r)
      ++c.missing;
    else if (isFinished(r->outcome))
      c.finished.push_back(std::move(*r));
    else
      c.failed.push_back(std::move(*r));
  }
  return c;
}

namespace {

int statusIndex(Outcome o) {
  // The order of storage::benchmarkStatusNames().
  switch (o) {
    case Outcome::Solved:
      return 0;
    case Outcome::TimeLimit:
      return 1;
    case Outcome::IterationLimit:
      return 2;
    case Outcome::InvalidStart:
      return 3;
    case Outcome::InvalidGoal:
      return 4;
    case Outcome::Error:
    case Outcome::Crashed:
      break;
  }
  throw std::logic_error("a failed task is not a benchmark run");
}

std::string setupText(const Campaign& c, const ProblemSpec& p) {
  std::string optimizers;
  for (const OptimizerConfig& o : c.optimizers)
    optimizers += (optimizers.empty() ? "" : ", ") + o.optimizer;
  return "Afford campaign '" + c.name + "' (" + c.file.string() + "): " + toString(p.kind) + " " +
         p.source + "; optimizers " + optimizers + "; " + std::to_string(c.threads) +
         " thread(s) per task; max iterations " + std::to_string(c.maxIterations) +
         "; collision matrix samples " + std::to_string(c.acmSamples);
}

}  // namespace

void writeCampaignDatabase(const Campaign& c, const std::vector<TaskResult>& finished,
                           const std::filesystem::path& file) {
  std::vector<storage::BenchmarkExperiment> experiments;
  std::map<std::string, std::size_t> experimentOf;
  std::vector<std::set<std::string>> hosts(c.problems.size());
  for (const ProblemSpec& p : c.problems) {
    storage::BenchmarkExperiment e;
    e.name = p.name;
    e.setup = setupText(c, p);
    e.timeLimit = c.timeLimit;
    e.memoryLimit = c.memoryMb;
    e.runCount = static_cast<int>(c.seeds.size());
    e.version = affordVersion();
    e.seed = std::to_string(c.seeds.front());
    experimentOf[p.name] = experiments.size();
    experiments.push_back(std::move(e));
  }
  std::vector<storage::BenchmarkPlanner> planners;
  std::map<std::string, std::size_t> plannerOf;
  std::vector<storage::BenchmarkRun> runs;
  runs.reserve(finished.size());
  std::set<std::string> seen;
  for (const TaskResult& r : finished) {
    if (!seen.insert(r.hash).second) continue;  // a task is one run, however often it was read
    const auto e = experimentOf.find(r.problem);
    if (e == experimentOf.end())
      throw std::invalid_argument("task " + r.hash + ": problem '" + r.problem +
                                  "' is not in the campaign");
    auto [p, fresh] = plannerOf.emplace(r.configuration, planners.size());
    if (fresh) {
      std::string settings = "planner=" + r.planner + ";";
      for (const std::string& a : r.plannerParameters) settings += a + ";";
      settings += "optimizer=" + r.optimizer + ";";
      for (const std::string& a : r.optimizerParameters) settings += "optimizer." + a + ";";
      settings += "threads=" + std::to_string(c.threads) + ";";
      planners.push_back(storage::BenchmarkPlanner{r.configuration, settings});
    }
    storage::BenchmarkExperiment& ex = experiments[e->second];
    ex.totalTime += r.totalTime;
    if (ex.date.empty() || r.started < ex.date) ex.date = r.started;
    hosts[e->second].insert(r.host);
    storage::BenchmarkRun run;
    run.experiment = e->second;
    run.planner = p->second;
    run.status = statusIndex(r.outcome);
    run.solved = r.outcome == Outcome::Solved;
    run.seed = r.seed;
    run.time = r.planningTime;
    run.totalTime = r.totalTime;
    run.statistics = r.statistics;
    for (const ProgressSample& s : r.progress)
      run.progress.push_back(
          storage::BenchmarkProgress{s.time, s.iterations, s.nodes, s.components});
    run.taskHash = r.hash;
    run.host = r.host;
    run.started = r.started;
    run.message = r.message;
    runs.push_back(std::move(run));
  }
  for (std::size_t i = 0; i < experiments.size(); ++i) {
    std::string names;
    for (const std::string& h : hosts[i]) names += (names.empty() ? "" : ",") + h;
    experiments[i].hostname = names;
  }
  storage::writeBenchmarkDatabase(file, experiments, planners, runs);
}

}  // namespace afford::campaign
