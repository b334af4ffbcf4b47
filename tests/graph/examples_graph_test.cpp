// The constraint graphs of the built-in examples: their sizes (grasp states by the formula
// Σ_m C(n_h, m)·n_g!/(n_g − m)!, waypoint states per chain, transitions), a few expected names,
// and their DOT export (parsed back with cgraph, one node per state, labelled with its name).
#include <graphviz/cgraph.h>
#include <gtest/gtest.h>

#include <random>
#include <set>

#include "afford/cell/examples.hpp"
#include "afford/constraints/continuity.hpp"
#include "afford/constraints/functions.hpp"
#include "afford/graph/export.hpp"
#include "afford/graph/graph.hpp"
#include "afford/io/urdf.hpp"
#include "afford/model/configuration.hpp"
#include "afford/planning/problem_builder.hpp"

namespace afford {
namespace {

struct ExpectedGraph {
  const char* example;
  int grippers, handles;
  int graspStates;
  std::size_t states, transitions, chains;
  std::vector<std::string> stateNames, transitionNames;
};

// Waypoint states: a placed object liftable by the gripper gives 3 per grasp chain (pregrasp,
// grasp-while-placed, preplace), an object held by another gripper or locked gives 1. Each
// chain has that many + 1 edges, run forward (grasp) and backward (release). Transitions: one
// loop per grasp state, the chain edges, and one release level set per release onto a support
// (no grasp level sets: every handle of the examples constrains all six DoF).
const std::vector<ExpectedGraph>& expected() {
  static const std::vector<ExpectedGraph> e = {
      // 1 gripper × 6 handles: 7 grasp states, 6 chains of 3 waypoints, 7 + 6·8 + 6 transitions.
      {"pick-place",
       1,
       6,
       7,
       25,
       61,
       12,
       {"free", "arm/gripper grasps box/top", "arm/gripper grasps box/side_y_plus",
        "pregrasp arm/gripper > box/top | f", "grasp-while-placed arm/gripper > box/top | f",
        "preplace arm/gripper > box/top | f"},
       {"loop | f", "loop | arm/gripper grasps box/top", "arm/gripper > box/top | f #01",
        "arm/gripper > box/top | f #34", "arm/gripper < box/top | arm/gripper grasps box/top #10",
        "arm/gripper < box/top | arm/gripper grasps box/top | ls"}},
      // 1 × 12: 13 grasp states, 12 chains of 3 waypoints.
      {"swap",
       1,
       12,
       13,
       49,
       121,
       24,
       {"free", "arm/gripper grasps box_a/top", "arm/gripper grasps box_b/top",
        "preplace arm/gripper > box_b/top | f"},
       {"loop | arm/gripper grasps box_a/top", "arm/gripper > box_b/top | f #12"}},
      // 1 × 2: 3 grasp states, 2 chains of 3 waypoints.
      {"flip",
       1,
       2,
       3,
       9,
       21,
       4,
       {"free", "arm/gripper grasps block/top", "arm/gripper grasps block/bottom",
        "grasp-while-placed arm/gripper > block/bottom | f"},
       {"loop | arm/gripper grasps block/bottom",
        "arm/gripper < block/top | arm/gripper grasps block/top | ls"}},
      // flip with free grasp angles: the same states, and a grasp level set per handle.
      {"flip-crossed",
       1,
       2,
       3,
       9,
       23,
       4,
       {"free", "arm/gripper grasps block/top", "arm/gripper grasps block/bottom"},
       {"arm/gripper > block/top | f | ls", "arm/gripper > block/bottom | f | ls",
        "arm/gripper < block/top | arm/gripper grasps block/top | ls"}},
      // 1 × 1 on a locked drawer: 2 grasp states, one chain through a pregrasp only, no level
      // set (the drawer is not placed).
      {"drawer",
       1,
       1,
       2,
       3,
       6,
       2,
       {"free", "arm/gripper grasps cabinet/front", "pregrasp arm/gripper > cabinet/front | f"},
       {"loop | f", "loop | arm/gripper grasps cabinet/front",
        "arm/gripper > cabinet/front | f #01", "arm/gripper > cabinet/front | f #12"}},
      // 2 × 2: 1 + 2·2 + 2 = 7 grasp states; 4 chains from free (3 waypoints each), 4 chains
      // from one grasp to two (the bar is held: 1 waypoint each); 4 release level sets.
      {"handover",
       2,
       2,
       7,
       23,
       59,
       16,
       {"free", "left_arm/gripper grasps bar/end_a",
        "left_arm/gripper grasps bar/end_b, right_arm/gripper grasps bar/end_a",
        "left_arm/gripper grasps bar/end_a, right_arm/gripper grasps bar/end_b"},
       {"loop | left_arm/gripper grasps bar/end_b, right_arm/gripper grasps bar/end_a"}},
      // 1 × 8: 9 grasp states, 8 chains of 3 waypoints.
      {"stack",
       1,
       8,
       9,
       33,
       81,
       16,
       {"free", "arm/gripper grasps cube_a/top", "arm/gripper grasps cube_d/top_crossed"},
       {"loop | arm/gripper grasps cube_c/top"}},
  };
  // hold-above is pick-place's cell with its goal in a grasp state: the same graph.
  static const std::vector<ExpectedGraph> all = [] {
    std::vector<ExpectedGraph> out = e;
    ExpectedGraph hold = out.front();
    hold.example = "hold-above";
    out.push_back(hold);
    return out;
  }();
  return all;
}

/// Σ_m C(n_h, m) n_g! / (n_g − m)!
int graspStateFormula(int ng, int nh) {
  int total = 0;
  for (int m = 0; m <= std::min(ng, nh); ++m) {
    double c = 1.0, arrangements = 1.0;
    for (int k = 0; k < m; ++k) {
      c = c * (nh - k) / (k + 1);
      arrangements *= ng - k;
    }
    total += static_cast<int>(c * arrangements + 0.5);
  }
  return total;
}

std::shared_ptr<const Graph> exampleGraph(const std::string& name) {
  ProblemOptions o;
  o.computeAcm = false;
  return buildProblem(exampleCell(name), ImportOptions(), o)->graph;
}

TEST(ExampleGraphs, EveryExampleIsCovered) {
  std::set<std::string> covered;
  for (const ExpectedGraph& e : expected()) covered.insert(e.example);
  for (const ExampleInfo& info : listExamples()) EXPECT_TRUE(covered.count(info.name)) << info.name;
}

TEST(ExampleGraphs, SizesAndNamesMatchTheFactory) {
  for (const ExpectedGraph& e : expected()) {
    SCOPED_TRACE(e.example);
    const auto graph = exampleGraph(e.example);
    const Model& model = graph->model();
    ASSERT_EQ(static_cast<int>(model.grippers.size()), e.grippers);
    ASSERT_EQ(static_cast<int>(model.handles.size()), e.handles);
    EXPECT_EQ(graspStateFormula(e.grippers, e.handles), e.graspStates);
    EXPECT_EQ(graph->numberOfGraspStates(), e.graspStates);
    EXPECT_EQ(graph->states().size(), e.states);
    EXPECT_EQ(graph->transitions().size(), e.transitions);
    EXPECT_EQ(graph->chains().size(), e.chains);
    for (const std::string& s : e.stateNames) EXPECT_TRUE(graph->findState(s)) << s;
    for (const std::string& t : e.transitionNames) EXPECT_TRUE(graph->findTransition(t)) << t;
    // One loop per grasp state, none on waypoint states; every state is entered and left.
    std::vector<int> in(graph->states().size()), out(graph->states().size());
    int loops = 0;
    for (const Transition& t : graph->transitions()) {
      ++out[t.from];
      ++in[t.to];
      if (t.isLoop()) {
        ++loops;
        EXPECT_FALSE(graph->state(t.from).isWaypoint()) << t.name;
      }
    }
    EXPECT_EQ(loops, e.graspStates);
    for (std::size_t s = 0; s < graph->states().size(); ++s) {
      EXPECT_GT(in[s], 0) << graph->state(static_cast<int>(s)).name;
      EXPECT_GT(out[s], 0) << graph->state(static_cast<int>(s)).name;
    }
  }
}

TEST(ExampleGraphs, DotNamesEveryState) {
  for (const ExpectedGraph& e : expected()) {
    SCOPED_TRACE(e.example);
    const auto graph = exampleGraph(e.example);
    const std::string dot = toDot(*graph);
    ASSERT_FALSE(dot.empty());
    EXPECT_EQ(dot.rfind("digraph", 0), 0u);
    Agraph_t* g = agmemread(dot.c_str());
    ASSERT_NE(g, nullptr) << dot;
    EXPECT_EQ(agnnodes(g), static_cast<int>(graph->states().size()));
    EXPECT_EQ(agnedges(g), static_cast<int>(graph->transitions().size()));
    std::set<std::string> labels;
    for (Agnode_t* n = agfstnode(g); n; n = agnxtnode(g, n))
      labels.insert(agget(n, const_cast<char*>("label")));
    agclose(g);
    for (const State& s : graph->states()) EXPECT_TRUE(labels.count(s.name)) << s.name;
  }
}

}  // namespace
}  // namespace afford

namespace afford {

// --- resting objects locked (lockRestingObjects, RestingObjects::Locked) ----------------------

namespace {

int countPlacementFunctions(const Solver& solver) {
  int n = 0;
  for (const auto& c : solver.implicitConstraints())
    if (dynamic_cast<const ContactPlacement*>(c->function().get())) ++n;
  return n;
}

std::shared_ptr<const Problem> exampleProblem(const std::string& name) {
  ProblemOptions o;
  o.computeAcm = false;
  return buildProblem(exampleCell(name), ImportOptions(), o);
}

/// stack's start with the cubes in the goal's tower: a on the table, b on a, c on b, d on c.
Vector stackTower(const Problem& problem) {
  const Model& model = *problem.model;
  Vector q = problem.initial;
  for (const auto& [joint, values] : exampleCell("stack").goalJointValues)
    setJointConfiguration(model, model.jointIndex(joint), values, q);
  return q;
}

}  // namespace

TEST(RestingObjects, TransitLocksEveryCubeOfTheStackAndKeepsTheSolutions) {
  const auto problem = exampleProblem("stack");
  const Graph& graph = *problem->graph;
  const Model& model = graph.model();
  const auto transit = graph.findTransition("loop | f");
  ASSERT_TRUE(transit);
  const Vector& q0 = problem->initial;
  const Solver full = graph.pathSolver(*transit, &q0);
  const Solver locked = graph.pathSolver(*transit, &q0, SolverOptions(), RestingObjects::Locked);
  EXPECT_EQ(countPlacementFunctions(full), 8);  // placement and complement of four cubes
  EXPECT_EQ(countPlacementFunctions(locked), 0);
  EXPECT_EQ(locked.explicitConstraints().size(), 4u);
  EXPECT_EQ(locked.reducedSize(), full.reducedSize() - 24);
  // Projections of random configurations: the locked solver's answers satisfy the graph's
  // constraints with the cubes exactly where they were.
  std::mt19937_64 rng(7);
  SolverData fd(full), ld(locked);
  for (int k = 0; k < 20; ++k) {
    Vector q = randomConfiguration(model, rng);
    ASSERT_TRUE(locked.solve(ld, q).converged());
    EXPECT_LE(full.errorNorm(fd, q), 1e-8);
    for (const char* cube : {"cube_a", "cube_b", "cube_c", "cube_d"}) {
      const Joint& j = model.joints[model.jointIndex(std::string(cube) + "/root_joint")];
      EXPECT_LE((q.segment(j.idxQ, j.nq) - q0.segment(j.idxQ, j.nq)).norm(), 1e-12) << cube;
    }
  }
}

TEST(RestingObjects, ACubeOnAHeldCubeIsNotLockedButOneOnARestingCubeIs) {
  const auto problem = exampleProblem("stack");
  const Graph& graph = *problem->graph;
  const Model& model = graph.model();
  const Vector q = stackTower(*problem);
  const auto transit = graph.findTransition("loop | f");
  ASSERT_TRUE(transit);
  const ConstraintSet all =
      lockRestingObjects(model, graph.transition(*transit).pathConstraints, q);
  // The four are locked: a on the table, and b, c, d through the supports they select (a
  // cube between two others may select the one above, see lockRestingObjects).
  EXPECT_EQ(all.explicitConstraints.size(), 4u);
  // Holding cube_a (the grasp is explicit): b, c, d rest on a moving support; nothing locks.
  const auto hold = graph.findTransition("loop | arm/gripper grasps cube_a/top");
  ASSERT_TRUE(hold);
  const ConstraintSet held = lockRestingObjects(model, graph.transition(*hold).pathConstraints, q);
  for (const auto& x : held.explicitConstraints)
    EXPECT_EQ(dynamic_cast<const ExplicitLockedJoint*>(x.get()), nullptr) << x->name();
  // A cube lifted off its support is not at rest.
  Vector lifted = q;
  lifted[model.joints[model.jointIndex("cube_d/root_joint")].idxQ + 2] += 0.01;
  const ConstraintSet three =
      lockRestingObjects(model, graph.transition(*transit).pathConstraints, lifted);
  EXPECT_EQ(three.explicitConstraints.size(), 3u);
  EXPECT_THROW(lockRestingObjects(model, graph.transition(*transit).pathConstraints, Vector(3)),
               std::invalid_argument);
}

// The lift of a cube on `stack` (grasp-while-placed -> preplace) has a placement complement
// whose ContactPlacement chooses among seven support polygons; finite differences across a
// switch of polygon pair made M ≈ 2·10⁵, so the progressive projector's steps were ~10 µm
// and no lift ever completed. The estimate leaves such directions out.
TEST(HessianBound, PolygonPairSwitchesDoNotInflateTheEstimate) {
  const auto problem = exampleProblem("stack");
  const Graph& graph = *problem->graph;
  const auto lift = graph.findTransition("arm/gripper > cube_a/top | f #23");
  ASSERT_TRUE(lift);
  const Solver solver = graph.pathSolver(*lift);
  SolverData data(solver);
  std::mt19937_64 rng(5);
  HessianBoundOptions o;
  o.samples = 40;
  const double m = estimateHessianBound(solver, data, rng, o);
  EXPECT_LT(m, 100.0);
  // The same estimate on the transit, which has no switch near its samples, stays of the same
  // order: the filter only removes quotients that do not converge.
  const auto transit = graph.findTransition("loop | f");
  ASSERT_TRUE(transit);
  const Solver ts = graph.pathSolver(*transit);
  SolverData td(ts);
  EXPECT_GT(estimateHessianBound(ts, td, rng, o), 0.1);
}

// The leaf of a placement names the support surface. The same (x, y, θ) exist on the table and
// on cube_a's top face; without the surface row, a level-set release "cube_b on cube_a at the
// tower's values" converged onto the table's centre about as often as onto cube_a.
TEST(PlacementLeaves, TheSupportSurfaceIsPartOfTheLeaf) {
  const auto problem = exampleProblem("stack");
  const Graph& graph = *problem->graph;
  const Model& model = graph.model();
  const Vector tower = stackTower(*problem);
  const auto free = graph.findState("free");
  ASSERT_TRUE(free);
  // cube_b's placement and complement, as the free state states them.
  ConstraintSet cubeB;
  for (const auto& c : graph.state(*free).constraints.implicitConstraints)
    if (c->name().find("cube_b") != std::string::npos &&
        dynamic_cast<const ContactPlacement*>(c->function().get()))
      cubeB.add(c);
  ASSERT_EQ(cubeB.implicitConstraints.size(), 1u);  // the placement; its leaf:
  const ConstraintSet& leafSet = graph.state(*free).parametrization;
  ImplicitPtr complement;
  for (const auto& c : leafSet.implicitConstraints)
    if (c->name().find("cube_b") != std::string::npos) complement = c;
  ASSERT_TRUE(complement);
  const ImplicitPtr placement = cubeB.implicitConstraints[0];
  cubeB.add(complement);
  ASSERT_EQ(complement->dimension(), 4);  // x, y, θ, surface
  Data data(model);
  const Vector onCube = complement->rightHandSideFromConfiguration(model, data, tower);
  const Vector onTable = complement->rightHandSideFromConfiguration(model, data, problem->initial);
  const auto& f = dynamic_cast<const ContactPlacement&>(*complement->function());
  // The tower's surface value is a pair (bottom face, a support surface other than the table's).
  const double surfaceOnCube = onCube[onCube.size() - 1],
               surfaceOnTable = onTable[onTable.size() - 1];
  EXPECT_EQ(surfaceOnCube, std::round(surfaceOnCube));
  EXPECT_NE(surfaceOnCube, surfaceOnTable);
  forwardKinematics(model, data, tower);
  const auto [o, s] = f.selectPair(data);
  EXPECT_EQ(surfaceOnCube, f.surfacePair(o, s));
  EXPECT_THROW(f.surfacePair(o, 1000), std::out_of_range);

  Solver solver(problem->model,
                ConstraintSet::merged(cubeB, lockedJoint(model, "cube_a/root_joint")));
  solver.setRightHandSideFromConfiguration(tower);
  SolverData sd(solver);
  // From cube_b on the table (its start), "on cube_a at the tower's values" is out of reach: the
  // solve fails and names the surface row.
  Vector q = problem->initial;
  const SolverResult far = solver.solve(sd, q);
  EXPECT_FALSE(far.converged());
  bool namesSurface = false;
  for (const ViolatedRow& v : far.violated) namesSurface = namesSurface || v.row == "surface";
  EXPECT_TRUE(namesSurface);
  // From above cube_a (locked in the tower), a centimetre off, it converges onto the tower's
  // pose.
  const Joint& jb = model.joints[model.jointIndex("cube_b/root_joint")];
  q = tower;
  q[jb.idxQ] += 0.01;
  q[jb.idxQ + 2] += 0.005;
  ASSERT_TRUE(solver.solve(sd, q).converged());
  EXPECT_LE((q.segment(jb.idxQ, 3) - tower.segment(jb.idxQ, 3)).norm(), 1e-6);
  // The discrete row at its value is inactive: the smallest singular value is that of the
  // placement and (x, y, θ) alone.
  ConstraintSet threeRows;
  threeRows.add(placement);
  threeRows.add(std::make_shared<ImplicitConstraint>(
      complement->function(),
      std::vector<int>{ContactPlacement::kTx, ContactPlacement::kTy, ContactPlacement::kRz},
      std::vector<Comparison>{Comparison::Equality}));
  Solver legacy(problem->model,
                ConstraintSet::merged(threeRows, lockedJoint(model, "cube_a/root_joint")));
  legacy.setRightHandSideFromConfiguration(tower);
  SolverData ld(legacy);
  EXPECT_NEAR(solver.smallestSingularValue(sd, tower), legacy.smallestSingularValue(ld, tower),
              1e-12);
  EXPECT_GT(solver.smallestSingularValue(sd, tower), 1e-3);
}

}  // namespace afford
