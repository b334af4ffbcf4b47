// Collision checking, distance and the sampled allowed-collision matrix, against real FCL on
// models built in code whose answers are known analytically.
#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <thread>

#include "afford/collision/allowed_collision_sampling.hpp"
#include "afford/collision/collision.hpp"
#include "collision_cells.hpp"
#include "test_support.hpp"

namespace afford::test {
namespace {

// A 2-link arm about y over a table (top at z = 0.5). The base is a 0.2 cube centred on the
// shoulder at z = 1; link1 (0.5 long) and link2 (0.45 long) are 0.05 thick boxes along x, and a
// tool box is fixed to link2's end by a fixed joint.
RobotDescription twoLinkArm() {
  RobotDescription r;
  r.name = "arm";
  r.links.push_back(boxLink("link0", Vector3(0.2, 0.2, 0.2)));
  r.links.push_back(boxLink("link1", Vector3(0.5, 0.05, 0.05), SE3::translation({0.25, 0, 0})));
  r.links.push_back(boxLink("link2", Vector3(0.45, 0.05, 0.05), SE3::translation({0.225, 0, 0})));
  r.links.push_back(boxLink("tool", Vector3(0.02, 0.02, 0.02)));
  r.joints.push_back(revolute("joint1", "link0", "link1", SE3(), Vector3::UnitY()));
  r.joints.push_back(
      revolute("joint2", "link1", "link2", SE3::translation({0.5, 0, 0}), Vector3::UnitY()));
  r.joints.push_back(fixedJoint("tool_mount", "link2", "tool", SE3::translation({0.46, 0, 0})));
  return r;
}

std::shared_ptr<const Model> armOverTable(const SemanticDescription* srdf = nullptr) {
  ModelBuilder b;
  PartOptions arm;
  arm.basePose = SE3::translation({0, 0, 1});
  b.add("arm", twoLinkArm(), srdf, arm);
  PartOptions env;
  env.kind = PartKind::Environment;
  b.add("cell",
        environment("cell",
                    {geometry("table", Box{Vector3(2, 2, 0.1)}, SE3::translation({0, 0, 0.45})),
                     geometry("wall", Box{Vector3(0.1, 2, 1)}, SE3::translation({-1.5, 0, 1}))}),
        nullptr, env);
  return b.build();
}

Vector q2(double a, double b) {
  return Eigen::Vector2d(a, b);
}

struct Checker {
  std::shared_ptr<const Model> model;
  std::shared_ptr<const CollisionModel> cmodel;
  Data data;
  CollisionData cdata;
  explicit Checker(std::shared_ptr<const Model> m, CollisionOptions o = CollisionOptions())
      : model(m),
        cmodel(std::make_shared<const CollisionModel>(m, std::move(o))),
        data(*m),
        cdata(*cmodel) {}
  bool collides(const Vector& q, CollisionResult* out = nullptr, bool all = false) {
    CollisionRequest req;
    req.stopAtFirstCollision = !all;
    CollisionResult res;
    const bool c = checkCollision(*cmodel, cdata, *model, data, q, req, res);
    if (out) *out = res;
    return c;
  }
  DistanceResult distances(const Vector& q, bool perBody = false) {
    DistanceRequest req;
    req.perBodyPair = perBody;
    DistanceResult res;
    computeDistance(*cmodel, cdata, *model, data, q, req, res);
    return res;
  }
};

std::set<std::pair<std::string, std::string>> bodyPairs(const CollisionResult& r) {
  std::set<std::pair<std::string, std::string>> out;
  for (const auto& c : r.contacts)
    out.insert(c.bodyName1 < c.bodyName2 ? std::make_pair(c.bodyName1, c.bodyName2)
                                         : std::make_pair(c.bodyName2, c.bodyName1));
  return out;
}

// Lowest point of link2 at (a, 0): 1 - (0.5 + 0.45) sin a - 0.025 cos a.
double link2Clearance(double a) {
  return 1.0 - 0.95 * std::sin(a) - 0.025 * std::cos(a) - 0.5;
}

TEST(CollisionModel, FiltersSameJointEnvironmentAndAdjacentPairs) {
  const auto model = armOverTable();
  const CollisionModel cm(model);
  ASSERT_EQ(cm.numGeometries(), 6);  // link0 link1 link2 tool table wall
  auto g = [&](const std::string& name) {
    for (int i = 0; i < cm.numGeometries(); ++i)
      if (model->collisionGeometries[i].name.rfind(name, 0) == 0) return i;
    ADD_FAILURE() << name;
    return -1;
  };
  const int l0 = g("arm/link0"), l1 = g("arm/link1"), l2 = g("arm/link2"), tool = g("arm/tool"),
            table = g("cell/base/collision_0"), wall = g("cell/base/collision_1");
  EXPECT_EQ(cm.filter(table, wall), PairFilter::SameBody);
  EXPECT_EQ(cm.filter(l0, table), PairFilter::SameJoint);  // fixed base vs fixed table
  EXPECT_EQ(cm.filter(l2, tool), PairFilter::SameJoint);   // fixed joint merged into joint2
  EXPECT_EQ(cm.filter(l0, l1), PairFilter::Adjacent);
  EXPECT_EQ(cm.filter(l1, l2), PairFilter::Adjacent);
  EXPECT_EQ(cm.filter(l1, tool), PairFilter::Adjacent);  // tool is rigidly on link2
  EXPECT_EQ(cm.filter(l0, l2), PairFilter::None);
  EXPECT_EQ(cm.filter(l2, table), PairFilter::None);
  EXPECT_EQ(cm.filter(l1, wall), PairFilter::None);
  // Active: l0-l2, l0-tool, and link1, link2, tool against table and wall.
  EXPECT_EQ(cm.activePairs().size(), 8u);
  for (const auto& p : cm.activePairs()) {
    if (p.body1 == model->frameIndex("arm/link0") || p.body2 == model->frameIndex("arm/link0"))
      EXPECT_EQ(p.type, PairType::RobotRobot);
    else
      EXPECT_EQ(p.type, PairType::RobotEnvironment);
  }
  const auto& adj = cm.adjacentBodies();
  const auto has = [&](const std::string& a, const std::string& b) {
    return std::find(adj.begin(), adj.end(),
                     std::pair<FrameIndex, FrameIndex>(
                         std::min(model->frameIndex(a), model->frameIndex(b)),
                         std::max(model->frameIndex(a), model->frameIndex(b)))) != adj.end();
  };
  EXPECT_TRUE(has("arm/link0", "arm/link1"));
  EXPECT_TRUE(has("arm/link1", "arm/link2"));
  EXPECT_TRUE(has("arm/link1", "arm/tool"));
  EXPECT_FALSE(has("arm/link0", "arm/link2"));
  EXPECT_FALSE(has("arm/link1", "cell/base"));
  EXPECT_THROW(cm.filter(0, 0), std::out_of_range);
}

TEST(CheckCollision, ArmOverTableMatchesHandComputation) {
  Checker c(armOverTable());
  EXPECT_FALSE(c.collides(q2(0, 0)));
  EXPECT_FALSE(c.collides(q2(0.5, 0)));  // clearance 0.0226
  CollisionResult r;
  ASSERT_TRUE(c.collides(q2(M_PI / 2, 0), &r));  // straight down through the table
  ASSERT_EQ(r.contacts.size(), 1u);
  EXPECT_EQ(r.contacts[0].bodyName2, "cell/base");
  EXPECT_EQ(r.contacts[0].type, PairType::RobotEnvironment);
  EXPECT_FALSE(r.contacts[0].withinMarginOnly);
  // Folded back: link2's end (0.0545, 0, 0.9365) is inside the base cube.
  ASSERT_TRUE(c.collides(q2(0, 3.0), &r, true));
  EXPECT_EQ(bodyPairs(r), (std::set<std::pair<std::string, std::string>>{
                              {"arm/link0", "arm/link2"}, {"arm/link0", "arm/tool"}}));
  EXPECT_EQ(r.contacts[0].geometryName1, "arm/link0/collision_0");
  EXPECT_EQ(r.contacts[0].type, PairType::RobotRobot);
  // Collect all: at (pi/2, 0) link2 goes through the table (z from 0.5 to 0.05), the tool
  // (z = 0.04) is below it and link1 only touches it.
  ASSERT_TRUE(c.collides(q2(M_PI / 2, 0), &r, true));
  EXPECT_TRUE(bodyPairs(r).count({"arm/link2", "cell/base"}));
  EXPECT_FALSE(bodyPairs(r).count({"arm/tool", "cell/base"}));
  // Just past horizontal towards the wall (x = -1.45): link2 reaches -0.95 + ... free;
  // rotating the base joint by pi puts the arm along -x, reaching x = -0.96 - 0.01: free.
  EXPECT_FALSE(c.collides(q2(M_PI - 0.01, 0)));
}

TEST(CheckCollision, ContactAndValidation) {
  Checker c(armOverTable());
  CollisionRequest req;
  req.enableContact = true;
  CollisionResult r;
  ASSERT_TRUE(checkCollision(*c.cmodel, c.cdata, *c.model, c.data, q2(M_PI / 2, 0), req, r));
  ASSERT_TRUE(r.contacts[0].point.has_value());
  EXPECT_GT(r.contacts[0].penetrationDepth, 0.0);
  EXPECT_GT(r.narrowphaseTests, 0u);
  Vector bad = q2(std::nan(""), 0);
  EXPECT_THROW(checkCollision(*c.cmodel, c.cdata, *c.model, c.data, bad, req, r),
               std::invalid_argument);
  EXPECT_THROW(checkCollision(*c.cmodel, c.cdata, *c.model, c.data, Vector(3), req, r),
               std::invalid_argument);
  const auto other = armOverTable();
  Data otherData(*other);
  EXPECT_THROW(checkCollision(*c.cmodel, c.cdata, *other, otherData, q2(0, 0), req, r),
               std::invalid_argument);
}

TEST(CheckCollision, MarginChangesTheVerdict) {
  const Vector q = q2(0.5, 0);
  const double clearance = link2Clearance(0.5);  // 0.0226
  CollisionOptions wide;
  wide.margins.robotEnvironment = clearance + 0.005;
  Checker c(armOverTable(), wide);
  CollisionResult r;
  ASSERT_TRUE(c.collides(q, &r));
  EXPECT_TRUE(r.contacts[0].withinMarginOnly);
  EXPECT_NEAR(r.contacts[0].distance, clearance, 1e-6);
  CollisionOptions narrow;
  narrow.margins.robotEnvironment = clearance - 0.005;
  narrow.margins.robotRobot = 0.2;  // link0-link2 are about 0.35 apart
  Checker n(armOverTable(), narrow);
  EXPECT_FALSE(n.collides(q));
  CollisionOptions negative;
  negative.margins.objectObject = -0.1;
  EXPECT_THROW(CollisionModel(armOverTable(), negative), std::invalid_argument);
}

TEST(CheckCollision, SrdfAndAcmDisabledPairsAreSkipped) {
  SemanticDescription srdf;
  srdf.disabledCollisions.push_back({"link0", "link2", "never in practice"});
  srdf.disabledCollisions.push_back({"link0", "tool", ""});
  Checker c(armOverTable(&srdf));
  EXPECT_FALSE(c.collides(q2(0, 3.0)));  // the self-collision is disabled
  EXPECT_EQ(c.cmodel->activePairs().size(), 6u);
  CollisionOptions noSrdf;
  noSrdf.useSrdf = false;
  Checker d(armOverTable(&srdf), noSrdf);
  EXPECT_TRUE(d.collides(q2(0, 3.0)));

  CollisionOptions withAcm;
  withAcm.acm.emplace();
  withAcm.acm->set("cell/base", "arm/link2", AcmVerdict::User);
  withAcm.acm->set("arm/link1", "cell/base", AcmVerdict::User);
  Checker e(armOverTable(), withAcm);
  EXPECT_EQ(e.cmodel->filter(2, 4), PairFilter::Acm);  // link2 vs the table
  EXPECT_FALSE(e.collides(q2(M_PI / 2, 0)));
  EXPECT_TRUE(c.collides(q2(M_PI / 2, 0)));
}

// A robot sphere of radius 0.1 on a prismatic x joint, an object sphere (free flyer) and a
// fixed environment sphere of radius 0.2 at x = 1.
std::shared_ptr<const Model> spheres() {
  RobotDescription robot;
  robot.name = "slider";
  LinkDescription base;
  base.name = "base";
  LinkDescription ball;
  ball.name = "ball";
  ball.collisions.push_back(geometry("ball", Sphere{0.1}));
  robot.links = {base, ball};
  JointDescription j;
  j.name = "x";
  j.type = JointType::Prismatic;
  j.parentLink = "base";
  j.childLink = "ball";
  j.axis = Vector3::UnitX();
  j.limits.lower = {-2};
  j.limits.upper = {2};
  robot.joints.push_back(j);
  ModelBuilder b;
  b.add("robot", robot);
  RobotDescription object = environment("object", {geometry("ball", Sphere{0.05})});
  PartOptions obj;
  obj.kind = PartKind::Object;
  obj.rootJoint = JointType::Floating;
  obj.rootLower = Vector3::Constant(-2);
  obj.rootUpper = Vector3::Constant(2);
  b.add("object", object, nullptr, obj);
  PartOptions env;
  env.kind = PartKind::Environment;
  b.add("env", environment("env", {geometry("ball", Sphere{0.2}, SE3::translation({1, 0, 0}))}),
        nullptr, env);
  return b.build();
}

Vector sphereQ(double x, const Vector3& objectAt) {
  Vector q(8);
  q << x, objectAt.x(), objectAt.y(), objectAt.z(), 0, 0, 0, 1;
  return q;
}

TEST(ComputeDistance, SpheresMatchAnalyticDistancesAndPoints) {
  CollisionOptions o;
  o.margins.robotEnvironment = 0.1;
  o.margins.objectEnvironment = 0.02;
  Checker c(spheres(), o);
  ASSERT_EQ(c.cmodel->activePairs().size(), 3u);
  const Vector q = sphereQ(0.4, Vector3(0, 1, 0));
  const DistanceResult r = c.distances(q);
  ASSERT_EQ(r.pairs.size(), 3u);
  for (const PairDistance& p : r.pairs) {
    if (p.type == PairType::RobotEnvironment) {
      EXPECT_NEAR(p.distance, 1.0 - 0.4 - 0.3, 1e-6);
      EXPECT_NEAR(p.clearance, 0.3 - 0.1, 1e-6);
      EXPECT_TRUE(p.point1.isApprox(Vector3(0.5, 0, 0), 1e-5)) << p.point1.transpose();
      EXPECT_TRUE(p.point2.isApprox(Vector3(0.8, 0, 0), 1e-5)) << p.point2.transpose();
    } else if (p.type == PairType::RobotObject) {
      EXPECT_NEAR(p.distance, std::hypot(0.4, 1.0) - 0.15, 1e-6);
    } else {
      EXPECT_EQ(p.type, PairType::ObjectEnvironment);
      EXPECT_NEAR(p.distance, std::sqrt(2.0) - 0.25, 1e-6);
      EXPECT_NEAR(p.clearance, std::sqrt(2.0) - 0.27, 1e-6);
    }
  }
  EXPECT_NEAR(r.minClearance, 0.2, 1e-6);
  ASSERT_GE(r.closest, 0);
  EXPECT_EQ(r.pairs[r.closest].type, PairType::RobotEnvironment);

  // Robot sphere: distance 0.05 < margin 0.1 collides; 0.15 does not; overlap collides.
  EXPECT_TRUE(c.collides(sphereQ(0.65, Vector3(0, 1, 0))));
  EXPECT_FALSE(c.collides(sphereQ(0.55, Vector3(0, 1, 0))));
  EXPECT_TRUE(c.collides(sphereQ(0.75, Vector3(0, 1, 0))));
  const DistanceResult in = c.distances(sphereQ(0.75, Vector3(0, 1, 0)));
  EXPECT_LE(in.minClearance, -0.1 + 1e-9);
  // Object against the environment sphere, within its 0.02 margin only.
  CollisionResult res;
  ASSERT_TRUE(c.collides(sphereQ(-1, Vector3(1, 0.26, 0)), &res));
  EXPECT_EQ(res.contacts[0].type, PairType::ObjectEnvironment);
  EXPECT_TRUE(res.contacts[0].withinMarginOnly);
  EXPECT_NEAR(res.contacts[0].distance, 0.01, 1e-6);
}

TEST(ComputeDistance, PerBodyPairKeepsTheClosestGeometryPair) {
  Checker c(armOverTable());
  const DistanceResult all = c.distances(q2(0.5, 0));
  const DistanceResult bodies = c.distances(q2(0.5, 0), true);
  EXPECT_EQ(all.pairs.size(), 8u);
  EXPECT_EQ(bodies.pairs.size(), 5u);  // l0-l2, l0-tool, {l1,l2,tool}-cell
  EXPECT_DOUBLE_EQ(all.minClearance, bodies.minClearance);
  for (const PairDistance& p : bodies.pairs)
    if ((p.body1 == c.model->frameIndex("arm/link2") ||
         p.body2 == c.model->frameIndex("arm/link2")) &&
        p.type == PairType::RobotEnvironment) {
      EXPECT_NEAR(p.distance, link2Clearance(0.5), 1e-6);
    }
}

// A mesh cube (12 triangles) on a prismatic x joint against a box primitive and a mesh cube.
TEST(CheckCollision, MeshCubeAgainstPrimitivesAndMeshes) {
  RobotDescription robot;
  robot.name = "slider";
  LinkDescription base;
  base.name = "base";
  LinkDescription cube;
  cube.name = "cube";
  cube.collisions.push_back(geometry("cube", meshShape(cubeMesh(1.0), "code://cube")));
  robot.links = {base, cube};
  JointDescription j;
  j.name = "x";
  j.type = JointType::Prismatic;
  j.parentLink = "base";
  j.childLink = "cube";
  j.axis = Vector3::UnitX();
  j.limits.lower = {-5};
  j.limits.upper = {5};
  robot.joints.push_back(j);
  ModelBuilder b;
  b.add("robot", robot);
  PartOptions env;
  env.kind = PartKind::Environment;
  b.add("env",
        environment("env", {geometry("box", Box{Vector3(1, 1, 1)}, SE3::translation({2, 0, 0})),
                            geometry("mesh", meshShape(cubeMesh(1.0), "code://cube"),
                                     SE3::translation({-2, 0, 0}))}),
        nullptr, env);
  Checker c(b.build());
  Vector q(1);
  for (double x : {-1.5, -1.1, -0.9, 0.0, 0.9, 1.1, 1.5}) {
    q[0] = x;
    // Overlap when |x -(+-2)| < 1.
    EXPECT_EQ(c.collides(q), std::abs(std::abs(x) - 2.0) < 1.0) << x;
    const DistanceResult d = c.distances(q);
    ASSERT_EQ(d.pairs.size(), 2u);
    for (const PairDistance& p : d.pairs) {
      const double centre = p.geometry2 == 1 ? 2.0 : -2.0;
      const double expected = std::max(0.0, std::abs(x - centre) - 1.0);
      EXPECT_NEAR(p.distance, expected, 1e-6) << x << " " << p.geometry2;
    }
  }
  auto empty = std::make_shared<Mesh>();
  RobotDescription bad = environment("bad", {geometry("m", meshShape(empty, "code://empty"))});
  ModelBuilder bb;
  PartOptions obj;
  obj.kind = PartKind::Object;
  bb.add("bad", bad, nullptr, obj);
  EXPECT_THROW(CollisionModel(bb.build()), std::invalid_argument);
}

// Broad phase vs brute force: collect-all contacts equal the active pairs whose distance is
// below their margin, on random configurations of the kitchen and of the mesh arm cell.
void expectBroadPhaseMatchesDistances(std::shared_ptr<const Model> model, int samples) {
  CollisionOptions o;
  o.margins.robotEnvironment = 0.02;
  o.margins.robotRobot = 0.01;
  Checker c(model, o);
  std::mt19937_64 rng(7);
  int colliding = 0;
  for (int s = 0; s < samples; ++s) {
    const Vector q = randomConfiguration(*model, rng);
    CollisionResult r;
    c.collides(q, &r, true);
    std::set<std::pair<int, int>> got;
    for (const auto& ct : r.contacts) got.insert({ct.geometry1, ct.geometry2});
    const DistanceResult d = c.distances(q);
    for (const PairDistance& p : d.pairs) {
      if (p.clearance < -1e-6) {
        EXPECT_TRUE(got.count({p.geometry1, p.geometry2})) << s;
      }
      if (p.clearance > 1e-6) {
        EXPECT_FALSE(got.count({p.geometry1, p.geometry2})) << s;
      }
    }
    colliding += r.collision;
    EXPECT_EQ(c.collides(q), r.collision);
  }
  EXPECT_GT(colliding, 0);
  EXPECT_LT(colliding, samples);
}

TEST(CheckCollision, BroadPhaseMatchesExhaustiveDistancesInTheKitchen) {
  expectBroadPhaseMatchesDistances(kitchenCell(8, 2), 25);
}

TEST(CheckCollision, BroadPhaseMatchesExhaustiveDistancesForTheMeshArm) {
  expectBroadPhaseMatchesDistances(meshArmCell(12, 4), 60);
}

TEST(CheckCollision, TwoThreadsAgreeWithOneThread) {
  const auto model = meshArmCell(16, 6);
  const auto cmodel = std::make_shared<const CollisionModel>(model);
  std::mt19937_64 rng(3);
  std::vector<Vector> qs;
  for (int k = 0; k < 1000; ++k) qs.push_back(randomConfiguration(*model, rng));
  auto run = [&](std::size_t begin, std::size_t end, std::vector<int>& out) {
    Data data(*model);
    CollisionData cdata(*cmodel);
    CollisionRequest req;
    CollisionResult res;
    for (std::size_t k = begin; k < end; ++k) {
      checkCollision(*cmodel, cdata, *model, data, qs[k], req, res);
      out[k] = res.collision ? res.contacts[0].geometry1 * 1000 + res.contacts[0].geometry2 : -1;
    }
  };
  std::vector<int> single(qs.size()), multi(qs.size());
  run(0, qs.size(), single);
  std::thread a([&] { run(0, 500, multi); });
  std::thread b([&] { run(500, qs.size(), multi); });
  a.join();
  b.join();
  EXPECT_EQ(single, multi);
  EXPECT_GT(std::count(single.begin(), single.end(), -1), 0);
  EXPECT_LT(std::count(single.begin(), single.end(), -1), 1000);
}

// ACM model: link1 carries a sphere of radius 1 around the shoulder that always contains the
// tip (within 0.95 of the shoulder) and the table top; a far box never meets anything.
std::shared_ptr<const Model> acmModel() {
  RobotDescription r;
  r.name = "arm";
  r.links.push_back(boxLink("link0", Vector3(0.1, 0.1, 0.1)));
  LinkDescription l1 = boxLink("link1", Vector3(0.3, 0.05, 0.05), SE3::translation({0.15, 0, 0}));
  l1.collisions.push_back(geometry("shell", Sphere{1.0}));
  r.links.push_back(l1);
  r.links.push_back(boxLink("link2", Vector3(0.3, 0.05, 0.05), SE3::translation({0.15, 0, 0})));
  LinkDescription tip;
  tip.name = "tip";
  tip.collisions.push_back(geometry("tip", Sphere{0.05}, SE3::translation({0.3, 0, 0})));
  r.links.push_back(tip);
  r.joints.push_back(revolute("joint1", "link0", "link1", SE3(), Vector3::UnitZ()));
  r.joints.push_back(
      revolute("joint2", "link1", "link2", SE3::translation({0.3, 0, 0}), Vector3::UnitY()));
  r.joints.push_back(
      revolute("joint3", "link2", "tip", SE3::translation({0.3, 0, 0}), Vector3::UnitY()));
  ModelBuilder b;
  PartOptions arm;
  arm.basePose = SE3::translation({0, 0, 1});
  b.add("arm", r, nullptr, arm);
  PartOptions env;
  env.kind = PartKind::Environment;
  b.add("cell",
        environment("cell",
                    {geometry("table", Box{Vector3(2, 2, 0.1)}, SE3::translation({0, 0, 0.45}))}),
        nullptr, env);
  b.add("far",
        environment("far", {geometry("box", Box{Vector3(1, 1, 1)}, SE3::translation({10, 0, 0}))}),
        nullptr, env);
  return b.build();
}

TEST(AllowedCollisionMatrix, DefaultScopeSamplesOnlyPairsWithinOneRobot) {
  const auto model = acmModel();
  const CollisionModel cm(model);
  AcmOptions o;
  o.samples = 300;
  o.seed = 11;
  const AllowedCollisionMatrix acm = computeAllowedCollisionMatrix(*model, cm, o);
  EXPECT_EQ(acm.verdict("arm/link1", "arm/tip"), AcmVerdict::AlwaysColliding);
  for (const AcmEntry& e : acm.entries()) {
    const int p1 = model->frames[model->frameIndex(e.body1)].part;
    const int p2 = model->frames[model->frameIndex(e.body2)].part;
    if (e.verdict == AcmVerdict::NeverColliding || e.verdict == AcmVerdict::AlwaysColliding) {
      EXPECT_EQ(p1, p2) << e.body1 << " / " << e.body2;
      EXPECT_EQ(model->parts[p1].kind, PartKind::Robot);
    }
  }
  // The arm against the cell is never sampled, so stays checked.
  EXPECT_EQ(acm.verdict("arm/link1", "cell/base"), AcmVerdict::Default);
}

TEST(AllowedCollisionMatrix, SampledVerdicts) {
  const auto model = acmModel();
  const CollisionModel cm(model);
  AcmOptions o;
  o.scope = AcmScope::AllParts;  // these tests sample pairs against the cell too
  o.samples = 300;
  o.seed = 11;
  const AllowedCollisionMatrix acm = computeAllowedCollisionMatrix(*model, cm, o);
  EXPECT_EQ(acm.verdict("arm/link0", "arm/link1"), AcmVerdict::Adjacent);
  EXPECT_EQ(acm.verdict("arm/link2", "arm/tip"), AcmVerdict::Adjacent);
  EXPECT_EQ(acm.verdict("arm/link1", "arm/tip"), AcmVerdict::AlwaysColliding);
  EXPECT_EQ(acm.verdict("arm/link1", "cell/base"), AcmVerdict::AlwaysColliding);
  EXPECT_EQ(acm.verdict("arm/tip", "far/base"), AcmVerdict::NeverColliding);
  EXPECT_EQ(acm.verdict("arm/link2", "far/base"), AcmVerdict::NeverColliding);
  // The tip reaches below the table top (z = 1 - 0.65 < 0.5) in some samples only.
  EXPECT_EQ(acm.verdict("arm/tip", "cell/base"), AcmVerdict::Default);
  // Environment pairs and the fixed base against the table are never in the matrix.
  EXPECT_FALSE(acm.find("cell/base", "far/base"));
  EXPECT_FALSE(acm.find("arm/link0", "cell/base"));
  const auto always = acm.find("arm/link1", "arm/tip");
  ASSERT_TRUE(always);
  EXPECT_EQ(always->collisions, 300);
  EXPECT_EQ(always->samples, 300);
  EXPECT_NE(always->explanation.find("300 of 300"), std::string::npos) << always->explanation;
  EXPECT_EQ(acm.find("arm/tip", "far/base")->explanation.find("collided in 0 of 300"), 0u);

  // Same seed, same matrix.
  EXPECT_TRUE(acm == computeAllowedCollisionMatrix(*model, cm, o));

  // Invariant: no NeverColliding pair collides in any sampled configuration.
  CollisionOptions all;
  all.skipAdjacent = false;
  Checker c(model, all);
  std::mt19937_64 rng(o.seed);
  for (int s = 0; s < o.samples; ++s) {
    CollisionResult r;
    c.collides(randomConfiguration(*model, rng), &r, true);
    for (const auto& ct : r.contacts)
      EXPECT_NE(acm.verdict(ct.bodyName1, ct.bodyName2), AcmVerdict::NeverColliding)
          << ct.bodyName1 << " " << ct.bodyName2 << " sample " << s;
  }

  // Fed back, the matrix filters pairs: only tip-table (Default) and link0-link2/-tip remain
  // where they were not decided otherwise.
  CollisionOptions filtered;
  filtered.acm = acm;
  const CollisionModel fm(model, filtered);
  EXPECT_LT(fm.activePairs().size(), cm.activePairs().size());
  for (const auto& p : fm.activePairs())
    EXPECT_EQ(acm.verdict(model->frames[p.body1].name, model->frames[p.body2].name),
              AcmVerdict::Default);
}

TEST(AllowedCollisionMatrix, UserPairsStartConfigurationAndBadOptions) {
  const auto model = acmModel();
  CollisionOptions user;
  user.acm.emplace();
  user.acm->set("arm/tip", "cell/base", AcmVerdict::User, "my choice");
  const CollisionModel cm(model, user);
  AcmOptions o;
  o.scope = AcmScope::AllParts;  // these tests sample pairs against the cell too
  o.samples = 50;
  // Around a start where the arm points straight up, the tip never reaches the table.
  Vector start = Vector::Zero(3);
  start[1] = -M_PI / 2;
  o.start = start;
  o.neighbourhood = 0.05;
  const AllowedCollisionMatrix acm = computeAllowedCollisionMatrix(*model, cm, o);
  EXPECT_EQ(acm.verdict("arm/tip", "cell/base"), AcmVerdict::User);
  EXPECT_EQ(acm.find("arm/tip", "cell/base")->explanation, "my choice");
  EXPECT_EQ(acm.verdict("arm/link2", "cell/base"), AcmVerdict::NeverColliding);
  o.samples = 0;
  EXPECT_THROW(computeAllowedCollisionMatrix(*model, cm, o), std::invalid_argument);
  o.samples = 10;
  o.start = Vector::Zero(2);
  EXPECT_THROW(computeAllowedCollisionMatrix(*model, cm, o), std::invalid_argument);
  AllowedCollisionMatrix m;
  EXPECT_THROW(m.set("a", "a", AcmVerdict::User), std::invalid_argument);
  m.set("b", "a", AcmVerdict::User);
  EXPECT_EQ(m.entries()[0].body1, "a");
  EXPECT_TRUE(m.isAllowed("a", "b"));
}

}  // namespace
}  // namespace afford::test
