// Configurations per second of checkCollision (pair filtering + static AABB tree + AABB tests
// before FCL) against a naive baseline (every geometry pair, plain fcl::collide, no filtering,
// no broad phase, no early exit), in one run, on two cells built in code:
//  - MeshArmCell: a UR5-like arm of 7 cylinder-mesh links (~1100 triangles each) on a table
//    with two boxes (target >= 50,000 configurations/s for the UR5 with its STL meshes);
//  - Kitchen: a mobile manipulator (planar base, torso, mesh arm, head) in a kitchen of 289
//    boxes and 8 cylinders (target >= 10,000/s for PR2 in the kitchen).
// Counters: naive_cfg_per_s, speedup (checker / naive), colliding (fraction of samples).
#include <benchmark/benchmark.h>
#include <fcl/fcl.h>

#include <chrono>
#include <random>

#include "../collision/collision_cells.hpp"
#include "afford/collision/collision.hpp"
#include "afford/model/configuration.hpp"
#include "afford/model/kinematics.hpp"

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

// freeOnly: only collision-free samples (the worst case: every active pair is tested).
void runChecker(benchmark::State& state, std::shared_ptr<const Model> model, int naiveSamples,
                bool collectAll, bool freeOnly = false) {
  const auto cmodel = std::make_shared<const CollisionModel>(model);
  Data data(*model);
  CollisionData cdata(*cmodel);
  std::vector<Vector> qs = samples(*model, freeOnly ? 20000 : 1024);
  if (freeOnly) {
    std::vector<Vector> free;
    CollisionResult r;
    for (const Vector& q : qs)
      if (!checkCollision(*cmodel, cdata, *model, data, q, CollisionRequest(), r))
        free.push_back(q);
    if (free.size() < static_cast<std::size_t>(naiveSamples)) {
      state.SkipWithError("too few collision-free samples");
      return;
    }
    qs = free;
  }
  CollisionRequest req;
  req.stopAtFirstCollision = !collectAll;
  req.validateConfiguration = true;
  CollisionResult res;
  std::size_t k = 0, colliding = 0, checks = 0;
  for (auto _ : state) {
    const bool c = checkCollision(*cmodel, cdata, *model, data, qs[k], req, res);
    benchmark::DoNotOptimize(c);
    colliding += c;
    ++checks;
    k = (k + 1) % qs.size();
  }
  state.SetItemsProcessed(static_cast<int64_t>(checks));
  const Naive naive(*model);
  std::vector<fcl::Transform3d> tf;
  const auto t0 = std::chrono::steady_clock::now();
  int sink = 0;
  for (int s = 0; s < naiveSamples; ++s) sink += naive.check(*model, data, qs[s], tf);
  const double naiveSeconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  benchmark::DoNotOptimize(sink);
  // The checker's rate over the same naiveSamples configurations, timed the same way.
  const auto t1 = std::chrono::steady_clock::now();
  for (int rep = 0; rep < 20; ++rep)
    for (int s = 0; s < naiveSamples; ++s)
      benchmark::DoNotOptimize(checkCollision(*cmodel, cdata, *model, data, qs[s], req, res));
  const double checkerSeconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count() / 20;
  state.counters["geometries"] = cmodel->numGeometries();
  state.counters["active_pairs"] = static_cast<double>(cmodel->activePairs().size());
  state.counters["colliding"] = static_cast<double>(colliding) / static_cast<double>(checks);
  state.counters["naive_cfg_per_s"] = naiveSamples / naiveSeconds;
  state.counters["speedup"] = naiveSeconds / checkerSeconds;
}

void BM_MeshArmCell_FirstCollision(benchmark::State& state) {
  runChecker(state, test::meshArmCell(), 200, false);
}
void BM_MeshArmCell_AllCollisions(benchmark::State& state) {
  runChecker(state, test::meshArmCell(), 200, true);
}
void BM_MeshArmCell_FreeOnly(benchmark::State& state) {
  runChecker(state, test::meshArmCell(), 200, false, true);
}
void BM_Kitchen_FreeOnly(benchmark::State& state) {
  runChecker(state, test::kitchenCell(), 20, false, true);
}
void BM_Kitchen_FirstCollision(benchmark::State& state) {
  runChecker(state, test::kitchenCell(), 20, false);
}
void BM_Kitchen_AllCollisions(benchmark::State& state) {
  runChecker(state, test::kitchenCell(), 20, true);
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
    state.counters["never"] = static_cast<double>(acm.count(AcmVerdict::NeverColliding));
    state.counters["always"] = static_cast<double>(acm.count(AcmVerdict::AlwaysColliding));
    state.counters["default"] = static_cast<double>(acm.count(AcmVerdict::Default));
  }
}

BENCHMARK(BM_MeshArmCell_FirstCollision)->MinTime(1.0);
BENCHMARK(BM_MeshArmCell_AllCollisions)->MinTime(1.0);
BENCHMARK(BM_MeshArmCell_FreeOnly)->MinTime(1.0);
BENCHMARK(BM_Kitchen_FirstCollision)->MinTime(1.0);
BENCHMARK(BM_Kitchen_FreeOnly)->MinTime(1.0);
BENCHMARK(BM_Kitchen_AllCollisions)->MinTime(1.0);
BENCHMARK(BM_MeshArmCell_Distance)->MinTime(0.5);
BENCHMARK(BM_MeshArmCell_Acm1000)->Iterations(1)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
