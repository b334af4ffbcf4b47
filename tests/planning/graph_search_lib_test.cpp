// The pieces of the graph-search planner (plugins/graph-search/lib): the state sequences of
// built-in example graphs (Yen's order, no repetition, penalties and exclusions), the stacked
// waypoint solve (finite-difference Jacobian, convergence into every state with shared leaves
// and the goal), and the leg planner (a leaf motion from a to b).
#include <gtest/gtest.h>

#include <map>
#include <random>
#include <set>

#include "afford/cell/examples.hpp"
#include "afford/model/configuration.hpp"
#include "afford/planning/problem_builder.hpp"
#include "graph_search_settings.hpp"
#include "leg_planner.hpp"
#include "state_sequences.hpp"
#include "test_support.hpp"
#include "waypoint_solver.hpp"

namespace afford::graph_search {
namespace {

std::shared_ptr<const Problem> exampleProblem(const std::string& name) {
  return test::cachedExampleProblem(name, 300);
}

StateIndex initialState(const Problem& p) {
  const auto s = p.graph->stateOf(p.initial);
  EXPECT_TRUE(s.has_value());
  return *s;
}

SequenceFinder finderFor(const Problem& p, bool levelSets = false) {
  return SequenceFinder(*p.graph, initialState(p), goalGenerationStates(p),
                        SequenceOptions{levelSets, 40});
}

/// Sequences that can move the objects the goal joint values move (as the planner filters).
std::function<bool(const StateSequence&)> movesGoalObjects(const Problem& p) {
  Vector reference = p.initial;
  applyGoalJointValues(p, reference);
  const std::vector<int> moved = objectsMoved(*p.model, p.initial, reference);
  EXPECT_FALSE(moved.empty());
  return [&p, moved](const StateSequence& s) { return canMoveObjects(*p.graph, s, moved); };
}

void expectConsistent(const Graph& g, const StateSequence& s) {
  ASSERT_EQ(s.states.size(), s.transitions.size() + 1);
  for (std::size_t k = 0; k < s.transitions.size(); ++k) {
    const Transition& t = g.transition(s.transitions[k]);
    EXPECT_EQ(t.from, s.states[k]) << t.name;
    EXPECT_EQ(t.to, s.states[k + 1]) << t.name;
    if (t.isLoop()) {
      ASSERT_GT(k, 0u) << "a loop first: the next motion lies in the start's state";
      EXPECT_NE(g.transition(s.transitions[k - 1]).containingState, t.from) << t.name;
    }
  }
  // Never out to a waypoint state and straight back.
  for (std::size_t k = 1; k + 1 < s.states.size(); ++k)
    if (g.state(s.states[k]).isWaypoint()) {
      EXPECT_NE(s.states[k - 1], s.states[k + 1]) << k;
    }
}

TEST(GraphSearchSequences, PickPlaceShortestIsOneGraspChainThenOneReleaseChain) {
  const auto p = exampleProblem("pick-place");
  const Graph& g = *p->graph;
  const SequenceFinder finder = finderFor(*p);
  const auto best = finder.shortest({}, {}, {}, movesGoalObjects(*p));
  ASSERT_TRUE(best);
  expectConsistent(g, *best);
  // The box moves only where it is held: a sequence without a grasp is refused.
  StateSequence none{{}, {best->states.front()}, 0.0};
  EXPECT_FALSE(movesGoalObjects(*p)(none));
  const StateIndex free = initialState(*p);
  EXPECT_EQ(best->states.front(), free);
  EXPECT_EQ(best->states.back(), free);
  // Free → (grasp chain) → grasped → (release chain) → free: the shortest grasp chain out of
  // free followed by the shortest release chain back, every waypoint state a hop.
  std::size_t shortestGrasp = 1000, shortestRelease = 1000;
  for (const WaypointChain& c : g.chains()) {
    if (c.from == free && c.kind == TransitionKind::Grasp)
      shortestGrasp = std::min(shortestGrasp, c.edges.size());
    if (c.to == free && c.kind == TransitionKind::Release)
      shortestRelease = std::min(shortestRelease, c.edges.size());
  }
  EXPECT_EQ(best->transitions.size(), shortestGrasp + shortestRelease);
  const Transition& first = g.transition(best->transitions.front());
  const Transition& last = g.transition(best->transitions.back());
  ASSERT_GE(first.chain, 0);
  ASSERT_GE(last.chain, 0);
  EXPECT_EQ(g.chain(first.chain).kind, TransitionKind::Grasp);
  EXPECT_EQ(g.chain(last.chain).kind, TransitionKind::Release);
  // Every waypoint state of the chains is a state of the sequence.
  const WaypointChain& grasp = g.chain(first.chain);
  for (std::size_t k = 0; k < grasp.states.size(); ++k) EXPECT_EQ(best->states[k], grasp.states[k]);
  // Cost: one per hop plus the probability tie-breaks.
  EXPECT_GE(best->cost, static_cast<double>(best->transitions.size()));
  EXPECT_LT(best->cost, best->transitions.size() * (1.0 + kProbabilityTieBreak * 10.0));
}

TEST(GraphSearchSequences, YenOrderIsNonDecreasingWithoutRepetition) {
  for (const char* name : {"pick-place", "swap", "handover"}) {
    SCOPED_TRACE(name);
    const auto p = exampleProblem(name);
    const SequenceFinder finder = finderFor(*p);
    const auto accept = movesGoalObjects(*p);
    const std::vector<StateSequence> k = finder.kShortest(12, accept);
    ASSERT_GE(k.size(), 2u);
    std::set<std::vector<TransitionIndex>> distinct;
    for (std::size_t i = 0; i < k.size(); ++i) {
      expectConsistent(*p->graph, k[i]);
      EXPECT_TRUE(distinct.insert(k[i].transitions).second) << "sequence " << i << " repeats";
      if (i > 0) {
        EXPECT_GE(k[i].cost, k[i - 1].cost - 1e-12) << i;
      }
    }
    // shortest() skipping the first i sequences gives the (i+1)-th.
    std::set<std::vector<TransitionIndex>> skip;
    for (std::size_t i = 0; i < 4 && i < k.size(); ++i) {
      const auto next = finder.shortest({}, {}, skip, accept);
      ASSERT_TRUE(next);
      EXPECT_EQ(next->transitions, k[i].transitions) << i;
      skip.insert(next->transitions);
    }
  }
}

TEST(GraphSearchSequences, ExcludedAndPenalizedTransitionsAreAvoided) {
  const auto p = exampleProblem("pick-place");
  const std::size_t nt = p->graph->transitions().size();
  const SequenceFinder finder = finderFor(*p);
  const auto accept = movesGoalObjects(*p);
  const auto best = finder.shortest({}, {}, {}, accept);
  ASSERT_TRUE(best);
  // Mark the first transition failed: no later sequence uses it.
  std::vector<char> excluded(nt, 0);
  excluded[best->transitions.front()] = 1;
  std::set<std::vector<TransitionIndex>> skip;
  for (int i = 0; i < 6; ++i) {
    const auto s = finder.shortest({}, excluded, skip, accept);
    if (!s) break;
    for (TransitionIndex t : s->transitions) EXPECT_NE(t, best->transitions.front());
    skip.insert(s->transitions);
  }
  // A large penalty on it: the first sequence found avoids it when any alternative exists,
  // and its cost includes the penalty otherwise.
  std::vector<double> penalty(nt, 0.0);
  penalty[best->transitions.front()] = 100.0;
  const auto penalized = finder.shortest(penalty, {}, {}, accept);
  ASSERT_TRUE(penalized);
  const bool uses = std::count(penalized->transitions.begin(), penalized->transitions.end(),
                               best->transitions.front()) > 0;
  if (uses) {
    EXPECT_GE(penalized->cost, 100.0);
  } else {
    EXPECT_LT(penalized->cost, 100.0);
  }
  EXPECT_THROW(finder.shortest(std::vector<double>(nt + 1, 0.0), {}, {}), std::invalid_argument);
}

TEST(GraphSearchSequences, LevelSetTransitionsAreUsableEdges) {
  const auto p = exampleProblem("flip-crossed");
  const Graph& g = *p->graph;
  int levelSets = 0;
  for (const Transition& t : g.transitions()) levelSets += t.isLevelSet();
  ASSERT_GT(levelSets, 0) << "flip-crossed has level-set transitions";
  const auto accept = movesGoalObjects(*p);
  const auto with = finderFor(*p, true).kShortest(20, accept);
  const auto without = finderFor(*p, false).kShortest(20, accept);
  bool used = false;
  for (const auto& s : with)
    for (TransitionIndex t : s.transitions) used = used || g.transition(t).isLevelSet();
  EXPECT_TRUE(used);
  for (const auto& s : without)
    for (TransitionIndex t : s.transitions) EXPECT_FALSE(g.transition(t).isLevelSet());
  // A level set skips the waypoint states of its chain: the shortest is shorter.
  ASSERT_FALSE(with.empty());
  ASSERT_FALSE(without.empty());
  EXPECT_LT(with.front().transitions.size(), without.front().transitions.size());
}

TEST(GraphSearchSequences, BadStatesAreRefused) {
  const auto p = exampleProblem("pick-place");
  EXPECT_THROW(SequenceFinder(*p->graph, -1, {0}), std::invalid_argument);
  EXPECT_THROW(SequenceFinder(*p->graph, 0, {}), std::invalid_argument);
  EXPECT_THROW(SequenceFinder(*p->graph, 0, {100000}), std::invalid_argument);
}

// The stacked Jacobian against central differences along each tangent coordinate of each
// waypoint, at a random guess.
TEST(GraphSearchWaypoints, StackedJacobianMatchesFiniteDifferences) {
  for (const char* name : {"pick-place", "drawer"}) {
    SCOPED_TRACE(name);
    const auto p = exampleProblem(name);
    const Model& m = *p->model;
    const auto seq = finderFor(*p).shortest({}, {}, {}, movesGoalObjects(*p));
    ASSERT_TRUE(seq);
    WaypointProblem wp(*p, *seq, nullptr);
    std::mt19937_64 rng(5);
    std::vector<Vector> qs = wp.initialGuess(1, rng);
    Vector e, ep, em;
    Matrix J;
    wp.evaluate(qs, e, &J);
    ASSERT_EQ(J.rows(), wp.rows());
    ASSERT_EQ(J.cols(), wp.waypoints() * m.nv);
    const double h = 1e-6;
    double worst = 0.0;
    for (int i = 0; i < wp.waypoints(); ++i)
      for (int k = 0; k < m.nv; ++k) {
        Vector dv = Vector::Zero(m.nv);
        dv[k] = h;
        std::vector<Vector> plus = qs, minus = qs;
        plus[i] = integrate(m, qs[i], dv);
        minus[i] = integrate(m, qs[i], -dv);
        wp.evaluate(plus, ep, nullptr);
        wp.evaluate(minus, em, nullptr);
        const Vector fd = (ep - em) / (2.0 * h);
        for (int r = 0; r < e.size(); ++r) {
          // A row switching activity (an inequality at its bound) has no derivative there.
          if ((ep[r] == 0.0) != (em[r] == 0.0)) continue;
          worst = std::max(worst, std::abs(fd[r] - J(r, i * m.nv + k)));
        }
      }
    EXPECT_LT(worst, 1e-5);
  }
}

void expectWaypointSolution(const Problem& p, const StateSequence& seq,
                            const std::vector<Vector>& qs, const Vector* goal) {
  const Graph& g = *p.graph;
  for (std::size_t i = 0; i < qs.size(); ++i) {
    SCOPED_TRACE("waypoint " + std::to_string(i + 1));
    const TransitionIndex t = seq.transitions[i];
    EXPECT_TRUE(g.contains(seq.states[i + 1], qs[i])) << g.state(seq.states[i + 1]).name;
    // Shared leaf: q_i is on t's target constraints with every rhs taken at q_{i-1}.
    const Vector& previous = i == 0 ? p.initial : qs[i - 1];
    Solver target = g.targetSolver(t, &previous);
    SolverData data(target);
    EXPECT_TRUE(target.isSatisfied(data, qs[i], 1e-6)) << g.transition(t).name;
    Solver path = g.pathSolver(t, &previous);
    SolverData pdata(path);
    EXPECT_TRUE(path.isSatisfied(pdata, previous, 1e-6));
  }
  if (goal) return;
  // The goal joint values hold at the last waypoint.
  Vector reference = p.initial;
  applyGoalJointValues(p, reference);
  Solver locks(p.model, goalJointLocks(p));
  locks.setRightHandSideFromConfiguration(reference);
  SolverData ldata(locks);
  EXPECT_TRUE(locks.isSatisfied(ldata, qs.back(), 1e-6));
}

TEST(GraphSearchWaypoints, ConvergesIntoEveryStateWithSharedLeavesAndTheGoal) {
  // Restarts that converge, of ten on seed 1: most, but for the crossed foliation, whose
  // intermediate placement the solve must find (a success count, not a list of restarts).
  const std::vector<std::pair<const char*, int>> cases = {
      {"pick-place", 5}, {"drawer", 5}, {"swap", 5}, {"flip-crossed", 1}};
  for (const auto& [name, minimum] : cases) {
    SCOPED_TRACE(name);
    const auto p = exampleProblem(name);
    const auto seq = finderFor(*p).shortest({}, {}, {}, movesGoalObjects(*p));
    ASSERT_TRUE(seq);
    WaypointProblem wp(*p, *seq, nullptr);
    std::mt19937_64 rng(1);
    int converged = 0;
    const int attempts = 10;
    for (int a = 0; a < attempts; ++a) {
      std::vector<Vector> qs = wp.initialGuess(a, rng);
      const WaypointSolveResult r = wp.solve(qs, 1e-10, 100, {});
      if (!r.converged) continue;
      ++converged;
      Vector e;
      wp.evaluate(qs, e, nullptr);
      EXPECT_LE(e.norm(), 1e-10);
      expectWaypointSolution(*p, *seq, qs, nullptr);
    }
    std::cout << name << ": " << seq->transitions.size() << " waypoints, " << converged << "/"
              << attempts << " restarts converged\n";
    EXPECT_GE(converged, minimum);
  }
}

TEST(GraphSearchWaypoints, GoalConfigurationIsReachedThroughTheGoalLoop) {
  ProblemOptions o;
  o.acm.samples = 300;
  o.goalConfigurationFromInitial = true;
  const auto p = buildProblem(exampleCell("pick-place"), ImportOptions(), o);
  ASSERT_FALSE(p->goalConfigurations.empty());
  const Vector& goal = p->goalConfigurations.front();
  const auto sg = p->graph->stateOf(goal);
  ASSERT_TRUE(sg);
  const SequenceFinder finder(*p->graph, initialState(*p), {*sg});
  const std::vector<int> moved = objectsMoved(*p->model, p->initial, goal);
  ASSERT_FALSE(moved.empty());
  const auto seq = finder.shortest(
      {}, {}, {}, [&](const StateSequence& s) { return canMoveObjects(*p->graph, s, moved); });
  ASSERT_TRUE(seq);
  ASSERT_FALSE(seq->transitions.empty()) << "the box must move: not the start's leaf";
  WaypointProblem wp(*p, *seq, &goal);
  ASSERT_GE(wp.goalLoop(), 0);
  std::mt19937_64 rng(2);
  bool done = false;
  for (int a = 0; a < 10 && !done; ++a) {
    std::vector<Vector> qs = wp.initialGuess(a, rng);
    if (!wp.solve(qs, 1e-10, 100, {}).converged) continue;
    done = true;
    expectWaypointSolution(*p, *seq, qs, &goal);
    // The last waypoint is in the goal's loop leaf.
    Solver loop = p->graph->pathSolver(wp.goalLoop(), &goal);
    SolverData data(loop);
    EXPECT_TRUE(loop.isSatisfied(data, qs.back(), 1e-6));
  }
  EXPECT_TRUE(done);
}

TEST(GraphSearchWaypoints, StopIsHonouredInsideTheNewtonLoop) {
  const auto p = exampleProblem("pick-place");
  const auto seq = finderFor(*p).shortest({}, {}, {}, movesGoalObjects(*p));
  ASSERT_TRUE(seq);
  WaypointProblem wp(*p, *seq, nullptr);
  std::mt19937_64 rng(3);
  std::vector<Vector> qs = wp.initialGuess(1, rng);
  int calls = 0;
  const WaypointSolveResult r = wp.solve(qs, 0.0, 1000, [&] { return ++calls >= 3; });
  EXPECT_TRUE(r.stopped);
  EXPECT_FALSE(r.converged);
  EXPECT_EQ(r.iterations, 2);
}

TEST(GraphSearchLegs, TransitLegIsOneCertifiedPathFromAToB) {
  const auto p = exampleProblem("pick-place");
  const Graph& g = *p->graph;
  const StateIndex free = initialState(*p);
  TransitionIndex loop = -1;
  for (TransitionIndex t : g.outgoing(free))
    if (g.transition(t).isLoop()) loop = t;
  ASSERT_GE(loop, 0);
  Settings settings;
  mrrt::Settings extenderSettings;
  mrrt::TransitionExtender extender(*p, 1, extenderSettings);
  LegPlanner legs(*p, extender, settings);
  const Model& m = *p->model;
  // b: the arm elsewhere (pan and lift), the box where it is.
  Vector b = p->initial;
  b[m.joints[m.jointIndex("arm/shoulder_pan_joint")].idxQ] += 1.2;
  b[m.joints[m.jointIndex("arm/shoulder_lift_joint")].idxQ] -= 0.3;
  ASSERT_TRUE(extender.validConfiguration(b, free));
  std::mt19937_64 rng(4);
  const LegResult r = legs.plan(loop, p->initial, b, 2000, rng, {});
  ASSERT_TRUE(r.path);
  EXPECT_EQ(r.path->transition(), loop);
  EXPECT_LT(distance(m, r.path->initial(), p->initial), 1e-6);
  EXPECT_LT(distance(m, r.path->end(), b), 1e-6);
  EXPECT_TRUE(r.path->certified());
  PathValidationResult vres;
  EXPECT_TRUE(extender.validate(loop, *r.path, vres)) << vres.message;
  // Same seed, same leg.
  std::mt19937_64 rng2(4);
  const LegResult again = legs.plan(loop, p->initial, b, 2000, rng2, {});
  ASSERT_TRUE(again.path);
  EXPECT_EQ(again.path->waypoints(), r.path->waypoints());
}

}  // namespace
}  // namespace afford::graph_search
