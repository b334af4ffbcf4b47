// Conformance of the collision checker on the real third-party models of ../shared/data (see
// real_cells.hpp): the UR5 with its STL collision meshes in a table + two boxes cell, and the
// PR2 in hpp_tutorial's kitchen. Skipped with a message when ../shared/data is absent.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <set>
#include <string>

#include "afford/collision/allowed_collision_sampling.hpp"
#include "afford/collision/collision.hpp"
#include "real_cells.hpp"
#include "test_support.hpp"

namespace afford::test {
namespace {

using BodyPairs = std::set<std::pair<std::string, std::string>>;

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
  CollisionResult all(const Vector& q) {
    CollisionRequest req;
    req.stopAtFirstCollision = false;
    CollisionResult res;
    checkCollision(*cmodel, cdata, *model, data, q, req, res);
    return res;
  }
  CollisionResult first(const Vector& q) {
    CollisionResult res;
    checkCollision(*cmodel, cdata, *model, data, q, CollisionRequest(), res);
    return res;
  }
};

BodyPairs bodyPairs(const CollisionResult& r) {
  BodyPairs out;
  for (const auto& c : r.contacts)
    out.insert(c.bodyName1 < c.bodyName2 ? std::make_pair(c.bodyName1, c.bodyName2)
                                         : std::make_pair(c.bodyName2, c.bodyName1));
  return out;
}

bool startsWith(const std::string& s, const std::string& prefix) {
  return s.rfind(prefix, 0) == 0;
}

// UR5 joint order in q: shoulder_pan, shoulder_lift, elbow, wrist_1, wrist_2, wrist_3.
Vector ur5Arm(const Model& model, double pan, double lift, double elbow, double w1, double w2,
              double w3) {
  Vector q = model.neutralConfiguration();
  const double values[6] = {pan, lift, elbow, w1, w2, w3};
  const char* names[6] = {"shoulder_pan_joint", "shoulder_lift_joint", "elbow_joint",
                          "wrist_1_joint",      "wrist_2_joint",       "wrist_3_joint"};
  for (int k = 0; k < 6; ++k)
    q[model.joints[model.jointIndex(std::string("ur5/") + names[k])].idxQ] = values[k];
  return q;
}

TEST(RealModelsUr5, KnownCollidingAndFreeConfigurations) {
  AFFORD_REQUIRE_SHARED_DATA(data);
  Checker c(ur5TableCell(data));
  const Model& m = *c.model;
  ASSERT_EQ(m.collisionGeometries.size(), 18u);  // UR5 11, table 5, boxes 1 each

  // Arm upright (shoulder_lift = -pi/2 points the upper arm up), boxes resting on the table.
  const Vector upright = ur5Arm(m, 0, -M_PI / 2, 0, -M_PI / 2, 0, 0);
  const CollisionResult free = c.all(upright);
  EXPECT_FALSE(free.collision) << free.contacts.front().geometryName1 << " - "
                               << free.contacts.front().geometryName2;

  // Forearm into the table: shoulder_lift = 0 holds the upper arm horizontal along +x at the
  // shoulder height 0.73 + 0.089 = 0.819, the elbow at x = 0.425; elbow = +1 rad turns the
  // forearm down by 57 degrees, so it spans x = 0.425 .. 0.64 and reaches z = 0.819 - 0.392 sin
  // 1 = 0.49, through the table top (z = 0.705 .. 0.73, x = 0.3 .. 0.9). The wrist ends up
  // under the top, clear of it, and the boxes are elsewhere: exactly one colliding pair.
  const CollisionResult hit = c.all(ur5Arm(m, 0, 0, 1.0, 0, 0, 0));
  ASSERT_TRUE(hit.collision);
  EXPECT_EQ(bodyPairs(hit),
            (BodyPairs{{"table/pancake_table_table_top_link", "ur5/forearm_link"}}));
  EXPECT_EQ(hit.contacts[0].geometryName1, "ur5/forearm_link/collision_0");
  EXPECT_EQ(hit.contacts[0].type, PairType::RobotEnvironment);
  const CollisionResult firstHit = c.first(ur5Arm(m, 0, 0, 1.0, 0, 0, 0));
  ASSERT_EQ(firstHit.contacts.size(), 1u);
  EXPECT_EQ(firstHit.contacts[0].bodyName1, "ur5/forearm_link");

  // Lowering box_a by 5 cm (its root translation is relative to its rest pose) sinks it into
  // the table top: an object-environment pair.
  Vector sunk = upright;
  sunk[m.joints[m.jointIndex("box_a/root_joint")].idxQ + 2] = -0.05;
  const CollisionResult boxHit = c.all(sunk);
  EXPECT_EQ(bodyPairs(boxHit),
            (BodyPairs{{"box_a/base_link", "table/pancake_table_table_top_link"}}));
  ASSERT_TRUE(boxHit.collision);
  EXPECT_EQ(boxHit.contacts[0].type, PairType::ObjectEnvironment);

  // Sanity of the cell: the table and its legs are one environment, never checked together.
  for (const CollisionPair& p : c.cmodel->activePairs())
    EXPECT_FALSE(startsWith(m.frames[p.body1].name, "table/") &&
                 startsWith(m.frames[p.body2].name, "table/"));
}

TEST(RealModelsUr5, SampledAcmHasEveryAdjacentPairAndNeverCollidingPairsNeverCollide) {
  AFFORD_REQUIRE_SHARED_DATA(data);
  // The UR5 alone reaches every pair of its links somewhere in [-pi, pi]^6, so its matrix
  // has no NeverColliding pair; in the cell the table and boxes give some (e.g. the base
  // against the boxes, which stay above the table).
  const auto model = ur5TableCell(data);
  const Model& m = *model;
  const CollisionModel cmodel(model);
  AcmOptions options;
  options.scope = AcmScope::AllParts;  // the statistic below is about cross-part verdicts
  options.samples = 5000;
  options.seed = 1;
  const AllowedCollisionMatrix acm = computeAllowedCollisionMatrix(m, cmodel, options);

  // Every parent/child link pair of the URDF whose links both carry collision geometry and
  // move relative to each other is Adjacent.
  const PartDescription ur5 =
      loadPart(data / "example-robot-data/robots/ur_description/urdf/ur5_gripper.urdf",
               std::nullopt, realImportOptions(data));
  std::set<FrameIndex> withGeometry;
  for (const GeometryObject& g : m.collisionGeometries) withGeometry.insert(g.body);
  int adjacent = 0;
  for (const JointDescription& j : ur5.robot.joints) {
    const FrameIndex parent = m.frameIndex("ur5/" + j.parentLink);
    const FrameIndex child = m.frameIndex("ur5/" + j.childLink);
    if (!withGeometry.count(parent) || !withGeometry.count(child)) continue;
    if (m.frames[parent].parentJoint == m.frames[child].parentJoint) continue;  // rigid
    EXPECT_EQ(acm.verdict(m.frames[parent].name, m.frames[child].name), AcmVerdict::Adjacent)
        << j.parentLink << " - " << j.childLink;
    ++adjacent;
  }
  EXPECT_EQ(adjacent, 6);  // base, shoulder, upper arm, forearm, wrist 1, 2, 3
  EXPECT_EQ(acm.count(AcmVerdict::Adjacent), 6u + 2u);  // + wrist_2 with ee_link and tool0
  EXPECT_GT(acm.count(AcmVerdict::NeverColliding), 0u);

  // Invariant: with a checker that ignores the ACM and the SRDF, pairs the ACM calls
  // NeverColliding do not collide in a separate set of samples -- up to the sampling error
  // the verdict carries by construction (MoveIt's too): a pair colliding with probability p
  // survives 5000 samples with probability (1 - p)^5000. Measured with these seeds: the
  // forearm reaching under the table to its third leg, and box_b against ee_link, collide in
  // 8 of 20,000 further samples (0.04 %), 2 of the 2000 used here. Asserted: below 0.5 %.
  CollisionOptions unfiltered;
  unfiltered.useSrdf = false;
  Checker c(model, unfiltered);
  std::mt19937_64 rng(12345);
  const int samples = 2000;
  int collidingSamples = 0, violatingSamples = 0;
  BodyPairs violating;
  for (int s = 0; s < samples; ++s) {
    const CollisionResult r = c.all(randomConfiguration(m, rng));
    collidingSamples += r.collision;
    bool violated = false;
    for (const auto& [b1, b2] : bodyPairs(r))
      if (acm.verdict(b1, b2) == AcmVerdict::NeverColliding) {
        violating.insert({b1, b2});
        violated = true;
      }
    violatingSamples += violated;
  }
  EXPECT_LE(violatingSamples, samples / 200);
  for (const auto& [b1, b2] : violating) {
    const auto e = acm.find(b1, b2);
    ASSERT_TRUE(e.has_value());
    EXPECT_EQ(e->collisions, 0);
    EXPECT_EQ(e->samples, options.samples);
    std::cout << "[ note     ] NeverColliding pair collided in a further sample: " << b1 << " - "
              << b2 << "\n";
  }
  EXPECT_GT(collidingSamples, 0);  // the samples do exercise self-collisions
}

TEST(RealModelsPr2, NeutralPr2InTheAisleIsFreeAndABaseInACounterHitsTheKitchen) {
  AFFORD_REQUIRE_SHARED_DATA(data);
  Checker c(pr2Kitchen(data));
  const Model& m = *c.model;
  // In the aisle between the island (x >= -2.8) and the sink wall (x <= -4.7), facing +y so
  // that the arms (0.94 m ahead at neutral) point along the aisle.
  Vector q = m.neutralConfiguration();
  setPlanarRoot(m, "pr2", -3.75, -5.5, M_PI / 2, q);
  const CollisionResult free = c.all(q);
  EXPECT_FALSE(free.collision) << free.contacts.front().bodyName1 << " - "
                               << free.contacts.front().bodyName2;

  // The base centred inside the island counter (x = -2.8 .. -2.1, y = -7.2 .. -4.95).
  setPlanarRoot(m, "pr2", -2.4, -6.0, 0.0, q);
  const CollisionResult first = c.first(q);
  ASSERT_TRUE(first.collision);
  ASSERT_EQ(first.contacts.size(), 1u);
  EXPECT_TRUE(startsWith(first.contacts[0].bodyName2, "kitchen/")) << first.contacts[0].bodyName2;
  EXPECT_EQ(first.contacts[0].type, PairType::RobotEnvironment);
  const CollisionResult all = c.all(q);
  ASSERT_TRUE(all.collision);
  for (const auto& contact : all.contacts) {
    EXPECT_TRUE(startsWith(contact.bodyName1, "pr2/")) << contact.bodyName1;
    EXPECT_TRUE(startsWith(contact.bodyName2, "kitchen/")) << contact.bodyName2;
  }
  EXPECT_TRUE(bodyPairs(all).count({"kitchen/counter_top_island_link", "pr2/torso_lift_link"}) ||
              bodyPairs(all).count({"kitchen/counter_side_island_back_link", "pr2/base_link"}))
      << all.contacts.size() << " contacts";
}

TEST(RealModelsPr2, KitchenSrdfDoesNotBreakFilteringAndEnvironmentPairsAreNeverActive) {
  AFFORD_REQUIRE_SHARED_DATA(data);
  const auto model = pr2Kitchen(data);
  const Model& m = *model;
  std::size_t kitchenLines = 0;
  for (const DisabledCollision& d : m.disabledCollisions)
    kitchenLines += startsWith(d.link1, "kitchen/") && startsWith(d.link2, "kitchen/");
  EXPECT_EQ(kitchenLines, 11325u);

  CollisionOptions noSrdf;
  noSrdf.useSrdf = false;
  Checker with(model), without(model, noSrdf);
  const int n = with.cmodel->numGeometries();
  std::vector<int> kitchen;
  for (int g = 0; g < n; ++g)
    if (startsWith(m.collisionGeometries[g].name, "kitchen/")) kitchen.push_back(g);
  EXPECT_GT(kitchen.size(), 140u);
  for (const CollisionPair& p : with.cmodel->activePairs())
    EXPECT_FALSE(startsWith(m.frames[p.body1].name, "kitchen/") &&
                 startsWith(m.frames[p.body2].name, "kitchen/"));
  for (std::size_t a = 0; a < kitchen.size(); ++a)
    for (std::size_t b = a + 1; b < kitchen.size(); ++b)
      EXPECT_NE(with.cmodel->filter(kitchen[a], kitchen[b]), PairFilter::None);
  // The kitchen's lines only name kitchen pairs: robot-environment pairs are the same with and
  // without the SRDF, and so are the robot-environment contacts of sampled configurations.
  const auto robotEnvironment = [](const CollisionModel& cm) {
    std::set<std::pair<int, int>> out;
    for (const CollisionPair& p : cm.activePairs())
      if (p.type == PairType::RobotEnvironment) out.insert({p.geometry1, p.geometry2});
    return out;
  };
  EXPECT_EQ(robotEnvironment(*with.cmodel), robotEnvironment(*without.cmodel));
  EXPECT_EQ(robotEnvironment(*with.cmodel).size(),
            static_cast<std::size_t>(n - static_cast<int>(kitchen.size())) * kitchen.size());
  std::mt19937_64 rng(3);
  int colliding = 0;
  for (int s = 0; s < 200; ++s) {
    const Vector q = randomConfiguration(m, rng);
    const auto envContacts = [](const CollisionResult& r) {
      BodyPairs out;
      for (const auto& c : r.contacts)
        if (c.type == PairType::RobotEnvironment) out.insert({c.bodyName1, c.bodyName2});
      return out;
    };
    const BodyPairs a = envContacts(with.all(q));
    EXPECT_EQ(a, envContacts(without.all(q)));
    colliding += !a.empty();
  }
  EXPECT_GT(colliding, 0);
  EXPECT_LT(colliding, 200);
}

}  // namespace
}  // namespace afford::test
