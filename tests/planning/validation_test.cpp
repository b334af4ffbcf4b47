#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "../collision/collision_cells.hpp"
#include "afford/collision/pair_distance.hpp"
#include "afford/constraints/constraint.hpp"
#include "afford/planning/validation.hpp"
#include "test_support.hpp"
#include "ur5_model.hpp"

namespace afford {
namespace {

// A 1 cm cube on a prismatic x joint (x ∈ [-1, 2]), and a 1 mm plate (normal x) at plateX.
std::shared_ptr<const Model> sliderCell(double plateX, double baseY = 0.0) {
  RobotDescription r;
  r.name = "slider";
  LinkDescription base;
  base.name = "base";
  r.links.push_back(base);
  r.links.push_back(test::boxLink("cube", Vector3(0.01, 0.01, 0.01)));
  JointDescription j;
  j.name = "x";
  j.type = JointType::Prismatic;
  j.parentLink = "base";
  j.childLink = "cube";
  j.axis = Vector3::UnitX();
  j.limits.lower = {-1.0};
  j.limits.upper = {2.0};
  r.joints.push_back(j);
  ModelBuilder b;
  PartOptions robot;
  robot.basePose = SE3::translation(Vector3(0, baseY, 0));
  b.add("slider", r, nullptr, robot);
  PartOptions env;
  env.kind = PartKind::Environment;
  b.add("wall",
        test::environment("wall", {test::geometry("plate", Box{Vector3(0.001, 1.0, 1.0)},
                                                  SE3::translation(Vector3(plateX, 0, 0)))}),
        nullptr, env);
  return b.build();
}

// A free-flying 1 cm cube (object) and the same plate.
std::shared_ptr<const Model> flyingCubeCell(double plateX) {
  RobotDescription cube;
  cube.name = "cube";
  cube.links.push_back(test::boxLink("base_link", Vector3(0.01, 0.01, 0.01)));
  ModelBuilder b;
  PartOptions object;
  object.kind = PartKind::Object;
  object.rootJoint = JointType::Floating;
  object.rootLower = Vector3(-2, -2, -2);
  object.rootUpper = Vector3(2, 2, 2);
  b.add("cube", cube, nullptr, object);
  PartOptions env;
  env.kind = PartKind::Environment;
  b.add("wall",
        test::environment("wall", {test::geometry("plate", Box{Vector3(0.001, 1.0, 1.0)},
                                                  SE3::translation(Vector3(plateX, 0, 0)))}),
        nullptr, env);
  return b.build();
}

struct Cell {
  explicit Cell(std::shared_ptr<const Model> m, CollisionOptions o = CollisionOptions())
      : model(std::move(m)),
        validation(std::make_shared<const CollisionModel>(model, o)),
        data(validation) {}
  std::shared_ptr<const Model> model;
  ValidationModel validation;
  ValidationData data;

  bool collides(const Vector& q) {
    ConfigurationValidationResult r;
    return !validateConfiguration(validation, data, q, r) && r.status == Validity::Collision;
  }
  // Every sample of [t0, t1] at spacing `step` is collision-free.
  bool freeAtResolution(const Path& p, double t0, double t1, double step) {
    Vector q;
    for (double t = t0; t <= t1; t += step) {
      if (!p.eval(t, q, &data.workspace)) return false;
      if (collides(q)) return false;
    }
    return true;
  }
};

Vector sliderQ(double x) {
  return (Vector(1) << x).finished();
}

TEST(PathValidation, ContinuousValidationCatchesAThinPlateThatADiscretizedCheckMisses) {
  // Samples at x = 0.50 (cube over [0.495, 0.505]) and 0.55 ([0.545, 0.555]) straddle the plate
  // over [0.5240, 0.5250].
  Cell cell(sliderCell(0.5245));
  const auto path = StraightPath::create(cell.model, sliderQ(0.0), sliderQ(1.0));
  PathValidationRequest req;
  PathValidationResult res;
  req.method = ValidationMethod::Discretized;
  req.step = 0.05;
  EXPECT_TRUE(validatePath(cell.validation, cell.data, *path, req, res));  // missed
  EXPECT_EQ(res.collisionChecks, 21u);

  for (ValidationMethod m : {ValidationMethod::Progressive, ValidationMethod::Dichotomy}) {
    SCOPED_TRACE(toString(m));
    req.method = m;
    ASSERT_FALSE(validatePath(cell.validation, cell.data, *path, req, res));
    EXPECT_EQ(res.status, Validity::Collision);
    EXPECT_EQ(res.pair.geometryName1, "slider/cube/collision_0");
    EXPECT_EQ(res.pair.geometryName2, "wall/base/collision_0");
    EXPECT_EQ(res.pair.bodyName1, "slider/cube");
    EXPECT_LE(res.pair.clearance, req.tolerance);
    // The cube's face reaches the plate at x = 0.524 - 0.005.
    EXPECT_NEAR(res.validLength, 0.519, 1.1 * req.tolerance);
    EXPECT_LE(res.validLength, 0.519);
    ASSERT_TRUE(res.validPart);
    EXPECT_NEAR(res.validPart->length(), res.validLength, 1e-12);
    // The prefix is free at a fine resolution, and the next millimetre collides.
    EXPECT_TRUE(cell.freeAtResolution(*path, 0.0, res.validLength, 2e-4));
    EXPECT_FALSE(cell.collides(sliderQ(res.validLength)));
    EXPECT_TRUE(cell.collides(sliderQ(res.validLength + 1e-3)));
    EXPECT_GT(res.distanceQueries, 0u);
  }
}

TEST(PathValidation, FreePathsAreCertifiedOverTheirWholeLength) {
  Cell beside(sliderCell(0.5245, 0.8));  // the cube passes beside the plate
  const auto path = StraightPath::create(beside.model, sliderQ(-0.5), sliderQ(1.5));
  PathValidationRequest req;
  PathValidationResult res;
  for (ValidationMethod m : {ValidationMethod::Progressive, ValidationMethod::Dichotomy,
                             ValidationMethod::Discretized}) {
    req.method = m;
    EXPECT_TRUE(validatePath(beside.validation, beside.data, *path, req, res)) << toString(m);
    EXPECT_EQ(res.validLength, path->length());
    ASSERT_TRUE(res.validPart);
    EXPECT_NEAR(res.validPart->length(), path->length(), 1e-12);
  }
  // Far from everything, the AABBs certify the pair without any narrow phase.
  req.method = ValidationMethod::Progressive;
  Cell far(sliderCell(0.5245, 3.0));
  EXPECT_TRUE(validatePath(far.validation, far.data,
                           *StraightPath::create(far.model, sliderQ(-0.5), sliderQ(1.5)), req,
                           res));
  EXPECT_EQ(res.distanceQueries, 0u);
  EXPECT_EQ(res.aabbCertified, 1u);
  // Stopping just before the plate: certified.
  Cell front(sliderCell(0.5245));
  const auto shortPath = StraightPath::create(front.model, sliderQ(0.0), sliderQ(0.51));
  EXPECT_TRUE(validatePath(front.validation, front.data, *shortPath, req, res));
}

TEST(PathValidation, FreeFlyingObjectThroughAThinPlate) {
  // Screw motion of a cube: translation by 1 m along x with a rotation about z.
  Vector q0 = Vector::Zero(7), q1 = Vector::Zero(7);
  q0[6] = 1.0;
  q1 << 1.0, 0.02, 0.0, 0.0, 0.0, std::sin(0.15), std::cos(0.15);
  PathValidationRequest req;
  req.method = ValidationMethod::Discretized;
  req.step = 0.05;
  // Put the plate half way between two discretized samples near x = 0.5.
  const auto probe = flyingCubeCell(10.0);
  const auto probePath = StraightPath::create(probe, q0, q1);
  Vector q;
  double plateX = 0.0;
  for (double t = 0.0; t < probePath->length(); t += req.step) {
    probePath->eval(t, q);
    Vector qn;
    probePath->eval(t + req.step, qn);
    if (qn[0] > 0.5) {
      plateX = 0.5 * (q[0] + qn[0]);
      ASSERT_GT(qn[0] - q[0], 0.03);  // more than the cube's extent plus the plate
      break;
    }
  }
  Cell cell(flyingCubeCell(plateX));
  const auto path = StraightPath::create(cell.model, q0, q1);
  PathValidationResult res;
  EXPECT_TRUE(validatePath(cell.validation, cell.data, *path, req, res));  // missed
  req.method = ValidationMethod::Progressive;
  ASSERT_FALSE(validatePath(cell.validation, cell.data, *path, req, res));
  EXPECT_EQ(res.pair.geometryName1, "cube/base_link/collision_0");
  EXPECT_EQ(res.pair.geometryName2, "wall/base/collision_0");
  EXPECT_TRUE(cell.freeAtResolution(*path, 0.0, res.validLength, 2e-4));
  path->eval(res.validLength + 2e-3, q);
  EXPECT_TRUE(cell.collides(q));
}

TEST(PathValidation, MarginsCountAsCollision) {
  CollisionOptions o;
  o.margins.robotEnvironment = 0.01;
  Cell cell(sliderCell(0.5245), o);
  const auto path = StraightPath::create(cell.model, sliderQ(0.0), sliderQ(1.0));
  PathValidationRequest req;
  PathValidationResult res;
  ASSERT_FALSE(validatePath(cell.validation, cell.data, *path, req, res));
  // The face is 1 cm before the plate at x = 0.509; the relative distance error (1 % of 1 cm)
  // makes the prefix end up to 0.1 mm earlier.
  EXPECT_LE(res.validLength, 0.509);
  EXPECT_GT(res.validLength, 0.509 - 0.01 * 0.01 - 1.1 * req.tolerance);
}

// A pair's own margin (the most specific statement naming it) is what the certified validation
// keeps the pair away by: the cube's face is at x + 0.005, the plate's at 0.524.
TEST(PathValidation, APairMarginOverrideIsTheClearanceTheValidatorKeeps) {
  const auto model = sliderCell(0.5245);
  const auto pathTo = [&](double x) {
    return StraightPath::create(model, sliderQ(0.0), sliderQ(x));
  };
  const auto valid = [&](const CollisionOptions& o, double x, PathValidationResult& res) {
    Cell cell(model, o);
    return validatePath(cell.validation, cell.data, *pathTo(x), PathValidationRequest(), res);
  };
  PathValidationResult res;
  CollisionOptions none;
  EXPECT_TRUE(valid(none, 0.512, res));  // 7 mm from the plate at the end
  CollisionOptions pair;
  pair.marginOverrides = {{"slider/cube", "wall", 0.01}};
  EXPECT_TRUE(valid(pair, 0.505, res));  // 14 mm at the end: outside the 1 cm margin
  ASSERT_FALSE(valid(pair, 0.512, res));
  EXPECT_EQ(res.status, Validity::Collision);
  EXPECT_LE(res.validLength, 0.509);
  EXPECT_GT(res.validLength, 0.509 - 0.01 * 0.01 - 1.1 * PathValidationRequest().tolerance);
  // A less specific statement with a larger margin loses to the link pair's zero margin.
  CollisionOptions specific;
  specific.marginOverrides = {{"slider", "", 0.02}, {"slider/cube", "wall/base", 0.0}};
  EXPECT_TRUE(valid(specific, 0.512, res));
  specific.marginOverrides.pop_back();
  EXPECT_FALSE(valid(specific, 0.505, res));  // 14 mm < 2 cm
}

// Points of a geometry in its own frame whose motion bounds the geometry's: box corners,
// cylinder rims, sphere poles, mesh vertices.
std::vector<Vector3> samplePoints(const GeometryObject& g) {
  std::vector<Vector3> pts;
  if (const auto* b = std::get_if<Box>(&g.shape)) {
    for (int k = 0; k < 8; ++k)
      pts.emplace_back((k & 1 ? 0.5 : -0.5) * b->size.x(), (k & 2 ? 0.5 : -0.5) * b->size.y(),
                       (k & 4 ? 0.5 : -0.5) * b->size.z());
  } else if (const auto* c = std::get_if<Cylinder>(&g.shape)) {
    for (int k = 0; k < 16; ++k)
      for (double z : {-0.5 * c->length, 0.5 * c->length})
        pts.emplace_back(c->radius * std::cos(k * M_PI / 8), c->radius * std::sin(k * M_PI / 8), z);
  } else if (const auto* s = std::get_if<Sphere>(&g.shape)) {
    pts.emplace_back(Vector3::Zero());
    for (int k = 0; k < 3; ++k) {
      pts.push_back(s->radius * Vector3::Unit(k));
      pts.push_back(-s->radius * Vector3::Unit(k));
    }
  } else if (const auto* m = std::get_if<MeshShape>(&g.shape)) {
    const auto& v = m->mesh->vertices;
    for (std::size_t k = 0; k < v.size(); k += std::max<std::size_t>(1, v.size() / 64))
      pts.push_back(v[k]);
  }
  return pts;
}

void expectTrueVelocityBound(const std::shared_ptr<const Model>& model, std::uint64_t seed) {
  const BodyVelocityBounds bounds(model);
  Data data(*model);
  std::mt19937_64 rng(seed);
  const int n = 200;
  double worst = 0.0;  // largest measured / bound ratio
  for (int path = 0; path < 10; ++path) {
    const Vector qa = randomConfiguration(*model, rng), qb = randomConfiguration(*model, rng);
    const Vector v = difference(*model, qa, qb);
    Vector V;
    bounds.compute(qa, v, V);
    std::vector<std::vector<Vector3>> prev(model->collisionGeometries.size());
    for (int k = 0; k <= n; ++k) {
      const double s = static_cast<double>(k) / n;
      forwardKinematics(*model, data, integrate(*model, qa, s * v));
      for (std::size_t g = 0; g < model->collisionGeometries.size(); ++g) {
        const GeometryObject& go = model->collisionGeometries[g];
        const SE3 oMg = data.oMi[go.parentJoint] * go.placement;
        std::vector<Vector3> pts;
        for (const Vector3& x : samplePoints(go)) pts.push_back(oMg.act(x));
        if (k > 0)
          for (std::size_t i = 0; i < pts.size(); ++i) {
            const double moved = (pts[i] - prev[g][i]).norm();
            const double allowed = V[g] / n;
            ASSERT_LE(moved, allowed * (1 + 1e-9) + 1e-12)
                << go.name << " path " << path << " sample " << k;
            if (allowed > 0) worst = std::max(worst, moved / allowed);
          }
        prev[g] = std::move(pts);
      }
    }
  }
  ::testing::Test::RecordProperty("worst_ratio", std::to_string(worst));
  EXPECT_GT(worst, 0.0);
}

TEST(BodyVelocityBounds, IsATrueBoundOnEveryJointType) {
  expectTrueVelocityBound(test::allJointTypesModel(), 11);  // planar, mimic, continuous, floating
}

TEST(BodyVelocityBounds, IsATrueBoundOnTheUr5AndAMobileMeshManipulator) {
  expectTrueVelocityBound(test::ur5BoxTableModel(), 12);
  expectTrueVelocityBound(test::kitchenCell(8, 4), 13);  // planar base, prismatic torso, meshes
}

// The relative bound of a pair bounds the rate of change of its distance (joints supporting
// both geometries move them rigidly together).
void expectTruePairBound(const std::shared_ptr<const Model>& model, std::uint64_t seed) {
  const ValidationModel vm(std::make_shared<const CollisionModel>(model));
  const BodyVelocityBounds& bounds = vm.velocityBounds();
  CollisionData cd(vm.collision());
  Data data(*model);
  std::mt19937_64 rng(seed);
  const int n = 100;
  DistanceRequest req;
  req.nearestPoints = false;
  DistanceResult prev, cur;
  int sharing = 0;
  for (int path = 0; path < 5; ++path) {
    const Vector qa = randomConfiguration(*model, rng), qb = randomConfiguration(*model, rng);
    const Vector v = difference(*model, qa, qb);
    SegmentVelocityBounds b;
    bounds.compute(qa, v, b);
    for (int k = 0; k <= n; ++k) {
      computeDistance(vm.collision(), cd, *model, data,
                      integrate(*model, qa, (static_cast<double>(k) / n) * v), req, cur);
      if (k > 0)
        for (std::size_t i = 0; i < cur.pairs.size(); ++i) {
          if (cur.pairs[i].distance <= 0.0 || prev.pairs[i].distance <= 0.0) continue;
          const CollisionPair& p = vm.collision().activePairs()[i];
          const auto& [n1, n2] = vm.pairChains()[i];
          const double V = bounds.pairBound(b, p.geometry1, n1, p.geometry2, n2);
          EXPECT_LE(V, b.perGeometry[p.geometry1] + b.perGeometry[p.geometry2] + 1e-12);
          // FCL's GJK distance is not exact: allow its relative error (see validation.hpp).
          const double slack = 0.01 * std::max(cur.pairs[i].distance, prev.pairs[i].distance);
          ASSERT_LE(std::abs(cur.pairs[i].distance - prev.pairs[i].distance), V / n + slack)
              << model->collisionGeometries[p.geometry1].name << " / "
              << model->collisionGeometries[p.geometry2].name;
          if (path == 0 && k == 1 && n1 < static_cast<int>(model->joints.size()) &&
              V < b.perGeometry[p.geometry1] + b.perGeometry[p.geometry2] - 1e-9)
            ++sharing;
        }
      std::swap(prev, cur);
    }
  }
  EXPECT_GT(sharing, 0);  // some pairs share joints, and their bound is tighter
}

TEST(BodyVelocityBounds, RelativePairBoundBoundsTheDistanceRate) {
  expectTruePairBound(test::ur5BoxTableModel(), 17);
  expectTruePairBound(test::allJointTypesModel(), 18);
  expectTruePairBound(test::meshArmCell(8, 4), 19);
}

TEST(BodyVelocityBounds, RadiiOfPrimitives) {
  const auto model = sliderCell(0.5);
  const BodyVelocityBounds b(model);
  const int cube = 0;
  ASSERT_EQ(model->collisionGeometries[cube].name, "slider/cube/collision_0");
  EXPECT_NEAR(b.geometryRadius(cube), 0.005 * std::sqrt(3.0), 1e-12);
  Vector V;
  b.compute(sliderQ(0.0), sliderQ(2.0), V);
  EXPECT_DOUBLE_EQ(V[cube], 2.0);  // translation only: every point moves by |Δx|
  EXPECT_EQ(V[1], 0.0);            // the plate does not move
}

TEST(PairDistance, MatchesComputeDistanceAndAabbIsALowerBound) {
  const auto model = test::meshArmCell(16, 8);
  const CollisionModel cm(model);
  CollisionData cd(cm);
  Data data(*model);
  std::mt19937_64 rng(14);
  DistanceRequest req;
  req.nearestPoints = false;
  DistanceResult all;
  PairDistance one;
  for (int i = 0; i < 5; ++i) {
    const Vector q = randomConfiguration(*model, rng);
    computeDistance(cm, cd, *model, data, q, req, all);
    placeCollisionGeometries(cm, cd, *model, data, q);
    for (int k = 0; k < static_cast<int>(cm.activePairs().size()); ++k) {
      computePairDistance(cm, cd, k, false, one);
      EXPECT_DOUBLE_EQ(one.distance, all.pairs[k].distance);
      EXPECT_DOUBLE_EQ(one.clearance, all.pairs[k].clearance);
      EXPECT_LE(aabbDistance(cm, cd, k), std::max(0.0, one.distance) + 1e-12);
    }
  }
  EXPECT_THROW(aabbDistance(cm, cd, -1), std::out_of_range);
}

TEST(PathValidation, HullBoundsGiveTheSameVerdictsWithFewerExactQueries) {
  // Random straight motions of the mesh arm over its table, validated with the hull bound in
  // front of the exact mesh distance and without it: the same verdicts; a collision found by
  // one is found by the other near the same place, and every certified prefix is free.
  Cell cell(test::meshArmCell(16, 8));
  std::mt19937_64 rng(33);
  PathValidationRequest with, without;
  without.hullBounds = false;
  std::size_t exactWith = 0, exactWithout = 0, hullUsed = 0;
  int collisions = 0;
  for (int i = 0; i < 30; ++i) {
    const Vector q0 = randomConfiguration(*cell.model, rng);
    const Vector q1 = randomConfiguration(*cell.model, rng);
    if (cell.collides(q0)) continue;
    const auto path = StraightPath::create(cell.model, q0, q1);
    PathValidationResult a, b;
    const bool validA = validatePath(cell.validation, cell.data, *path, with, a);
    const bool validB = validatePath(cell.validation, cell.data, *path, without, b);
    ASSERT_EQ(validA, validB) << "path " << i;
    EXPECT_EQ(b.hullQueries, 0u);
    exactWith += a.distanceQueries;
    exactWithout += b.distanceQueries;
    hullUsed += a.hullUsed;
    EXPECT_TRUE(cell.freeAtResolution(*path, 0.0, a.validLength, 0.02 * path->length()));
    if (!validA) {
      ++collisions;
      EXPECT_NEAR(a.validLength, b.validLength, 0.05 * path->length()) << "path " << i;
    }
  }
  EXPECT_GT(collisions, 3);
  EXPECT_GT(hullUsed, 0u);
  EXPECT_LT(exactWith, exactWithout);
}

TEST(ValidateConfiguration, ReportsNanBoundsAndCollision) {
  Cell cell(sliderCell(0.5245));
  ConfigurationValidationResult r;
  EXPECT_TRUE(validateConfiguration(cell.validation, cell.data, sliderQ(0.0), r));
  EXPECT_FALSE(validateConfiguration(cell.validation, cell.data, sliderQ(std::nan("")), r));
  EXPECT_EQ(r.status, Validity::NotFinite);
  EXPECT_EQ(r.coordinate, 0);
  EXPECT_FALSE(validateConfiguration(cell.validation, cell.data, sliderQ(2.5), r));
  EXPECT_EQ(r.status, Validity::OutOfBounds);
  EXPECT_NE(r.message.find("slider/x"), std::string::npos) << r.message;
  EXPECT_FALSE(validateConfiguration(cell.validation, cell.data, sliderQ(0.5245), r));
  EXPECT_EQ(r.status, Validity::Collision);
  EXPECT_EQ(r.pair.geometryName2, "wall/base/collision_0");
  EXPECT_THROW(validateConfiguration(cell.validation, cell.data, Vector(2), r),
               std::invalid_argument);
}

// Random straight UR5 paths between free configurations: a certified path is free at a fine
// resolution; a reported collision is preceded by a free prefix and followed by a collision.
TEST(PathValidation, Ur5PathsAgreeWithAFineDiscretizedCheck) {
  Cell cell(test::ur5BoxTableModel());
  std::mt19937_64 rng(15);
  PathValidationRequest req;
  PathValidationResult res, dich;
  int valid = 0, invalid = 0;
  auto freeConfiguration = [&] {
    for (;;) {
      Vector q = randomConfiguration(*cell.model, rng);
      if (!cell.collides(q)) return q;
    }
  };
  for (int i = 0; i < 8; ++i) {
    const Vector q0 = freeConfiguration(), q1 = freeConfiguration();
    const auto path = StraightPath::create(cell.model, q0, q1);
    req.method = ValidationMethod::Progressive;
    const bool ok = validatePath(cell.validation, cell.data, *path, req, res);
    req.method = ValidationMethod::Dichotomy;
    EXPECT_EQ(validatePath(cell.validation, cell.data, *path, req, dich), ok);
    EXPECT_NEAR(dich.validLength, res.validLength, 1e-3);  // both stop where clearance <= tol
    const double step = path->length() / 2000;
    EXPECT_TRUE(cell.freeAtResolution(*path, 0.0, res.validLength, step));
    if (ok) {
      ++valid;
    } else {
      ++invalid;
      EXPECT_EQ(res.status, Validity::Collision);
      EXPECT_FALSE(res.pair.geometryName1.empty());
      // Somewhere just after the prefix the path collides (it cannot be certified further).
      Vector q;
      bool hit = false;
      for (double t = res.validLength; t <= std::min(path->length(), res.validLength + 0.05);
           t += 1e-4) {
        path->eval(t, q);
        if (cell.collides(q)) {
          hit = true;
          break;
        }
      }
      EXPECT_TRUE(hit);
    }
  }
  EXPECT_GT(valid + invalid, 0);
}

TEST(PathValidation, ConstrainedPathChordsAndProjectionFailures) {
  Cell cell(test::ur5BoxTableModel());
  const Solver solver(cell.model, grasp(*cell.model, "ur5/gripper", "box/handle", true));
  SolverData sd(solver);
  std::mt19937_64 rng(16);
  PathValidationRequest req;
  PathValidationResult res;
  int tested = 0;
  for (int i = 0; i < 40 && tested < 4; ++i) {
    Vector q0 = randomConfiguration(*cell.model, rng);
    if (!solver.solve(sd, q0).converged() || cell.collides(q0)) continue;
    std::normal_distribution<double> n(0.0, 1.0);
    Vector v(cell.model->nv);
    for (int k = 0; k < cell.model->nv; ++k) v[k] = n(rng);
    Vector q1 = integrate(*cell.model, q0, 0.5 / v.norm() * v);
    if (!solver.solve(sd, q1).converged()) continue;
    ProjectorOptions o;
    o.hessianBound = 3.0;
    const auto p =
        ConstrainedPath::fromProjection(solver, projectProgressive(solver, sd, q0, q1, o), 2);
    if (!p) continue;
    ++tested;
    validatePath(cell.validation, cell.data, *p, req, res);
    EXPECT_NE(res.status, Validity::ProjectionFailed);
    EXPECT_TRUE(cell.freeAtResolution(*p, 0.0, res.validLength, p->length() / 500));
    if (res.validPart) {
      EXPECT_EQ(res.validPart->transition(), 2);
    }
  }
  EXPECT_GE(tested, 2);
}

}  // namespace
}  // namespace afford
