#include <gtest/gtest.h>

#include "afford/cell/examples.hpp"
#include "afford/planning/collision_filter.hpp"
#include "afford/planning/problem_builder.hpp"
#include "afford/planning/validation.hpp"

namespace afford {
namespace {

struct Fixture {
  std::shared_ptr<const Problem> problem;
  std::unique_ptr<CollisionFilters> filters;
  Fixture() {
    ProblemOptions o;
    o.acm.samples = 200;
    problem = buildProblem(exampleCell("pick-place"), ImportOptions(), o);
    filters = std::make_unique<CollisionFilters>(*problem->graph, *problem->collision);
  }
  // Whether some active pair between the two bodies is skipped by `mask` (and one exists).
  std::optional<bool> skipped(const std::vector<char>& mask, const std::string& a,
                              const std::string& b) const {
    const Model& m = *problem->model;
    const FrameIndex fa = m.frameIndex(a), fb = m.frameIndex(b);
    std::optional<bool> out;
    const auto& pairs = problem->collision->activePairs();
    for (std::size_t k = 0; k < pairs.size(); ++k) {
      const bool match = (pairs[k].body1 == fa && pairs[k].body2 == fb) ||
                         (pairs[k].body1 == fb && pairs[k].body2 == fa);
      if (match) out = out.value_or(true) && mask[k];
    }
    return out;
  }
};

TEST(CollisionFilters, RestingContactsAndRigidPairsAreSkippedMovingOnesChecked) {
  const Fixture f;
  const Graph& g = *f.problem->graph;
  const StateIndex free = *g.findState("free");
  const auto& inFree = f.filters->state(free);
  EXPECT_EQ(f.skipped(inFree, "box/base_link", "table/table_link"), true);
  EXPECT_EQ(f.skipped(inFree, "arm/forearm_link", "table/table_link"), false);
  EXPECT_EQ(f.skipped(inFree, "arm/forearm_link", "box/base_link"), false);

  const StateIndex holding = *g.findState("arm/gripper grasps box/top");
  const auto& inHolding = f.filters->state(holding);
  // Carried in the air: the box is checked against the table, not against the hand.
  EXPECT_EQ(f.skipped(inHolding, "box/base_link", "table/table_link"), false);
  EXPECT_EQ(f.skipped(inHolding, "box/base_link", "arm/left_finger_link"), true);
  EXPECT_EQ(f.skipped(inHolding, "arm/forearm_link", "box/base_link"), false);

  // The lift edge of the grasp chain leaves the table by design.
  const auto chain = g.findChain("arm/gripper > box/top | f");
  ASSERT_TRUE(chain.has_value());
  const WaypointChain& c = g.chain(*chain);
  ASSERT_EQ(c.edges.size(), 4u);
  const auto& lift = f.filters->transition(c.edges[2]);
  EXPECT_EQ(f.skipped(lift, "box/base_link", "table/table_link"), true);
  EXPECT_EQ(f.skipped(lift, "arm/forearm_link", "table/table_link"), false);
  // Preplace (held, lifted above the table) to holding: the box is in the air at both ends.
  const auto& up = f.filters->transition(c.edges[3]);
  EXPECT_EQ(f.skipped(up, "box/base_link", "table/table_link"), false);
  const auto& inPreplace = f.filters->state(c.states[3]);
  EXPECT_EQ(f.skipped(inPreplace, "box/base_link", "table/table_link"), false);
  // The transfer loop carries it: checked.
  for (TransitionIndex t : g.outgoing(holding)) {
    if (!g.transition(t).isLoop()) continue;
    EXPECT_EQ(f.skipped(f.filters->transition(t), "box/base_link", "table/table_link"), false);
  }
}

TEST(CollisionFilters, TheStartIsValidInItsStateButNotWithEveryPairChecked) {
  const Fixture f;
  ValidationModel vm(f.problem->collision);
  ValidationData vd(vm);
  ConfigurationValidationResult r;
  // The box stands on the table: touching, which a plain check calls a collision.
  EXPECT_FALSE(validateConfiguration(vm, vd, f.problem->initial, r));
  const StateIndex s = *f.problem->graph->stateOf(f.problem->initial, 1e-6, false);
  EXPECT_TRUE(validateConfiguration(vm, vd, f.problem->initial, r, 1e-9, &f.filters->state(s)))
      << r.message;
}

TEST(CollisionFilters, WrongMaskSizeIsRefused) {
  const Fixture f;
  ValidationModel vm(f.problem->collision);
  ValidationData vd(vm);
  const std::vector<char> wrong(3, 0);
  CollisionRequest req;
  req.ignoredPairs = &wrong;
  CollisionResult res;
  Data data(*f.problem->model);
  EXPECT_THROW(checkCollision(*f.problem->collision, vd.collision, *f.problem->model, data,
                              f.problem->initial, req, res),
               std::invalid_argument);
}

}  // namespace
}  // namespace afford
