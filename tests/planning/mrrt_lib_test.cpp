// The pieces of the mrrt planner (plugins/mrrt/lib), each on a built-in example: settings
// bound to their declarations, the roadmap (components, per-component nearest neighbours
// against a scan, solution extraction through reversible edges only), transition tables and
// extension (reverse pairs, an extension's path ends where it says and in its state,
// connections valid), goal generation (goal joints set, grasp-free state, seeded) and goal
// agreement with leaf tracking (a goal agrees with itself on every part; candidates are other
// components' leaves).
#include <gtest/gtest.h>

#include <map>

#include "afford/cell/examples.hpp"
#include "afford/io/import.hpp"
#include "afford/model/configuration.hpp"
#include "afford/planning/problem_builder.hpp"
#include "goal_agreement.hpp"
#include "goal_generation.hpp"
#include "leaf_tracking.hpp"
#include "mrrt_settings.hpp"
#include "roadmap.hpp"
#include "transition_extension.hpp"

namespace afford::mrrt {
namespace {

constexpr double kTolerance = 1e-6;

std::shared_ptr<const Problem> exampleProblem(const std::string& name) {
  static std::map<std::string, std::shared_ptr<const Problem>> cache;
  auto& p = cache[name];
  if (!p) {
    ProblemOptions o;
    o.acm.samples = 200;
    p = buildProblem(exampleCell(name), ImportOptions(), o);
  }
  return p;
}

std::shared_ptr<const ConfigurationMetric> metricOf(const Problem& p) {
  return std::make_shared<const ConfigurationMetric>(p.model, p.distanceWeights);
}

bool isValid(TransitionExtender& x, const Vector& q, StateIndex s) {
  return x.validConfiguration(q, s);
}

TEST(MrrtSettings, DeclarationsCarryTheStructDefaults) {
  ParameterSet ps;
  for (const ParameterSpec& s : settingsBindings().specs()) {
    EXPECT_FALSE(s.help.empty()) << s.name;
    ps.declare(s);
  }
  const Settings defaults;
  const Settings read = settingsBindings().read(ps);
  EXPECT_EQ(read.range, defaults.range);
  EXPECT_EQ(read.maxNodes, defaults.maxNodes);
  EXPECT_EQ(read.connectAttempts, defaults.connectAttempts);
  EXPECT_EQ(read.restingObjects, defaults.restingObjects);
  EXPECT_EQ(read.validation, defaults.validation);
  EXPECT_EQ(ps.getChoice("waypoints"), "chain");
  ps.setFromAssignment("projector=dichotomy");
  ps.setFromAssignment("resting_objects=constrained");
  ps.setFromAssignment("validation=discretized");
  const Settings changed = settingsBindings().read(ps);
  EXPECT_EQ(changed.projector, Projector::Dichotomy);
  EXPECT_EQ(changed.restingObjects, RestingObjects::Constrained);
  EXPECT_EQ(changed.validation, ValidationMethod::Discretized);
}

TEST(MrrtRoadmap, ComponentsNearestNeighboursAndSolutionPath) {
  const auto problem = exampleProblem("pick-place");
  const Graph& graph = *problem->graph;
  const Model& model = *problem->model;
  const auto metric = metricOf(*problem);
  Roadmap roadmap(graph, metric);
  const StateIndex s0 = *graph.stateOf(problem->initial, kTolerance);
  // Configurations of the start state: the initial one with the robot's joints moved.
  std::mt19937_64 rng(3);
  std::vector<Vector> qs{problem->initial};
  for (int k = 1; k < 60; ++k) {
    Vector q = problem->initial;
    const Vector r = randomConfiguration(model, rng);
    for (const Joint& j : model.joints)
      if (j.type == JointType::Revolute && j.nq == 1) q[j.idxQ] = r[j.idxQ];
    qs.push_back(q);
  }
  for (std::size_t k = 0; k < qs.size(); ++k)
    EXPECT_EQ(roadmap.addNode(qs[k], s0, k == qs.size() - 1 ? 0 : -1), static_cast<int>(k));
  EXPECT_EQ(roadmap.componentCount(), qs.size());
  EXPECT_EQ(roadmap.statesReached(), 1u);
  // Two chains: 0-1-...-29 and 30-...-59; edges are straight paths with no reverse.
  auto edge = [&](int a, int b, bool reversible) {
    const PathPtr f = StraightPath::create(problem->model, qs[a], qs[b]);
    roadmap.addEdge(a, b, f,
                    reversible ? StraightPath::create(problem->model, qs[b], qs[a]) : nullptr);
  };
  for (int k = 1; k < 30; ++k) edge(k - 1, k, true);
  for (int k = 31; k < 60; ++k) edge(k - 1, k, true);
  EXPECT_EQ(roadmap.componentCount(), 2u);
  EXPECT_EQ(roadmap.roots(), (std::vector<int>{0, 30}));
  EXPECT_EQ(roadmap.members(roadmap.root(59)).size(), 30u);
  EXPECT_FALSE(roadmap.solutionPath());  // the goal (node 59) is in the other component
  // Nearest within a component, against a scan of its members.
  for (int trial = 0; trial < 20; ++trial) {
    for (int r : roadmap.roots()) {
      int best = -1;
      double bestD = 0;
      for (int n : roadmap.members(r)) {
        const double d = distance(model, qs[n], qs[(trial * 7) % 60], problem->distanceWeights);
        if (best < 0 || d < bestD || (d == bestD && n < best)) best = n, bestD = d;
      }
      const Neighbor got = roadmap.nearest(r, qs[(trial * 7) % 60]);
      EXPECT_EQ(got.id, best);
      EXPECT_EQ(got.distance, bestD);
    }
  }
  // An edge the goal side can only be left through forwards (no backward path): reaching the
  // goal needs the edge from the start's side towards it.
  edge(59, 29, false);
  EXPECT_EQ(roadmap.componentCount(), 1u);
  EXPECT_FALSE(roadmap.solutionPath()) << "the edge 59 -> 29 cannot be run backwards";
  edge(29, 30, true);
  const auto path = roadmap.solutionPath();
  ASSERT_TRUE(path);
  EXPECT_LT(distance(model, path->initial(), qs[0]), 1e-12);
  EXPECT_LT(distance(model, path->end(), qs[59]), 1e-12);
  EXPECT_EQ(path->numSegments(), 59u);
  // The merged component's index holds every node.
  int visited = 0;
  roadmap.visitByDistance(0, qs[0], [&](const Neighbor&) { return ++visited > 0; });
  EXPECT_EQ(visited, 60);
  EXPECT_THROW(roadmap.nearest(30, qs[0]), std::invalid_argument);  // no longer a root
}

TEST(MrrtTransitionExtension, ReversePairsAndAnExtensionFromTheStart) {
  const auto problem = exampleProblem("pick-place");
  const Graph& graph = *problem->graph;
  TransitionExtender x(*problem, 1, Settings());
  int reversible = 0;
  for (int t = 0; t < static_cast<int>(graph.transitions().size()); ++t) {
    const Transition& tr = graph.transition(t);
    if (x.reverse(t) >= 0) {
      ++reversible;
      const Transition& r = graph.transition(x.reverse(t));
      EXPECT_EQ(r.from, tr.to) << tr.name;
      EXPECT_EQ(r.to, tr.from) << tr.name;
      EXPECT_EQ(r.containingState, tr.containingState) << tr.name;
    }
    if (x.prefix(t) >= 0) {
      EXPECT_EQ(graph.transition(x.prefix(t)).from, tr.from);
      EXPECT_EQ(graph.transition(x.prefix(t)).to, tr.containingState);
    }
    if (tr.isLevelSet()) {
      EXPECT_EQ(x.reverse(t), -1) << tr.name;
    }
  }
  EXPECT_GT(reversible, 0);
  // Extensions from the start along its state's loop, towards random targets: a success ends
  // where its path ends, in the state it names, and its path runs backwards when reversible.
  const StateIndex s0 = *graph.stateOf(problem->initial, kTolerance);
  ASSERT_TRUE(x.validConfiguration(problem->initial, s0));
  std::mt19937_64 rng(5);
  int successes = 0;
  for (TransitionIndex t : graph.outgoing(s0)) {
    if (graph.transition(t).isLevelSet()) continue;
    for (int k = 0; k < 5; ++k) {
      Vector q = randomConfiguration(*problem->model, rng);
      const Solver solver = graph.targetSolver(t, &problem->initial);
      const auto e = x.extend(problem->initial, t, solver, q);
      if (!e) continue;
      ++successes;
      EXPECT_LT(distance(*problem->model, e->path->initial(), problem->initial), 1e-9);
      EXPECT_LT(distance(*problem->model, e->path->end(), e->end), 1e-12);
      EXPECT_TRUE(graph.contains(e->state, e->end, kTolerance));
      if (const PathPtr back = x.backward(e->path)) {
        EXPECT_LT(distance(*problem->model, back->initial(), e->end), 1e-12);
        EXPECT_EQ(back->transition(), x.reverse(e->path->transition()));
      }
    }
  }
  EXPECT_GT(successes, 0);
  std::int64_t tries = 0, counted = 0;
  for (const TransitionStatistics& s : x.statistics()) {
    tries += s.tries;
    counted += s.projectionFailures + s.continuityFailures + s.collisionFailures + s.successes;
  }
  EXPECT_EQ(tries, counted);  // every try has one outcome
  EXPECT_GE(tries, successes);
}

TEST(MrrtGoalGeneration, GoalsSetTheGoalJointsInAGraspFreeState) {
  const auto problem = exampleProblem("pick-place");
  ASSERT_FALSE(problem->goalJointValues.empty());
  const Graph& graph = *problem->graph;
  const Model& model = *problem->model;
  TransitionExtender x(*problem, 1, Settings());
  GoalGenerator goals(*problem);
  ASSERT_TRUE(goals.enabled());
  auto valid = [&](const Vector& q, StateIndex s) { return isValid(x, q, s); };
  std::mt19937_64 a(11), b(11);
  int generated = 0;
  for (int k = 0; k < 5; ++k) {
    const auto g = goals.generate(a, valid);
    const auto h = goals.generate(b, valid);
    ASSERT_EQ(g.has_value(), h.has_value());
    if (!g) continue;
    ++generated;
    EXPECT_EQ(g->q, h->q);  // same stream, same goal
    EXPECT_EQ(graph.stateOf(g->q, kTolerance), g->state);
    EXPECT_EQ(graph.state(g->state).numberOfGrasps(), 0);
    EXPECT_FALSE(graph.state(g->state).isWaypoint());
    for (const auto& [joint, values] : problem->goalJointValues) {
      Vector expected = g->q;
      setJointConfiguration(model, model.jointIndex(joint), values, expected);
      EXPECT_LT(distance(model, expected, g->q), 1e-6) << joint;
    }
  }
  EXPECT_GT(generated, 0);
}

TEST(MrrtGoalAgreement, AGoalAgreesWithItselfAndLeafTrackingOffersOtherComponents) {
  const auto problem = exampleProblem("stack");
  const Graph& graph = *problem->graph;
  TransitionExtender x(*problem, 1, Settings());
  GoalGenerator goals(*problem);
  std::mt19937_64 rng(2);
  const auto g = goals.generate(
      rng, [&](const Vector& q, StateIndex s) { return isValid(x, q, s); }, 200);
  ASSERT_TRUE(g) << "no stack goal in 200 samples";
  Roadmap roadmap(graph, metricOf(*problem));
  const StateIndex s0 = *graph.stateOf(problem->initial, kTolerance);
  roadmap.addNode(problem->initial, s0, -1);
  roadmap.addNode(g->q, g->state, 0);
  GoalAgreement agreement(graph, problem->model);
  ASSERT_GT(agreement.partCount(), 0);
  agreement.update(roadmap, 1);
  EXPECT_EQ(agreement.score(1), agreement.partCount());  // the goal node itself
  EXPECT_LT(agreement.score(0), agreement.partCount());  // the tower is not built at the start
  const std::vector<Vector> goalValues = agreement.partValues(g->q);
  LeafTracker tracker(graph, problem->model);
  int levelSets = 0;
  for (int t = 0; t < static_cast<int>(graph.transitions().size()); ++t) {
    if (!graph.transition(t).isLevelSet()) continue;
    ++levelSets;
    EXPECT_GE(agreement.partOf(t), 0);
    // From the start's component, only the goal's component's leaf can be a candidate.
    for (const auto& group : tracker.candidates(t, 0, roadmap, false, agreement))
      for (int l : group) EXPECT_EQ(roadmap.root(roadmap.leaves()[l].representative), 1);
    for (const auto& group : tracker.candidates(t, 1, roadmap, false, agreement))
      for (int l : group) EXPECT_EQ(roadmap.root(roadmap.leaves()[l].representative), 0);
    // Towards the goal, the goal's own target values only (when the goal has one).
    const int p = agreement.partOf(t);
    for (const auto& group : tracker.candidates(t, 0, roadmap, true, agreement))
      for (int l : group) {
        const Vector& q = roadmap.node(roadmap.leaves()[l].representative).q;
        EXPECT_EQ(agreement.partValues(q)[p].size(), goalValues[p].size());
      }
  }
  EXPECT_GT(levelSets, 0);
}

}  // namespace
}  // namespace afford::mrrt
