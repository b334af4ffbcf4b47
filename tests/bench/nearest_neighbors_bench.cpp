// Nearest-neighbour queries (core/include/afford/planning/nearest_neighbors.hpp): the GNAT
// against the linear scan at 10^3, 10^4 and 10^5 stored configurations of the built-in `stack`
// cell (a UR5-like arm, gripper and four free cubes: R^n and four SE(3) joints, nq = 34), the
// points clustered as in a planner's tree (short random walks from random seeds). Measured:
// building the index by insertion (per point), the nearest point, the 10 nearest, and the
// nearest under a filter keeping one point in ten (mrrt's leaf- and level-restricted queries).
// `cmake --build build --target bench` writes build/bench/nearest_neighbors_bench.csv.
#include <benchmark/benchmark.h>

#include <map>
#include <random>

#include "afford/cell/cell.hpp"
#include "afford/cell/examples.hpp"
#include "afford/io/import.hpp"
#include "afford/model/configuration.hpp"
#include "afford/planning/nearest_neighbors.hpp"

namespace afford {
namespace {

const std::shared_ptr<const ConfigurationMetric>& stackMetric() {
  static const auto metric = [] {
    const Cell cell = buildCell(exampleCell("stack"), ImportOptions());
    return std::make_shared<const ConfigurationMetric>(cell.model);
  }();
  return metric;
}

/// n configurations from walks of 50 steps of up to 0.15 of the way towards random samples.
const std::vector<Vector>& treeConfigurations(int n) {
  static std::map<int, std::vector<Vector>> cache;
  auto& out = cache[n];
  if (!out.empty()) return out;
  const Model& model = stackMetric()->model();
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> step(0.0, 0.15);
  while (static_cast<int>(out.size()) < n) {
    Vector q = randomConfiguration(model, rng);
    for (int k = 0; k < 50 && static_cast<int>(out.size()) < n; ++k) {
      out.push_back(q);
      q = interpolate(model, q, randomConfiguration(model, rng), step(rng));
    }
  }
  return out;
}

const std::vector<Vector>& queries() {
  static const std::vector<Vector> out = [] {
    std::mt19937_64 rng(7);
    std::vector<Vector> qs;
    for (int k = 0; k < 256; ++k) qs.push_back(randomConfiguration(stackMetric()->model(), rng));
    return qs;
  }();
  return out;
}

template <class Index>
std::unique_ptr<NearestNeighbors> filled(int n) {
  auto index = std::make_unique<Index>(stackMetric());
  const auto& qs = treeConfigurations(n);
  for (int id = 0; id < n; ++id) index->add(id, qs[id]);
  return index;
}

template <class Index>
const NearestNeighbors& cachedIndex(int n) {
  static std::map<int, std::unique_ptr<NearestNeighbors>> cache;
  auto& index = cache[n];
  if (!index) index = filled<Index>(n);
  return *index;
}

template <class Index>
void insertBench(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  treeConfigurations(n);
  for (auto _ : state) benchmark::DoNotOptimize(filled<Index>(n)->size());
  state.counters["points"] = n;
  state.counters["us_per_insert"] = benchmark::Counter(
      static_cast<double>(n) * 1e-6,
      benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

template <class Index>
void nearestBench(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const std::size_t k = static_cast<std::size_t>(state.range(1));
  const bool filtered = state.range(2) != 0;
  const NearestNeighbors& index = cachedIndex<Index>(n);
  const NeighborFilter keep = [](int id) { return id % 10 == 3; };
  std::size_t i = 0;
  for (auto _ : state) {
    const Vector& q = queries()[i++ & 255];
    if (k == 1)
      benchmark::DoNotOptimize(index.nearest(q, filtered ? keep : NeighborFilter()).id);
    else
      benchmark::DoNotOptimize(index.nearestK(q, k, filtered ? keep : NeighborFilter()).size());
  }
  state.counters["points"] = n;
  state.counters["k"] = static_cast<double>(k);
  state.counters["filtered"] = filtered;
}

void sizes(benchmark::internal::Benchmark* b) {
  for (int n : {1000, 10000, 100000}) b->Arg(n);
}
void queriesArgs(benchmark::internal::Benchmark* b) {
  for (int n : {1000, 10000, 100000})
    for (const auto& [k, filtered] : {std::pair{1, 0}, std::pair{10, 0}, std::pair{1, 1}})
      b->Args({n, k, filtered});
}

BENCHMARK(insertBench<GnatNearestNeighbors>)
    ->Name("insert/gnat")
    ->Apply(sizes)
    ->Unit(benchmark::kMillisecond);
BENCHMARK(insertBench<LinearNearestNeighbors>)
    ->Name("insert/linear")
    ->Apply(sizes)
    ->Unit(benchmark::kMillisecond);
BENCHMARK(nearestBench<GnatNearestNeighbors>)
    ->Name("query/gnat")
    ->Apply(queriesArgs)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK(nearestBench<LinearNearestNeighbors>)
    ->Name("query/linear")
    ->Apply(queriesArgs)
    ->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace afford

BENCHMARK_MAIN();
