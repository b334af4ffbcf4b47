// Conformance of docs/examples/pr2-two-hand.yaml and romeo-placard.yaml with HPP's scripts
// (../shared/data/hpp_benchmark): both import, build their problem (initial and goal projected
// onto their states within the files' tolerance), and their graphs have the size HPP's
// constraint graph factory gives for the same grippers, handles, supports and rules.
//
// HPP's counts, from its Python factory (ConstraintGraphFactory, hpp-manipulation-corba):
// a state per grasp assignment the rules allow; between two allowed states that differ by one
// grasp, a waypoint edge each way whose waypoint states are the pregrasp, plus the
// grasp-while-placed ("intersec") and preplace states when the object is placed in the state
// without the grasp (none when another gripper already holds it); k waypoints make k + 1
// inner edges each way; a loop per state. HPP counts the waypoint edges themselves as edges.
// Afford's graph has the same states; its chains are HPP's waypoint edges and its chain edges
// HPP's inner edges. Afford's level-set transitions are extra (HPP's Python factory makes
// none), so they are left out of the comparison.
//   pr2-two-hand: 2 grippers, 2 handles on one placed box, all allowed: grasp states free,
//     4 single, 2 double = 7. From free, 4 grasps of the placed box: 3 waypoints each (12
//     states), 2 waypoint edges + 2 x 4 inner edges = 10 edges each. From a single grasp, the
//     other gripper on the other handle (4 transitions, box held): 1 waypoint (4 states),
//     2 + 2 x 2 = 6 edges each. States 7 + 12 + 4 = 23; edges 7 loops + 40 + 24 = 71.
//   romeo-placard: the rules allow (l_hand: low), (r_hand: high) and both, not free: 3 grasp
//     states; 2 transitions add the second hand to a held placard: 1 waypoint each. States
//     3 + 2 = 5; edges 3 loops + 2 x 6 = 15.
#include <gtest/gtest.h>

#include <iostream>

#include "afford/constraints/balance.hpp"
#include "afford/constraints/continuity.hpp"
#include "afford/graph/grasp_state.hpp"
#include "afford/planning/path.hpp"
#include "afford/planning/problem_builder.hpp"
#include "afford/scene/scene_file.hpp"
#include "test_support.hpp"

namespace afford {
namespace {

struct GraphCounts {
  int graspStates = 0, states = 0, hppEdges = 0;
};

GraphCounts countsOf(const Graph& g) {
  GraphCounts c;
  c.graspStates = g.numberOfGraspStates();
  c.states = static_cast<int>(g.states().size());
  for (const Transition& t : g.transitions())
    if (!t.isLevelSet()) ++c.hppEdges;
  c.hppEdges += static_cast<int>(g.chains().size());
  return c;
}

std::shared_ptr<const Problem> exampleProblem(const std::filesystem::path& data,
                                              const std::string& file) {
  SceneOptions options;
  options.packageRoots = {data};
  options.useRosPackagePath = false;
  const SceneFile scene =
      loadSceneFile(std::filesystem::path(AFFORD_SOURCE_DIR) / "docs/examples" / file, options);
  for (const auto& w : scene.warnings) std::cout << "warning: " << w << "\n";
  ProblemOptions o;
  o.computeAcm = false;  // the graph and the projections do not depend on it
  ImportOptions none;
  none.useRosPackagePath = false;
  return buildProblem(scene.cell, none, o);
}

TEST(HppExamples, Pr2TwoHandHasHppsGraphAndItsStartAndGoal) {
  AFFORD_REQUIRE_SHARED_DATA(data);
  const auto problem = exampleProblem(data, "pr2-two-hand.yaml");
  const Graph& g = *problem->graph;
  const GraphCounts c = countsOf(g);
  std::cout << "pr2-two-hand: " << c.graspStates << " grasp states, " << c.states << " states, "
            << g.transitions().size() << " transitions (" << c.hppEdges
            << " edges as HPP counts them), " << g.chains().size() << " chains\n";
  EXPECT_EQ(c.graspStates, 7);
  EXPECT_EQ(c.states, 23);
  EXPECT_EQ(c.hppEdges, 71);
  EXPECT_EQ(g.stateOf(problem->initial, 1e-6, false), graspStateOf(g, {}));
  ASSERT_EQ(problem->goalConfigurations.size(), 1u);
  EXPECT_EQ(g.stateOf(problem->goalConfigurations[0], 1e-6, false), graspStateOf(g, {}));
  EXPECT_EQ(problem->lockedJointValues.size(), 7u);
  EXPECT_EQ(problem->projection.errorThreshold, 1e-3);
  EXPECT_EQ(problem->projection.maxIterations, 40);
}

TEST(HppExamples, RomeoPlacardHasHppsGraphAndStartsAndEndsHoldingThePlacard) {
  AFFORD_REQUIRE_SHARED_DATA(data);
  const auto problem = exampleProblem(data, "romeo-placard.yaml");
  const Graph& g = *problem->graph;
  const GraphCounts c = countsOf(g);
  std::cout << "romeo-placard: " << c.graspStates << " grasp states, " << c.states << " states, "
            << g.transitions().size() << " transitions (" << c.hppEdges
            << " edges as HPP counts them), " << g.chains().size() << " chains; initial moved "
            << problem->initialProjectionDistance << ", goal moved "
            << problem->goalProjectionDistance << "\n";
  EXPECT_EQ(c.graspStates, 3);
  EXPECT_EQ(c.states, 5);
  EXPECT_EQ(c.hppEdges, 15);
  EXPECT_FALSE(g.findState("free").has_value());
  const StateIndex held = graspStateOf(g, {{"romeo/l_hand", "placard/low"}});
  EXPECT_EQ(g.state(held).name, "romeo/l_hand grasps placard/low");
  // The balance is a constraint of every state; the hands are the only joints locked.
  for (const State& s : g.states()) {
    int balance = 0;
    for (const ImplicitPtr& c : s.constraints.implicitConstraints)
      balance += c->name().rfind("romeo/balance/", 0) == 0;
    EXPECT_EQ(balance, 3) << s.name;
  }
  EXPECT_EQ(problem->lockedJointValues.size(), 2u);
  // Projected with the script's threshold 2e-4: classified with that tolerance.
  const double tolerance = problem->projection.errorThreshold;
  EXPECT_EQ(problem->projection.errorThreshold, 2e-4);
  EXPECT_EQ(g.stateOf(problem->initial, tolerance, false), held);
  ASSERT_EQ(problem->goalConfigurations.size(), 1u);
  EXPECT_EQ(g.stateOf(problem->goalConfigurations[0], tolerance, false), held);
  // Start and goal differ by the placard's half turn about the handle axis: two leaves of the
  // grasp's free rotation, joined only by passing the placard to the other hand.
  const Model& m = *problem->model;
  const Joint& placard = m.joints[m.jointIndex("placard/root_joint")];
  EXPECT_GT((problem->initial.segment(placard.idxQ + 3, 4) -
             problem->goalConfigurations[0].segment(placard.idxQ + 3, 4))
                .norm(),
            0.5);
}

// Every configuration of a constrained motion of Romeo holding the placard keeps the centre of
// mass within 1 mm of its reference in the left ankle frame, and both feet within 1 mm of their
// reference. The motion is the loop transition of the initial state towards arm, trunk and head
// targets, projected progressively (with continuity certified) and sampled every 5 mm; the
// mrrt solution of the whole problem is measured by `afford solve` (docs/examples) instead, as
// it takes longer than a unit test may.
TEST(HppExamples, RomeoPlacardMotionsKeepTheCentreOfMassAboveTheFeet) {
  AFFORD_REQUIRE_SHARED_DATA(data);
  const auto problem = exampleProblem(data, "romeo-placard.yaml");
  const Graph& g = *problem->graph;
  const Model& m = *problem->model;
  const StateIndex held = graspStateOf(g, {{"romeo/l_hand", "placard/low"}});
  const auto loop = g.findTransition("loop | " + g.state(held).name);
  ASSERT_TRUE(loop.has_value());
  // The reference the balance was built from: the cell's initial configuration as given.
  const auto selection = std::make_shared<const MassSelection>(
      MassSelection::ofSubtrees(m, {m.jointIndex("romeo/root_joint")}));
  const JointIndex left = m.jointIndex("romeo/LAnkleRoll"),
                   right = m.jointIndex("romeo/RAnkleRoll");
  Data d(m);
  forwardKinematics(m, d, problem->initial);
  const SE3 left0 = d.oMi[left], right0 = d.oMi[right];
  const Vector3 com0 = left0.actInv(centerOfMass(m, d, *selection));
  const auto check = [&](const Vector& q, const std::string& where) {
    forwardKinematics(m, d, q);
    EXPECT_LT((d.oMi[left].actInv(centerOfMass(m, d, *selection)) - com0).norm(), 1e-3) << where;
    EXPECT_LT((d.oMi[left].t - left0.t).norm(), 1e-3) << where;
    EXPECT_LT((d.oMi[right].t - right0.t).norm(), 1e-3) << where;
    EXPECT_LT(log3(left0.R.transpose() * d.oMi[left].R).norm(), 1e-3) << where;
  };
  check(problem->initial, "initial");
  check(problem->goalConfigurations[0], "goal");

  const Solver solver = g.pathSolver(*loop, &problem->initial, problem->projection);
  SolverData sd(solver);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-0.25, 0.25);
  int motions = 0;
  for (int attempt = 0; attempt < 6; ++attempt) {
    Vector target = problem->initial;
    for (const char* joint : {"TrunkYaw", "RShoulderPitch", "RShoulderYaw", "RElbowRoll",
                              "LShoulderPitch", "LElbowRoll", "NeckYaw", "HeadPitch"})
      target[m.joints[m.jointIndex(std::string("romeo/") + joint)].idxQ] += u(rng);
    if (!solver.solve(sd, target).converged()) continue;
    ProjectorOptions po;
    po.hessianBound = 10.0;
    const ProjectedPath projected = projectProgressive(solver, sd, problem->initial, target, po);
    const auto path = ConstrainedPath::fromProjection(solver, projected, *loop);
    if (!path || path->length() < 0.05) continue;
    ++motions;
    const int samples = static_cast<int>(path->length() / 0.005) + 1;
    Vector q;
    for (int k = 0; k <= samples; ++k) {
      const double t = path->length() * k / samples;
      ASSERT_TRUE(path->eval(t, q));
      check(q, "motion " + std::to_string(attempt) + " at t = " + std::to_string(t));
    }
  }
  EXPECT_GE(motions, 3);
}

}  // namespace
}  // namespace afford
