// The transition-probability sweep of the KTH thesis §7.3: the mrrt planner on a grid of
// P(NH→H) × P(H→NH), p in {0.1, 0.3, 0.5, 0.7, 0.9} for both (25 cells).
//
// Mapping onto the constraint graph's selection weights (GraphOptions::weights, by name; the
// global graspWeight cannot separate grasps from releases):
//  - in a grasp state holding nothing, the transit loop gets 1 − P(NH→H) and the grasps leaving
//    it (waypoint chains and level-set shortcuts, named "G > H | S") share P(NH→H);
//  - in a state holding something, the transfer loop gets 1 − P(H→NH) and the releases leaving
//    it ("G < H | T", chains and level sets) share P(H→NH). Further grasps from a holding state
//    (none on drawer or pick-place) keep their default weight.
//
// Seeds run in rounds (seed k on every cell, then seed k + 1), so every cell has the same
// number of seeds: at least kMinSeeds, at most kMaxSeeds, as many as the ~3 minute budget
// allows (shared equally between the benchmarks). Each solve is capped at kMaxIterations
// iterations or kSolveTimeLimit seconds. Per cell: success ratio, and over all seeds (solved
// or not) mean nodes, mean e_distri and mean e_foliation (PlannerStatistics, the KTH thesis §7.2).
//
// Outputs: Google Benchmark's table (one benchmark per example, Iterations(1)), the grid as
// CSV in build/bench/sweep_<example>.csv, a printed table, and an SVG heat map (success ratio
// and mean nodes) in docs/images/sweep-<example>.svg, written here by a small SVG writer.
#include <benchmark/benchmark.h>
#include "bench_support.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "afford/campaign/svg.hpp"
#include "afford/cell/examples.hpp"
#include "afford/graph/factory.hpp"
#include "afford/graph/graph.hpp"
#include "afford/planning/plugin.hpp"
#include "afford/planning/problem_builder.hpp"

namespace afford {
namespace {

using bench::registry;

using Clock = std::chrono::steady_clock;

const std::vector<double> kProbabilities = {0.1, 0.3, 0.5, 0.7, 0.9};
constexpr int kMinSeeds = 3;
constexpr int kMaxSeeds = 20;  // the KTH thesis ran twenty seeds per cell
constexpr std::int64_t kMaxIterations = 2000;
constexpr double kSolveTimeLimit = 10.0;  // seconds
constexpr double kTotalBudget = 175.0;    // seconds, whole executable
constexpr int kBenchmarks = 2;            // registered below: shares of the budget

const Clock::time_point kStart = Clock::now();

double secondsSince(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

// Google Benchmark's CSV reporter needs the same counters in every run: all start at 0.
void declareCounters(benchmark::State& state) {
  for (const char* c : {"cells", "seeds_per_cell", "best_success", "best_p_nh_h", "best_p_h_nh",
                        "worst_success", "mean_success", "min_mean_nodes"})
    state.counters[c] = 0.0;
}

// The selection weights by name for one cell of the grid (see the file comment).
std::map<std::string, double> transitionWeights(const Graph& graph, double pNhH, double pHNh) {
  std::map<std::string, double> weights;
  for (StateIndex s = 0; s < static_cast<StateIndex>(graph.states().size()); ++s) {
    const State& state = graph.state(s);
    if (state.isWaypoint()) continue;
    const bool holding = state.numberOfGrasps() > 0;
    // Leaving transitions named as GraphOptions::weights expects (a chain by its name).
    std::vector<std::string> loops, leaving;
    for (TransitionIndex ti : graph.outgoing(s)) {
      const Transition& t = graph.transition(ti);
      if (t.isLoop()) {
        loops.push_back(t.name);
        continue;
      }
      const TransitionKind wanted = holding ? TransitionKind::Release : TransitionKind::Grasp;
      if (t.kind != wanted) continue;
      if (t.chain >= 0) {
        if (t.chainStep != 0) continue;
        leaving.push_back(graph.chain(t.chain).name);
      } else {
        leaving.push_back(t.name);
      }
    }
    const double p = holding ? pHNh : pNhH;
    for (const auto& n : loops) weights[n] = 1.0 - p;
    for (const auto& n : leaving) weights[n] = p / static_cast<double>(leaving.size());
  }
  return weights;
}

struct Cell {
  double pNhH = 0.0, pHNh = 0.0;
  std::shared_ptr<const Problem> problem;
  int seeds = 0, solved = 0;
  double nodes = 0.0, eDistri = 0.0, eFoliation = 0.0;  // sums over seeds
  double success() const { return seeds > 0 ? static_cast<double>(solved) / seeds : 0.0; }
  double meanNodes() const { return seeds > 0 ? nodes / seeds : 0.0; }
  double meanEDistri() const { return seeds > 0 ? eDistri / seeds : 0.0; }
  double meanEFoliation() const { return seeds > 0 ? eFoliation / seeds : 0.0; }
};

// The 25 cells' problems: one base problem (collision scene, initial configuration, goal)
// whose graph is rebuilt with each cell's weights.
std::vector<Cell> buildGrid(const std::string& example) {
  const CellDescription description = exampleCell(example);
  ProblemOptions o;
  o.acm.samples = 500;
  const auto base = buildProblem(description, ImportOptions(), o);
  GraphOptions go = o.graph;
  go.rules.insert(go.rules.end(), description.graphRules.begin(), description.graphRules.end());
  std::vector<Cell> cells;
  for (double pNhH : kProbabilities) {
    for (double pHNh : kProbabilities) {
      Cell c;
      c.pNhH = pNhH;
      c.pHNh = pHNh;
      GraphOptions cellOptions = go;
      cellOptions.weights = transitionWeights(*base->graph, pNhH, pHNh);
      auto problem = std::make_shared<Problem>(*base);
      problem->graph = buildGraph(base->model, cellOptions);
      c.problem = std::move(problem);
      cells.push_back(std::move(c));
    }
  }
  return cells;
}

using campaign::formatNumber;

void writeCsv(const std::string& path, const std::vector<Cell>& cells) {
  std::filesystem::create_directories(std::filesystem::path(path).parent_path());
  std::ofstream out(path);
  out << "p_nh_h,p_h_nh,seeds,success,mean_nodes,e_distri,e_foliation\n";
  for (const Cell& c : cells)
    out << c.pNhH << ',' << c.pHNh << ',' << c.seeds << ',' << c.success() << ',' << c.meanNodes()
        << ',' << c.meanEDistri() << ',' << c.meanEFoliation() << '\n';
}

void printTable(const std::string& example, const std::vector<Cell>& cells) {
  std::cout << "\nTransition-probability sweep, " << example << "\n"
            << "| P(NH→H) | P(H→NH) | seeds | success | mean nodes | e_distri | e_foliation |\n"
            << "|---|---|---|---|---|---|---|\n";
  for (const Cell& c : cells)
    std::cout << "| " << formatNumber("%.1f", c.pNhH) << " | " << formatNumber("%.1f", c.pHNh)
              << " | " << c.seeds << " | " << formatNumber("%.2f", c.success()) << " | "
              << formatNumber("%.1f", c.meanNodes()) << " | "
              << formatNumber("%.4f", c.meanEDistri()) << " | "
              << formatNumber("%.3f", c.meanEFoliation()) << " |\n";
  std::cout << std::flush;
}

// --- Heat maps over the grid (afford::campaign's SVG writer) ---------------------------

using campaign::SvgDocument;

// One heat map at (x0, y0): x = P(H→NH), y = P(NH→H) (high values at the top).
void heatMap(SvgDocument& svg, double x0, double y0, const std::string& title,
             const std::vector<Cell>& cells, const std::function<double(const Cell&)>& value,
             double lo, double hi, const char* format) {
  const double cell = 56.0;
  const int n = static_cast<int>(kProbabilities.size());
  svg.text(x0 + n * cell / 2, y0 - 12, title, 14);
  for (const Cell& c : cells) {
    const auto ix =
        std::find(kProbabilities.begin(), kProbabilities.end(), c.pHNh) - kProbabilities.begin();
    const auto iy =
        std::find(kProbabilities.begin(), kProbabilities.end(), c.pNhH) - kProbabilities.begin();
    const double x = x0 + static_cast<double>(ix) * cell;
    const double y = y0 + static_cast<double>(n - 1 - iy) * cell;
    const double v = value(c);
    const double t = hi > lo ? (v - lo) / (hi - lo) : 0.5;
    svg.rect(x, y, cell, cell, campaign::blueRamp(t));
    svg.text(x + cell / 2, y + cell / 2 + 4, formatNumber(format, v), 11, "middle", 0.0,
             t > 0.55 ? "#ffffff" : "#000000");
  }
  for (int i = 0; i < n; ++i) {
    svg.text(x0 + (i + 0.5) * cell, y0 + n * cell + 16, formatNumber("%.1f", kProbabilities[i]),
             11);
    svg.text(x0 - 8, y0 + (n - 1 - i + 0.5) * cell + 4, formatNumber("%.1f", kProbabilities[i]), 11,
             "end");
  }
  svg.text(x0 + n * cell / 2, y0 + n * cell + 36, "P(H→NH) (release vs transfer loop)", 12);
  svg.text(x0 - 36, y0 + n * cell / 2, "P(NH→H) (grasp vs transit loop)", 12, "middle", -90.0);
}

void writeSvg(const std::string& path, const std::string& example, const std::vector<Cell>& cells,
              int seeds) {
  double maxNodes = 0.0, minNodes = 1e300;
  for (const Cell& c : cells) {
    maxNodes = std::max(maxNodes, c.meanNodes());
    minNodes = std::min(minNodes, c.meanNodes());
  }
  SvgDocument svg(760, 430);
  svg.text(380, 24,
           "mrrt on '" + example + "': transition-probability sweep (" + std::to_string(seeds) +
               " seeds per cell, ≤ " + std::to_string(kMaxIterations) + " iterations)",
           15);
  heatMap(
      svg, 80, 70, "success ratio", cells, [](const Cell& c) { return c.success(); }, 0.0, 1.0,
      "%.2f");
  heatMap(
      svg, 440, 70, "mean nodes", cells, [](const Cell& c) { return c.meanNodes(); }, minNodes,
      maxNodes, "%.0f");
  svg.save(path);
}

int benchmarksStarted = 0;

void runSweep(benchmark::State& state, const std::string& example) {
  declareCounters(state);
  if (!registry().hasPlanner("mrrt")) {
    state.SkipWithError("the mrrt plugin is not loaded");
    return;
  }
  std::vector<Cell> cells = buildGrid(example);  // outside the timed region
  const int left = std::max(1, kBenchmarks - benchmarksStarted++);
  const double budget = std::max(0.0, (kTotalBudget - secondsSince(kStart)) / left);

  int seeds = 0;
  for (auto _ : state) {
    const Clock::time_point t0 = Clock::now();
    double roundSeconds = 0.0;
    for (int seed = 1; seed <= kMaxSeeds; ++seed) {
      // Past the minimum, start a round only if one more of the longest so far fits.
      if (seed > kMinSeeds && secondsSince(t0) + roundSeconds > budget) break;
      const Clock::time_point tr = Clock::now();
      for (Cell& c : cells) {
        auto planner = registry().createPlanner("mrrt");
        StopCondition stop;
        stop.timeLimit = kSolveTimeLimit;
        stop.maxIterations = kMaxIterations;
        planner->setup(c.problem, static_cast<std::uint64_t>(seed));
        const PlannerStatus status = planner->solve(stop);
        const PlannerStatistics& st = planner->statistics();
        ++c.seeds;
        if (status == PlannerStatus::Solved) ++c.solved;
        c.nodes += static_cast<double>(st.nodes);
        c.eDistri += st.eDistribution;
        c.eFoliation += st.eFoliation;
      }
      roundSeconds = std::max(roundSeconds, secondsSince(tr));
      seeds = seed;
    }
  }

  const Cell* best = &cells.front();
  double worst = 1.0, sum = 0.0, minNodes = 1e300;
  for (const Cell& c : cells) {
    // Best: highest success, then fewest nodes.
    if (c.success() > best->success() ||
        (c.success() == best->success() && c.meanNodes() < best->meanNodes()))
      best = &c;
    worst = std::min(worst, c.success());
    sum += c.success();
    minNodes = std::min(minNodes, c.meanNodes());
  }
  state.counters["cells"] = static_cast<double>(cells.size());
  state.counters["seeds_per_cell"] = seeds;
  state.counters["best_success"] = best->success();
  state.counters["best_p_nh_h"] = best->pNhH;
  state.counters["best_p_h_nh"] = best->pHNh;
  state.counters["worst_success"] = worst;
  state.counters["mean_success"] = sum / static_cast<double>(cells.size());
  state.counters["min_mean_nodes"] = minNodes;

  writeCsv(std::string(AFFORD_BENCH_OUT_DIR) + "/sweep_" + example + ".csv", cells);
  std::string svgName = example;
  std::replace(svgName.begin(), svgName.end(), '_', '-');
  writeSvg(std::string(AFFORD_SOURCE_DIR) + "/docs/images/sweep-" + svgName + ".svg", example,
           cells, seeds);
  printTable(example, cells);
}

void BM_SweepDrawer(benchmark::State& state) {
  runSweep(state, "drawer");
}
void BM_SweepPickPlace(benchmark::State& state) {
  runSweep(state, "pick-place");
}

// kBenchmarks above counts these.
BENCHMARK(BM_SweepDrawer)->Iterations(1)->UseRealTime()->Unit(benchmark::kSecond);
BENCHMARK(BM_SweepPickPlace)->Iterations(1)->UseRealTime()->Unit(benchmark::kSecond);

}  // namespace
}  // namespace afford

BENCHMARK_MAIN();
