// Constraint graph: generation from annotations (counts, rules, names), classification of
// configurations, leaf parameters, level sets and exports.
#include <graphviz/cgraph.h>
#include <gtest/gtest.h>

#include <random>

#include "afford/graph/export.hpp"
#include "afford/graph/factory.hpp"
#include "test_support.hpp"
#include "ur5_model.hpp"

namespace afford {
namespace {

using test::boxDescription;
using test::boxSemantics;

// ---------------------------------------------------------------------------------------------
// Models

/// A UR5 with `ng` grippers on its flange (gripper0 ...), `nh` free boxes (box0 ...) each with
/// one handle, and the table.
std::shared_ptr<const Model> countModel(int ng, int nh) {
  ModelBuilder b;
  SemanticDescription arm = test::ur5Semantics();
  const GripperAnnotation g = arm.grippers.front();
  arm.grippers.clear();
  for (int i = 0; i < ng; ++i) {
    GripperAnnotation gi = g;
    gi.name = "gripper" + std::to_string(i);
    arm.grippers.push_back(gi);
  }
  b.add("ur5", test::ur5Description(), &arm);
  for (int i = 0; i < nh; ++i) {
    const SemanticDescription s = boxSemantics();
    PartOptions o;
    o.kind = PartKind::Object;
    o.rootJoint = JointType::Floating;
    o.rootLower = Vector3::Constant(-1.5);
    o.rootUpper = Vector3::Constant(1.5);
    b.add("box" + std::to_string(i), boxDescription(), &s, o);
  }
  const SemanticDescription t = test::tableSemantics();
  PartOptions env;
  env.kind = PartKind::Environment;
  b.add("table", test::tableDescription(), &t, env);
  return b.build();
}

/// arm (UR5, gripper arm/gripper) + box (full-mask handle on top, bottom and top contacts, a
/// magnet gripper box/magnet on its +x face, approaching along +x) + box2 (top handle free about
/// its z: the grasp parameter is the rotation about the vertical; a full-mask side handle on its
/// -x face for the magnet) + table. Rules keep the magnet on the side handle and the arm on the
/// top handles.
std::shared_ptr<const Model> magnetModel() {
  ModelBuilder b;
  const SemanticDescription arm = test::ur5Semantics();
  b.add("arm", test::ur5Description(), &arm);
  PartOptions o;
  o.kind = PartKind::Object;
  o.rootJoint = JointType::Floating;
  o.rootLower = Vector3::Constant(-1.5);
  o.rootUpper = Vector3::Constant(1.5);
  const double size = 0.08, e = size / 2;
  SemanticDescription box = boxSemantics(size);
  GripperAnnotation magnet;
  magnet.name = "magnet";
  magnet.link = "base_link";
  magnet.position = SE3::translation(Vector3(e, 0, 0));
  magnet.clearance = 0.02;
  box.grippers.push_back(magnet);
  ContactAnnotation top = box.contacts.front();
  top.name = "top";
  top.points = {{-e, -e, e}, {e, -e, e}, {e, e, e}, {-e, e, e}};
  box.contacts.push_back(top);
  b.add("box", boxDescription(size), &box, o);
  SemanticDescription box2 = boxSemantics(size);
  box2.handles.front().mask = {true, true, true, true, true, false};
  HandleAnnotation side = box2.handles.front();
  side.name = "side";
  side.mask = {true, true, true, true, true, true};
  side.position = SE3::translation(Vector3(-e, 0, 0));
  side.clearance = 0.02;
  box2.handles.push_back(side);
  b.add("box2", boxDescription(size), &box2, o);
  const SemanticDescription t = test::tableSemantics();
  PartOptions env;
  env.kind = PartKind::Environment;
  b.add("table", test::tableDescription(), &t, env);
  return b.build();
}

GraphOptions magnetOptions() {
  GraphOptions o;
  o.rules = {
      {"box/magnet", "box2/side", true}, {"box/magnet", ".*", false}, {".*", ".*/side", false}};
  return o;
}

double expectedStates(int ng, int nh) {
  // sum_m C(nh, m) ng! / (ng - m)!
  double total = 0;
  for (int m = 0; m <= std::min(ng, nh); ++m) {
    double c = 1, p = 1;
    for (int i = 0; i < m; ++i) {
      c = c * (nh - i) / (i + 1);
      p *= ng - i;
    }
    total += c * p;
  }
  return total;
}

/// Robot joints uniform; object roots near the table top, nearly upright, any yaw.
Vector sampleNearTable(const Model& model, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1, 1);
  Vector q = model.neutralConfiguration();
  for (const Part& part : model.parts) {
    for (JointIndex j : part.joints) {
      const Joint& joint = model.joints[j];
      if (part.kind == PartKind::Robot && joint.nq == 1) {
        q[joint.idxQ] = M_PI * u(rng);
      } else if (joint.type == JointType::Floating) {
        q.segment<3>(joint.idxQ) = Vector3(0.55 + 0.3 * u(rng), 0.35 * u(rng), 0.1 + 0.1 * u(rng));
        const Matrix3 R =
            exp3(Vector3(0, 0, M_PI * u(rng))) * exp3(Vector3(0.2 * u(rng), 0.2 * u(rng), 0));
        const Eigen::Quaterniond quat(R);
        q.segment<4>(joint.idxQ + 3) = quat.coeffs();
      }
    }
  }
  return q;
}

/// Projects random configurations onto `solver` until one converges (at most `tries`).
std::optional<Vector> projectRandom(const Solver& solver, std::mt19937_64& rng, int tries = 40) {
  SolverData data(solver);
  for (int i = 0; i < tries; ++i) {
    Vector q = sampleNearTable(solver.model(), rng);
    if (solver.solve(data, q).converged()) return q;
  }
  return std::nullopt;
}

bool hasName(const ConstraintSet& set, const std::string& name) {
  for (const auto& n : constraintNames(set))
    if (n == name) return true;
  return false;
}

Vector rootPose(const Model& model, const Vector& q, const std::string& joint) {
  return q.segment<7>(model.joints[model.jointIndex(joint)].idxQ);
}

// ---------------------------------------------------------------------------------------------
// Generation

TEST(GraphFactory, StateCountFormula) {
  for (auto [ng, nh] : std::vector<std::pair<int, int>>{{1, 1}, {1, 3}, {2, 2}, {2, 3}, {3, 2}}) {
    auto graph = buildGraph(countModel(ng, nh));
    EXPECT_EQ(graph->numberOfGraspStates(), expectedStates(ng, nh)) << ng << " x " << nh;
    // Without waypoints the graph has only the grasp states.
    GraphOptions plain;
    plain.waypoints = false;
    auto g2 = buildGraph(countModel(ng, nh), plain);
    EXPECT_EQ(static_cast<double>(g2->states().size()), expectedStates(ng, nh));
  }
  EXPECT_EQ(expectedStates(2, 3), 13);  // 1 + 6 + 6
}

TEST(GraphFactory, RulesFirstMatchWinsAndFullMatch) {
  auto model = countModel(2, 2);  // 1 + 4 + 2 = 7 states
  GraphOptions forbid;
  forbid.rules = {{"ur5/gripper0", "box1/handle", false}};
  // gripper0 can only hold box0: assignments {}, g0-b0, g1-b0, g1-b1, g0-b0+g1-b1 = 5.
  EXPECT_EQ(buildGraph(model, forbid)->numberOfGraspStates(), 5);
  EXPECT_FALSE(buildGraph(model, forbid)->findState("ur5/gripper0 grasps box1/handle"));
  EXPECT_TRUE(buildGraph(model, forbid)->findState("ur5/gripper1 grasps box1/handle"));

  GraphOptions first;  // an earlier allow wins over a later forbid
  first.rules = {{".*", "box1/handle", true}, {".*", "box.*", false}};
  auto g = buildGraph(model, first);
  EXPECT_EQ(g->numberOfGraspStates(), 3);  // free, g0-b1, g1-b1
  EXPECT_TRUE(g->findState("ur5/gripper0 grasps box1/handle"));
  EXPECT_FALSE(g->findState("ur5/gripper0 grasps box0/handle"));

  GraphOptions substring;  // "gripper0" is a substring of "ur5/gripper0", not a full match
  substring.rules = {{"gripper0", ".*", false}, {".*", "handle", false}};
  EXPECT_EQ(buildGraph(model, substring)->numberOfGraspStates(), 7);

  GraphOptions bad;
  bad.rules = {{"(", ".*", false}};
  EXPECT_THROW(buildGraph(model, bad), std::invalid_argument);
  EXPECT_FALSE(graspAllowed(forbid, "ur5/gripper0", "box1/handle"));
  EXPECT_TRUE(graspAllowed(forbid, "ur5/gripper0", "box0/handle"));
}

TEST(GraphFactory, ExplicitGraspList) {
  auto model = countModel(2, 2);
  GraphOptions list;
  list.allowedGrasps =
      std::vector<std::pair<std::string, std::string>>{{"ur5/gripper1", "box0/handle"}};
  auto g = buildGraph(model, list);
  EXPECT_EQ(g->numberOfGraspStates(), 2);
  EXPECT_TRUE(g->findState("ur5/gripper1 grasps box0/handle"));
  // The rules still apply on top of the list.
  list.rules = {{".*", ".*", false}};
  EXPECT_EQ(buildGraph(model, list)->numberOfGraspStates(), 1);
  GraphOptions unknown;
  unknown.allowedGrasps =
      std::vector<std::pair<std::string, std::string>>{{"ur5/nope", "box0/handle"}};
  EXPECT_THROW(buildGraph(model, unknown), std::invalid_argument);
}

TEST(GraphFactory, MagnetModelStatesTransitionsAndNames) {
  auto graph = buildGraph(magnetModel(), magnetOptions());
  // free; arm>box; arm>box2; magnet>box2 side; arm>box + magnet>box2 side; arm>box2 + magnet>box2
  // side (the magnet can never hold its own box's handle).
  EXPECT_EQ(graph->numberOfGraspStates(), 6);
  for (const char* name :
       {"free", "arm/gripper grasps box/handle", "arm/gripper grasps box2/handle",
        "box/magnet grasps box2/side", "arm/gripper grasps box/handle, box/magnet grasps box2/side",
        "arm/gripper grasps box2/handle, box/magnet grasps box2/side"})
    EXPECT_TRUE(graph->findState(name)) << name;
  EXPECT_FALSE(graph->findState("box/magnet grasps box/handle"));
  // 7 grasp pairs. Placed object, gripper that can lift it: pregrasp, grasp-while-placed and
  // preplace (4 chain edges): arm>box | f, arm>box2 | f, magnet>side | arm>box (the magnet's box
  // is held), arm>box | magnet>side. Magnet on a placed box: no preplace (3 edges): magnet>side
  // | f. Object already held: pregrasp only (2 edges): magnet>side | arm>box2, arm>box2 |
  // magnet>side. 16 waypoint states, 14 chains, 46 chain edges.
  EXPECT_EQ(graph->states().size(), 22u);
  EXPECT_EQ(graph->chains().size(), 14u);
  // 6 loops + 46 chain edges + 2 grasp level sets (arm > box2/handle, whose handle has a free
  // parameter, from free and from magnet>side) + 5 release level sets (onto a placement).
  EXPECT_EQ(graph->transitions().size(), 59u);
  for (const char* name : {"loop | f", "loop | arm/gripper grasps box/handle",
                           "arm/gripper > box/handle | f #01", "arm/gripper > box/handle | f #34",
                           "arm/gripper < box/handle | arm/gripper grasps box/handle #43",
                           "arm/gripper < box/handle | arm/gripper grasps box/handle #10",
                           "box/magnet > box2/side | f #12",
                           "box/magnet < box2/side | box/magnet grasps box2/side #10",
                           "arm/gripper > box2/handle | f | ls",
                           "arm/gripper < box/handle | arm/gripper grasps box/handle | ls",
                           "box/magnet > box2/side | arm/gripper grasps box2/handle #12"})
    EXPECT_TRUE(graph->findTransition(name)) << name;
  EXPECT_FALSE(graph->findTransition("arm/gripper > box/handle | f | ls"));  // full mask
  EXPECT_FALSE(graph->findTransition("box/magnet > box2/side | f #34"));     // no preplace
  EXPECT_FALSE(graph->findState("preplace box/magnet > box2/side | f"));
  for (const char* name :
       {"pregrasp arm/gripper > box/handle | f", "grasp-while-placed arm/gripper > box/handle | f",
        "preplace arm/gripper > box/handle | f",
        "preplace box/magnet > box2/side | arm/gripper grasps box/handle"})
    ASSERT_TRUE(graph->findState(name)) << name;

  const Transition& transit = graph->transition(*graph->findTransition("loop | f"));
  EXPECT_EQ(transit.kind, TransitionKind::Transit);
  EXPECT_EQ(graph->transition(*graph->findTransition("loop | arm/gripper grasps box/handle")).kind,
            TransitionKind::Transfer);
  // The grasp chain from free: edges in free, then in holding; approach and lift are short.
  const WaypointChain& chain = graph->chain(*graph->findChain("arm/gripper > box/handle | f"));
  ASSERT_EQ(chain.edges.size(), 4u);
  const StateIndex free = *graph->findState("free");
  const StateIndex holding = *graph->findState("arm/gripper grasps box/handle");
  EXPECT_EQ(chain.from, free);
  EXPECT_EQ(chain.to, holding);
  const std::vector<StateIndex> in{free, free, holding, holding};
  const std::vector<bool> shortEdge{false, true, true, false};
  for (int k = 0; k < 4; ++k) {
    const Transition& e = graph->transition(chain.edges[k]);
    EXPECT_EQ(e.containingState, in[k]) << e.name;
    EXPECT_EQ(e.isShort, shortEdge[k]) << e.name;
    EXPECT_EQ(e.chain, *graph->findChain(chain.name));
    EXPECT_EQ(e.chainStep, k);
  }
  // The lift keeps the placement parameter.
  // The box may rest on either of its two contact surfaces: one placement over both.
  EXPECT_TRUE(hasName(graph->transition(chain.edges[2]).parametrization,
                      "placement complement box/bottom+box/top"))
      << constraintNames(graph->transition(chain.edges[2]).parametrization).front();
  // Outgoing from free: loop, 3 chain heads, 1 grasp level set.
  EXPECT_EQ(graph->outgoing(free).size(), 5u);
  // Both of the box's contact surfaces are used, so there is nothing to warn about.
  EXPECT_TRUE(graph->warnings().empty());
}

TEST(GraphFactory, WeightsOverridableByName) {
  GraphOptions o = magnetOptions();
  o.loopWeight = 3;
  o.weights = {{"arm/gripper > box/handle | f", 0.25}, {"loop | f", 5}};
  auto g = buildGraph(magnetModel(), o);
  EXPECT_EQ(g->transition(*g->findTransition("loop | f")).weight, 5);
  EXPECT_EQ(g->transition(*g->findTransition("loop | arm/gripper grasps box/handle")).weight, 3);
  EXPECT_EQ(g->chain(*g->findChain("arm/gripper > box/handle | f")).weight, 0.25);
  EXPECT_EQ(g->transition(*g->findTransition("arm/gripper > box/handle | f #01")).weight, 0.25);
  EXPECT_EQ(g->transition(*g->findTransition("arm/gripper > box/handle | f #12")).weight, 1);
  o.weights = {{"no such transition", 1}};
  EXPECT_THROW(buildGraph(magnetModel(), o), std::invalid_argument);
}

// ---------------------------------------------------------------------------------------------
// Classification and leaves

/// Projects a random configuration onto every state and classifies it. `strict`: stateOf must
/// give that state back; otherwise it may give a state of higher priority that also contains q
/// (a magnet's waypoints coincide geometrically with others: a box held beside a placed box at
/// the same height is placed too).
void checkStateOf(const Graph& graph, std::uint64_t seed, bool strict) {
  std::mt19937_64 rng(seed);
  int exact = 0;
  for (StateIndex s = 0; s < static_cast<int>(graph.states().size()); ++s) {
    auto q = projectRandom(graph.stateSolver(s), rng, 300);
    if (!q) {
      ADD_FAILURE() << "could not project onto " << graph.state(s).name;
      continue;
    }
    EXPECT_TRUE(graph.contains(s, *q));
    const auto found = graph.stateOf(*q);
    ASSERT_TRUE(found) << graph.state(s).name;
    if (*found == s) {
      ++exact;
      continue;
    }
    EXPECT_FALSE(strict) << graph.state(s).name << " classified as " << graph.state(*found).name;
    EXPECT_TRUE(graph.contains(*found, *q));
    EXPECT_LE(graph.state(*found).priority, graph.state(s).priority);
  }
  if (!strict) {
    EXPECT_GE(exact, static_cast<int>(graph.states().size()) / 2);
  }
}

TEST(GraphStates, StateOfProjectedConfigurations) {
  GraphOptions noMagnet;
  noMagnet.rules = {{"box/magnet", ".*", false}, {".*", ".*/side", false}};
  auto graph = buildGraph(magnetModel(), noMagnet);
  EXPECT_EQ(graph->numberOfGraspStates(), 3);
  EXPECT_EQ(graph->states().size(), 9u);
  checkStateOf(*graph, 7, true);
}

TEST(GraphStates, StateOfProjectedConfigurationsWithMagnet) {
  checkStateOf(*buildGraph(magnetModel(), magnetOptions()), 7, false);
}

TEST(GraphStates, PriorityHoldingBeatsPlaced) {
  auto graph = buildGraph(magnetModel(), magnetOptions());
  const StateIndex gwp = *graph->findState("grasp-while-placed arm/gripper > box/handle | f");
  const StateIndex holding = *graph->findState("arm/gripper grasps box/handle");
  const StateIndex free = *graph->findState("free");
  EXPECT_LT(graph->state(holding).priority, graph->state(free).priority);
  EXPECT_LT(graph->state(gwp).priority, graph->state(holding).priority);
  std::mt19937_64 rng(11);
  auto q = projectRandom(graph->stateSolver(gwp), rng);
  ASSERT_TRUE(q);
  // Held and placed: in both grasp states; the graph says grasp-while-placed, or holding among
  // grasp states.
  EXPECT_TRUE(graph->contains(free, *q));
  EXPECT_TRUE(graph->contains(holding, *q));
  EXPECT_EQ(*graph->stateOf(*q), gwp);
  EXPECT_EQ(*graph->stateOf(*q, 1e-6, false), holding);

  GraphOptions plain = magnetOptions();
  plain.waypoints = false;
  auto g2 = buildGraph(magnetModel(), plain);
  EXPECT_EQ(g2->state(*g2->stateOf(*q)).name, "arm/gripper grasps box/handle");
}

TEST(GraphTransitions, TransitKeepsObjectsWhereTheyWere) {
  auto graph = buildGraph(magnetModel(), magnetOptions());
  const Model& model = graph->model();
  std::mt19937_64 rng(3);
  auto q0 = projectRandom(graph->stateSolver(*graph->findState("free")), rng);
  ASSERT_TRUE(q0);
  const TransitionIndex t = *graph->findTransition("loop | f");
  const Solver solver = graph->pathSolver(t, &*q0);
  SolverData data(solver);
  std::normal_distribution<double> n(0, 0.03);
  int ok = 0;
  for (int i = 0; i < 10; ++i) {
    Vector q = sampleNearTable(model, rng);
    for (const char* j : {"box/root_joint", "box2/root_joint"}) {
      const int idx = model.joints[model.jointIndex(j)].idxQ;
      q.segment<3>(idx) = q0->segment<3>(idx) + Vector3(n(rng), n(rng), n(rng));
      q.segment<4>(idx + 3) = q0->segment<4>(idx + 3);
    }
    if (!solver.solve(data, q).converged()) continue;
    ++ok;
    for (const char* j : {"box/root_joint", "box2/root_joint"}) {
      const Vector p0 = rootPose(model, *q0, j), p = rootPose(model, q, j);
      EXPECT_LT((p.head<3>() - p0.head<3>()).norm(), 1e-6) << j;
      EXPECT_GT(std::abs(p.tail<4>().dot(p0.tail<4>())), 1 - 1e-9) << j;
    }
  }
  EXPECT_GE(ok, 8);
}

TEST(GraphTransitions, TransferKeepsTheGraspParameter) {
  auto graph = buildGraph(magnetModel(), magnetOptions());
  std::mt19937_64 rng(5);
  const StateIndex s = *graph->findState("arm/gripper grasps box2/handle");
  auto q0 = projectRandom(graph->stateSolver(s), rng);
  ASSERT_TRUE(q0);
  const Transition& t =
      graph->transition(*graph->findTransition("loop | arm/gripper grasps box2/handle"));
  EXPECT_EQ(t.kind, TransitionKind::Transfer);
  ASSERT_TRUE(hasName(t.parametrization, "grasp complement arm/gripper > box2/handle"));
  ConstraintSet gc;
  for (const auto& c : t.parametrization.implicitConstraints)
    if (c->name() == "grasp complement arm/gripper > box2/handle") gc.add(c);
  const Vector theta0 = graph->leafOf(gc, *q0).front();
  const Solver solver = graph->pathSolver(*graph->findTransition(t.name), &*q0);
  SolverData data(solver);
  int ok = 0;
  for (int i = 0; i < 10; ++i) {
    Vector q = sampleNearTable(graph->model(), rng);
    if (!solver.solve(data, q).converged()) continue;
    ++ok;
    const Vector theta = graph->leafOf(gc, q).front();
    EXPECT_LT((theta - theta0).norm(), 1e-6);
    // and q is still in the state
    EXPECT_TRUE(graph->contains(s, q));
  }
  EXPECT_GE(ok, 5);
}

TEST(GraphTransitions, LevelSetFoliationConstraintsAndSolver) {
  auto graph = buildGraph(magnetModel(), magnetOptions());
  const Transition& grasp =
      graph->transition(*graph->findTransition("arm/gripper > box2/handle | f | ls"));
  ASSERT_TRUE(grasp.isLevelSet());
  EXPECT_EQ(constraintNames(grasp.levelSet->targetLeaf),
            std::vector<std::string>{"grasp complement arm/gripper > box2/handle"});
  EXPECT_TRUE(hasName(grasp.levelSet->sourceLeaf, "placement complement box2/bottom"));
  EXPECT_TRUE(hasName(grasp.levelSet->condition, "grasp arm/gripper > box2/handle"));
  EXPECT_EQ(grasp.containingState, *graph->findState("free"));
  EXPECT_EQ(graph->chain(grasp.realizedBy).name, "arm/gripper > box2/handle | f");
  const Transition& release = graph->transition(
      *graph->findTransition("arm/gripper < box2/handle | arm/gripper grasps box2/handle | ls"));
  EXPECT_EQ(constraintNames(release.levelSet->targetLeaf),
            std::vector<std::string>{"placement complement box2/bottom"});
  EXPECT_TRUE(hasName(release.levelSet->sourceLeaf, "grasp complement arm/gripper > box2/handle"));
  EXPECT_EQ(release.containingState, *graph->findState("arm/gripper grasps box2/handle"));
  EXPECT_THROW(graph->levelSetSolver(*graph->findTransition("loop | f"), Vector(), Vector()),
               std::invalid_argument);

  // A configuration in the source leaf (box2 placed) and one naming the target leaf (a grasp
  // rotation): the solution is in both leaves.
  std::mt19937_64 rng(13);
  const Model& model = graph->model();
  int ok = 0;
  for (int trial = 0; trial < 10 && ok < 3; ++trial) {
    auto qSource = projectRandom(graph->stateSolver(*graph->findState("free")), rng);
    auto qLeaf =
        projectRandom(graph->stateSolver(*graph->findState("arm/gripper grasps box2/handle")), rng);
    ASSERT_TRUE(qSource && qLeaf);
    const TransitionIndex t = *graph->findTransition(grasp.name);
    const Solver solver = graph->levelSetSolver(t, *qSource, *qLeaf);
    SolverData data(solver);
    Vector q = *qSource;
    if (!solver.solve(data, q).converged()) continue;
    ++ok;
    const Vector p0 = rootPose(model, *qSource, "box2/root_joint"),
                 p = rootPose(model, q, "box2/root_joint");
    EXPECT_LT((p.head<3>() - p0.head<3>()).norm(), 1e-6);
    EXPECT_LT((graph->leafOf(grasp.levelSet->targetLeaf, q).front() -
               graph->leafOf(grasp.levelSet->targetLeaf, *qLeaf).front())
                  .norm(),
              1e-6);
    EXPECT_TRUE(graph->contains(grasp.to, q));
  }
  EXPECT_GE(ok, 1);
}

// ---------------------------------------------------------------------------------------------
// Exports

TEST(GraphExport, DotParsesBackWithCgraph) {
  for (bool waypoints : {true, false}) {
    GraphOptions o = magnetOptions();
    o.waypoints = waypoints;
    auto graph = buildGraph(magnetModel(), o);
    const std::string dot = toDot(*graph);
    Agraph_t* g = agmemread(dot.c_str());
    ASSERT_NE(g, nullptr) << dot;
    EXPECT_EQ(agnnodes(g), static_cast<int>(graph->states().size()));
    EXPECT_EQ(agnedges(g), static_cast<int>(graph->transitions().size()));
    EXPECT_TRUE(agisdirected(g));
    Agnode_t* free = agnode(g, const_cast<char*>("s0"), 0);
    ASSERT_NE(free, nullptr);
    EXPECT_STREQ(agget(free, const_cast<char*>("label")), "free");
    agclose(g);
  }
}

TEST(GraphExport, SummaryListsEveryState) {
  auto graph = buildGraph(magnetModel(), magnetOptions());
  const std::string text = summary(*graph);
  for (const State& s : graph->states()) EXPECT_NE(text.find(s.name), std::string::npos) << s.name;
  for (const Transition& t : graph->transitions())
    EXPECT_NE(text.find(t.name), std::string::npos) << t.name;
  EXPECT_NE(text.find("placement box2/bottom"), std::string::npos);
}

}  // namespace
}  // namespace afford
