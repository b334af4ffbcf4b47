// Continuous path validation (validatePath) on straight paths between random free
// configurations, with and without the convex-hull bound in front of the exact mesh distance
// (PathValidationRequest::hullBounds), for the progressive and dichotomy methods:
//  - MeshArm: the arm of 7 cylinder-mesh links (~1100 triangles each) over a table with two
//    boxes, built in code (tests/collision/collision_cells.hpp);
//  - Ur5Cell and Pr2Kitchen: the real models of ../shared/data (tests/collision/real_cells.hpp)
//    with their SRDF and a sampled allowed-collision matrix; skipped when they are absent.
// Arguments: method (0 progressive, 1 dichotomy), hull bounds (0 off, 1 on). Counters per path:
// valid (fraction), configurations, exact (FCL distance queries), hull (hull distances),
// hull_used (hull distances that stood in for the exact one). The verdicts with and without
// the bound must agree: the benchmark stops with an error when they do not.
#include <benchmark/benchmark.h>

#include <map>
#include <memory>
#include <random>
#include <string>

#include "../collision/collision_cells.hpp"
#include "../collision/real_cells.hpp"
#include "afford/collision/allowed_collision_sampling.hpp"
#include "afford/model/configuration.hpp"
#include "afford/planning/validation.hpp"
#include "test_support.hpp"

namespace {

using namespace afford;

struct PathCell {
  std::shared_ptr<const Model> model;
  std::shared_ptr<const ValidationModel> validation;
  std::vector<std::pair<Vector, Vector>> paths;  // free start, any end
  std::vector<char> verdicts;                    // without the hull bound, progressive
};

std::unique_ptr<PathCell> makeCell(std::shared_ptr<const Model> model, CollisionOptions options,
                                   int paths) {
  auto c = std::make_unique<PathCell>();
  c->model = std::move(model);
  c->validation = std::make_shared<const ValidationModel>(
      std::make_shared<const CollisionModel>(c->model, options));
  ValidationData data(*c->validation);
  std::mt19937_64 rng(7);
  ConfigurationValidationResult r;
  while (static_cast<int>(c->paths.size()) < paths) {
    const Vector a = randomConfiguration(*c->model, rng);
    if (!validateConfiguration(*c->validation, data, a, r)) continue;
    // Ends at most a quarter of the way to a uniform sample: a planner's extension step.
    c->paths.emplace_back(a, interpolate(*c->model, a, randomConfiguration(*c->model, rng), 0.25));
  }
  PathValidationRequest req;
  req.hullBounds = false;
  PathValidationResult res;
  for (const auto& [a, b] : c->paths)
    c->verdicts.push_back(
        validatePath(*c->validation, data, *StraightPath::create(c->model, a, b), req, res));
  return c;
}

const PathCell* cell(const std::string& which) {
  static std::map<std::string, std::unique_ptr<PathCell>> cells;
  auto it = cells.find(which);
  if (it != cells.end()) return it->second.get();
  std::unique_ptr<PathCell> made;
  if (which == "mesh_arm") {
    made = makeCell(test::meshArmCell(), CollisionOptions(), 50);
  } else if (const auto dir = test::sharedDataDir()) {
    const auto model = which == "ur5" ? test::ur5TableCell(*dir) : test::pr2Kitchen(*dir);
    const CollisionModel plain(model);
    AcmOptions sampling;
    sampling.samples = 2000;
    sampling.seed = 5;
    CollisionOptions options;
    options.acm = computeAllowedCollisionMatrix(*model, plain, sampling);
    made = makeCell(model, options, which == "ur5" ? 50 : 30);
  }
  return (cells[which] = std::move(made)).get();
}

void run(benchmark::State& state, const std::string& which) {
  const PathCell* c = cell(which);
  if (!c) {
    state.SkipWithError("third-party models absent: ../shared/data not found");
    return;
  }
  PathValidationRequest req;
  req.method = state.range(0) == 0 ? ValidationMethod::Progressive : ValidationMethod::Dichotomy;
  req.hullBounds = state.range(1) != 0;
  ValidationData data(*c->validation);
  PathValidationResult res;
  double configurations = 0, exact = 0, hull = 0, used = 0, valid = 0, paths = 0;
  for (auto _ : state) {
    for (std::size_t k = 0; k < c->paths.size(); ++k) {
      const auto& [a, b] = c->paths[k];
      const bool ok =
          validatePath(*c->validation, data, *StraightPath::create(c->model, a, b), req, res);
      if (ok != static_cast<bool>(c->verdicts[k])) {
        state.SkipWithError("the verdict differs from the exact validation's");
        return;
      }
      configurations += res.configurations;
      exact += res.distanceQueries;
      hull += res.hullQueries;
      used += res.hullUsed;
      valid += ok;
      ++paths;
    }
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(paths));
  state.counters["valid"] = valid / paths;
  state.counters["configurations"] = configurations / paths;
  state.counters["exact"] = exact / paths;
  state.counters["hull"] = hull / paths;
  state.counters["hull_used"] = used / paths;
  state.counters["us_per_path"] =
      benchmark::Counter(paths * 1e-6, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

void BM_MeshArm(benchmark::State& state) {
  run(state, "mesh_arm");
}
void BM_Ur5Cell(benchmark::State& state) {
  run(state, "ur5");
}
void BM_Pr2Kitchen(benchmark::State& state) {
  run(state, "pr2");
}

#define AFFORD_VALIDATION_ARGS ArgsProduct({{0, 1}, {0, 1}})->ArgNames({"dichotomy", "hull"})
BENCHMARK(BM_MeshArm)->AFFORD_VALIDATION_ARGS->MinTime(0.5)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Ur5Cell)->AFFORD_VALIDATION_ARGS->MinTime(0.5)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Pr2Kitchen)->AFFORD_VALIDATION_ARGS->MinTime(0.5)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
