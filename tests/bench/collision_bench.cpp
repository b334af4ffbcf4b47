// Configurations per second of checkCollision (pair filtering + static AABB tree + AABB tests
// before FCL) against a naive baseline (every geometry pair, plain fcl::collide, no filtering,
// no broad phase, no early exit), in one run, on two cells built in code:
//  - MeshArmCell: a UR5-like arm of 7 cylinder-mesh links (~1100 triangles each) on a table
//    with two boxes (target >= 50,000 configurations/s for the UR5 with its STL meshes);
//  - Kitchen: a mobile manipulator (planar base, torso, mesh arm, head) in a kitchen of 289
//    boxes and 8 cylinders (target >= 10,000/s for PR2 in the kitchen).
// Counters: naive_cfg_per_s, speedup (checker / naive), free (fraction of collision-free
// samples).
//
// The same measurement on the real models of ../shared/data (tests/collision/real_cells.hpp),
// skipped when they are absent, with the allowed-collision matrix a user would compute by
// sampling (computeAllowedCollisionMatrix, fixed seed) given to the checker:
//  - Ur5Cell: the UR5 with its STL collision meshes, hpp_tutorial's table and two free boxes
//    (target >= 50,000 configurations/s);
//  - Pr2Kitchen: the PR2 on a planar base in hpp_tutorial's kitchen (target >= 10,000/s).
// Counters: naive_cfg_per_s, speedup, free (fraction of collision-free samples), active_pairs
// (after the SRDF and the ACM), acm_allowed (pairs the sampled ACM disables).
#include <benchmark/benchmark.h>
#include <fcl/fcl.h>

#include <chrono>
#include <map>
#include <memory>
#include <random>
#include <string>

#include "../collision/collision_cells.hpp"
#include "../collision/real_cells.hpp"
#include "afford/collision/allowed_collision_sampling.hpp"
#include "afford/collision/collision.hpp"
#include "afford/model/configuration.hpp"
#include "afford/model/kinematics.hpp"
#include "test_support.hpp"

namespace {

using namespace afford;

std::vector<Vector> samples(const Model& model, int n) {
  std::mt19937_64 rng(1);
  std::vector<Vector> qs;
  for (int k = 0; k < n; ++k) qs.push_back(randomConfiguration(model, rng));
  return qs;
}

// The naive baseline: FCL geometry for every collision geometry, all pairs collided.
struct Naive {
  std::vector<std::shared_ptr<fcl::CollisionGeometryd>> geometries;
  explicit Naive(const Model& model) {
    for (const GeometryObject& o : model.collisionGeometries) {
      if (const auto* b = std::get_if<Box>(&o.shape)) {
        geometries.push_back(std::make_shared<fcl::Boxd>(b->size.x(), b->size.y(), b->size.z()));
      } else if (const auto* c = std::get_if<Cylinder>(&o.shape)) {
        geometries.push_back(std::make_shared<fcl::Cylinderd>(c->radius, c->length));
      } else if (const auto* s = std::get_if<Sphere>(&o.shape)) {
        geometries.push_back(std::make_shared<fcl::Sphered>(s->radius));
      } else {
        const Mesh& mesh = *std::get<MeshShape>(o.shape).mesh;
        auto bvh = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
        std::vector<fcl::Vector3d> v(mesh.vertices.begin(), mesh.vertices.end());
        std::vector<fcl::Triangle> t;
        for (const auto& tri : mesh.triangles) t.emplace_back(tri[0], tri[1], tri[2]);
        bvh->beginModel();
        bvh->addSubModel(v, t);
        bvh->endModel();
        geometries.push_back(bvh);
      }
      geometries.back()->computeLocalAABB();
    }
  }
  int check(const Model& model, Data& data, const Vector& q,
            std::vector<fcl::Transform3d>& tf) const {
    forwardKinematics(model, data, q);
    const std::size_t n = geometries.size();
    tf.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      const GeometryObject& o = model.collisionGeometries[i];
      const SE3 M = data.oMi[o.parentJoint] * o.placement;
      tf[i].linear() = M.R;
      tf[i].translation() = M.t;
    }
    int hits = 0;
    fcl::CollisionRequestd req;
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = i + 1; j < n; ++j) {
        fcl::CollisionResultd res;
        hits += fcl::collide(geometries[i].get(), tf[i], geometries[j].get(), tf[j], req, res) > 0;
      }
    return hits;
  }
};

// The naive baseline's rate and the checker's speedup over it, timed the same way on the
// first naiveSamples configurations. Measured once per benchmark (Google Benchmark calls a
// benchmark function several times while it picks the iteration count).
struct NaiveRatio {
  double naivePerSecond = 0.0, speedup = 0.0;
};
NaiveRatio naiveRatio(const std::string& key, const CollisionModel& cmodel,
                      const std::vector<Vector>& qs, int naiveSamples,
                      const CollisionRequest& req) {
  static std::map<std::string, NaiveRatio> cache;
  if (const auto it = cache.find(key); it != cache.end()) return it->second;
  const Model& model = cmodel.model();
  Data data(model);
  CollisionData cdata(cmodel);
  CollisionResult res;
  const Naive naive(model);
  std::vector<fcl::Transform3d> tf;
  const auto t0 = std::chrono::steady_clock::now();
  int sink = 0;
  for (int s = 0; s < naiveSamples; ++s) sink += naive.check(model, data, qs[s], tf);
  const double naiveSeconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  benchmark::DoNotOptimize(sink);
  const auto t1 = std::chrono::steady_clock::now();
  for (int rep = 0; rep < 20; ++rep)
    for (int s = 0; s < naiveSamples; ++s)
      benchmark::DoNotOptimize(checkCollision(cmodel, cdata, model, data, qs[s], req, res));
  const double checkerSeconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count() / 20;
  return cache[key] = {naiveSamples / naiveSeconds, naiveSeconds / checkerSeconds};
}

// The timed loop over qs (cycled); returns the fraction of colliding checks.
double timedLoop(benchmark::State& state, const CollisionModel& cmodel,
                 const std::vector<Vector>& qs, const CollisionRequest& req) {
  const Model& model = cmodel.model();
  Data data(model);
  CollisionData cdata(cmodel);
  CollisionResult res;
  std::size_t k = 0, colliding = 0, checks = 0;
  for (auto _ : state) {
    const bool c = checkCollision(cmodel, cdata, model, data, qs[k], req, res);
    benchmark::DoNotOptimize(c);
    colliding += c;
    ++checks;
    k = (k + 1) % qs.size();
  }
  state.SetItemsProcessed(static_cast<int64_t>(checks));
  return checks ? static_cast<double>(colliding) / static_cast<double>(checks) : 0.0;
}

struct StandIn {
  std::shared_ptr<const Model> model;
  std::shared_ptr<const CollisionModel> cmodel;
  std::vector<Vector> all, free;  ///< 1024 samples; the collision-free ones among 20,000
};

// Built once per process and cell.
const StandIn& standIn(bool kitchen) {
  static std::map<bool, std::unique_ptr<StandIn>> cache;
  auto& slot = cache[kitchen];
  if (slot) return *slot;
  slot = std::make_unique<StandIn>();
  StandIn& c = *slot;
  c.model = kitchen ? test::kitchenCell() : test::meshArmCell();
  c.cmodel = std::make_shared<const CollisionModel>(c.model);
  Data data(*c.model);
  CollisionData cdata(*c.cmodel);
  CollisionResult r;
  c.all = samples(*c.model, 20000);
  for (const Vector& q : c.all)
    if (!checkCollision(*c.cmodel, cdata, *c.model, data, q, CollisionRequest(), r))
      c.free.push_back(q);
  c.all.resize(1024);
  return c;
}

// freeOnly: only collision-free samples (the worst case: every active pair is tested).
void runChecker(benchmark::State& state, bool kitchen, int naiveSamples, bool collectAll,
                bool freeOnly = false) {
  const StandIn& cell = standIn(kitchen);
  const std::vector<Vector>& qs = freeOnly ? cell.free : cell.all;
  if (qs.size() < static_cast<std::size_t>(naiveSamples)) {
    state.SkipWithError("too few collision-free samples");
    return;
  }
  CollisionRequest req;
  req.stopAtFirstCollision = !collectAll;
  req.validateConfiguration = true;
  const double colliding = timedLoop(state, *cell.cmodel, qs, req);
  const NaiveRatio ratio =
      naiveRatio(std::string(kitchen ? "kitchen" : "arm") + (collectAll ? "/all" : "/first") +
                     (freeOnly ? "/free" : ""),
                 *cell.cmodel, qs, naiveSamples, req);
  state.counters["geometries"] = cell.cmodel->numGeometries();
  state.counters["active_pairs"] = static_cast<double>(cell.cmodel->activePairs().size());
  // The same counter names as the real-model benchmarks: the CSV reporter needs one header.
  state.counters["acm_allowed"] = 0;
  state.counters["free"] = 1.0 - colliding;
  state.counters["naive_cfg_per_s"] = ratio.naivePerSecond;
  state.counters["speedup"] = ratio.speedup;
}

void BM_MeshArmCell_FirstCollision(benchmark::State& state) {
  runChecker(state, false, 200, false);
}
void BM_MeshArmCell_AllCollisions(benchmark::State& state) {
  runChecker(state, false, 200, true);
}
void BM_MeshArmCell_FreeOnly(benchmark::State& state) {
  runChecker(state, false, 200, false, true);
}
void BM_Kitchen_FreeOnly(benchmark::State& state) {
  runChecker(state, true, 20, false, true);
}
void BM_Kitchen_FirstCollision(benchmark::State& state) {
  runChecker(state, true, 20, false);
}
void BM_Kitchen_AllCollisions(benchmark::State& state) {
  runChecker(state, true, 20, true);
}

void BM_MeshArmCell_Distance(benchmark::State& state) {
  const auto model = test::meshArmCell();
  const CollisionModel cmodel(model);
  Data data(*model);
  CollisionData cdata(cmodel);
  const std::vector<Vector> qs = samples(*model, 256);
  DistanceRequest req;
  DistanceResult res;
  std::size_t k = 0;
  for (auto _ : state) {
    computeDistance(cmodel, cdata, *model, data, qs[k], req, res);
    benchmark::DoNotOptimize(res.minClearance);
    k = (k + 1) % qs.size();
  }
  state.SetItemsProcessed(state.iterations());
}

void BM_MeshArmCell_Acm1000(benchmark::State& state) {
  const auto model = test::meshArmCell();
  const CollisionModel cmodel(model);
  AcmOptions o;
  o.samples = 1000;
  for (auto _ : state) {
    const auto acm = computeAllowedCollisionMatrix(*model, cmodel, o);
    // A label, not counters: every run of one executable must share the CSV header.
    state.SetLabel("never=" + std::to_string(acm.count(AcmVerdict::NeverColliding)) +
                   " always=" + std::to_string(acm.count(AcmVerdict::AlwaysColliding)) +
                   " default=" + std::to_string(acm.count(AcmVerdict::Default)));
  }
}

// ---- Real models ------------------------------------------------------------------------

struct RealCell {
  std::shared_ptr<const Model> model;
  std::shared_ptr<const CollisionModel> filtered;  ///< SRDF + sampled ACM
  std::size_t allowed = 0;                         ///< ACM entries that disable a pair
  std::vector<Vector> all, free;                   ///< random samples; the free ones
};

// Builds the cell once per process: sampled ACM, then 1024 random samples (seed 1) and the
// collision-free ones among 20,000.
const RealCell* realCell(const char* which) {
  static std::map<std::string, std::unique_ptr<RealCell>> cache;
  auto& slot = cache[which];
  if (slot) return slot.get();
  const auto dir = test::sharedDataDir();
  if (!dir) return nullptr;
  slot = std::make_unique<RealCell>();
  RealCell& c = *slot;
  const bool ur5 = std::string(which) == "ur5";
  c.model = ur5 ? test::ur5TableCell(*dir) : test::pr2Kitchen(*dir);
  const CollisionModel plain(c.model);
  AcmOptions ao;
  ao.samples = ur5 ? 5000 : 2000;
  ao.seed = 5;
  CollisionOptions options;
  options.acm = computeAllowedCollisionMatrix(*c.model, plain, ao);
  c.allowed = options.acm->size() - options.acm->count(AcmVerdict::Default);
  c.filtered = std::make_shared<const CollisionModel>(c.model, options);
  Data data(*c.model);
  CollisionData cdata(*c.filtered);
  CollisionResult r;
  c.all = samples(*c.model, 20000);
  for (const Vector& q : c.all)
    if (!checkCollision(*c.filtered, cdata, *c.model, data, q, CollisionRequest(), r))
      c.free.push_back(q);
  c.all.resize(1024);
  return &c;
}

void runReal(benchmark::State& state, const char* which, int naiveSamples, bool collectAll,
             bool freeOnly) {
  const RealCell* cell = realCell(which);
  if (!cell) {
    state.SkipWithError("third-party models absent: ../shared/data not found");
    return;
  }
  const CollisionModel& cmodel = *cell->filtered;
  const std::vector<Vector>& qs = freeOnly ? cell->free : cell->all;
  if (qs.size() < static_cast<std::size_t>(naiveSamples)) {
    state.SkipWithError("too few collision-free samples");
    return;
  }
  CollisionRequest req;
  req.stopAtFirstCollision = !collectAll;
  const double colliding = timedLoop(state, cmodel, qs, req);
  const NaiveRatio ratio =
      naiveRatio(std::string(which) + (collectAll ? "/all" : "/first") + (freeOnly ? "/free" : ""),
                 cmodel, qs, naiveSamples, req);
  state.counters["geometries"] = cmodel.numGeometries();
  state.counters["active_pairs"] = static_cast<double>(cmodel.activePairs().size());
  state.counters["acm_allowed"] = static_cast<double>(cell->allowed);
  state.counters["free"] = 1.0 - colliding;
  state.counters["naive_cfg_per_s"] = ratio.naivePerSecond;
  state.counters["speedup"] = ratio.speedup;
}

void BM_Ur5Cell_FirstCollision(benchmark::State& state) {
  runReal(state, "ur5", 200, false, false);
}
void BM_Ur5Cell_AllCollisions(benchmark::State& state) {
  runReal(state, "ur5", 200, true, false);
}
void BM_Ur5Cell_FreeOnly(benchmark::State& state) {
  runReal(state, "ur5", 200, false, true);
}
void BM_Pr2Kitchen_FirstCollision(benchmark::State& state) {
  runReal(state, "pr2", 20, false, false);
}
void BM_Pr2Kitchen_AllCollisions(benchmark::State& state) {
  runReal(state, "pr2", 20, true, false);
}
void BM_Pr2Kitchen_FreeOnly(benchmark::State& state) {
  runReal(state, "pr2", 20, false, true);
}

BENCHMARK(BM_MeshArmCell_FirstCollision)->MinTime(0.5);
BENCHMARK(BM_MeshArmCell_AllCollisions)->MinTime(0.5);
BENCHMARK(BM_MeshArmCell_FreeOnly)->MinTime(0.5);
BENCHMARK(BM_Kitchen_FirstCollision)->MinTime(0.5);
BENCHMARK(BM_Kitchen_FreeOnly)->MinTime(0.5);
BENCHMARK(BM_Kitchen_AllCollisions)->MinTime(0.5);
BENCHMARK(BM_MeshArmCell_Distance)->MinTime(0.5);
BENCHMARK(BM_MeshArmCell_Acm1000)->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Ur5Cell_FirstCollision)->MinTime(0.5);
BENCHMARK(BM_Ur5Cell_AllCollisions)->MinTime(0.5);
BENCHMARK(BM_Ur5Cell_FreeOnly)->MinTime(0.5);
BENCHMARK(BM_Pr2Kitchen_FirstCollision)->MinTime(0.5);
BENCHMARK(BM_Pr2Kitchen_AllCollisions)->MinTime(0.5);
BENCHMARK(BM_Pr2Kitchen_FreeOnly)->MinTime(0.5);

}  // namespace

BENCHMARK_MAIN();
