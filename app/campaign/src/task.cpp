#include "afford/campaign/task.hpp"

#include <cstdio>

#include "afford/storage/sha256.hpp"

namespace afford::campaign {

namespace {

std::string hexDouble(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%a", v);  // exact: the hash does not depend on rounding
  return buf;
}

void appendList(std::string& key, const char* tag, const std::vector<std::string>& items) {
  key += tag;
  key += ' ';
  key += std::to_string(items.size());
  for (const std::string& s : items) {
    key += '\n';
    key += s;
  }
  key += '\n';
}

}  // namespace

std::vector<Task> planTasks(const Campaign& c) {
  std::vector<Task> tasks;
  tasks.reserve(c.taskCount());
  const std::string limits = "time_limit " + hexDouble(c.timeLimit) + "\nmax_iterations " +
                             std::to_string(c.maxIterations) + "\nthreads " +
                             std::to_string(c.threads) + "\nacm_samples " +
                             std::to_string(c.acmSamples) + "\n";
  for (std::size_t p = 0; p < c.problems.size(); ++p)
    for (std::size_t k = 0; k < c.planners.size(); ++k)
      for (std::size_t o = 0; o < c.optimizers.size(); ++o) {
        // Everything but the seed, written once per combination.
        std::string prefix = "afford campaign task 1\nproblem " + c.problems[p].contentKey +
                             "\nplanner " + c.planners[k].planner + "\n";
        appendList(prefix, "parameters", c.planners[k].parameters);
        prefix += "optimizer " + c.optimizers[o].optimizer + "\n";
        appendList(prefix, "optimizer_parameters", c.optimizers[o].parameters);
        prefix += limits;
        for (const std::uint64_t seed : c.seeds) {
          Task t;
          t.index = tasks.size();
          t.problem = p;
          t.planner = k;
          t.optimizer = o;
          t.seed = seed;
          t.hash = storage::sha256Hex(prefix + "seed " + std::to_string(seed) + "\n");
          tasks.push_back(std::move(t));
        }
      }
  return tasks;
}

std::string planDigest(const std::vector<Task>& tasks) {
  std::string hashes;
  hashes.reserve(tasks.size() * 64);
  for (const Task& t : tasks) hashes += t.hash;
  return storage::sha256Hex(hashes).substr(0, 16);
}

SolveSettings settingsOf(const Campaign& c, const Task& t) {
  SolveSettings s;
  s.planner = c.planners.at(t.planner).planner;
  s.plannerParameters = c.planners.at(t.planner).parameters;
  s.optimizer = c.optimizers.at(t.optimizer).optimizer;
  s.optimizerParameters = c.optimizers.at(t.optimizer).parameters;
  s.seed = t.seed;
  s.timeLimit = c.timeLimit;
  s.maxIterations = c.maxIterations;
  s.threads = c.threads;
  return s;
}

std::string configurationName(const Campaign& c, const Task& t) {
  const std::string& label = c.planners.at(t.planner).label;
  const OptimizerConfig& o = c.optimizers.at(t.optimizer);
  if (c.optimizers.size() == 1 && o.optimizer == "none") return label;
  std::string name = label + "+" + o.optimizer;
  if (c.optimizers.size() > 1 && !o.parameters.empty()) {  // one optimizer listed twice
    name += '#';
    name += std::to_string(t.optimizer);
  }
  return name;
}

}  // namespace afford::campaign
