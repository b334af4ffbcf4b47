/// @file mrrt.cpp
/// Manipulation-RRT with crossed-foliation handling (Mirabel & Lamiraux, "Manipulation
/// planning: addressing the crossed foliation issue", ICRA 2017). The planner composes the
/// pieces in lib/: the roadmap with its nearest-neighbour indices, transition extension, leaf
/// tracking, goal agreement and goal generation. plugins/mrrt/README.md describes the
/// algorithm as implemented and its parameters.
#include <algorithm>
#include <cmath>
#include <memory>
#include <random>
#include <vector>

#include "afford/graph/graph.hpp"
#include "afford/graph/membership.hpp"
#include "afford/model/configuration.hpp"
#include "afford/planning/planner.hpp"
#include "afford/planning/plugin.hpp"
#include "goal_agreement.hpp"
#include "goal_generation.hpp"
#include "leaf_tracking.hpp"
#include "mrrt_settings.hpp"
#include "roadmap.hpp"
#include "transition_extension.hpp"

namespace afford {
namespace {

using namespace mrrt;

class MRRT final : public Planner {
 public:
  MRRT()
      : Planner(PlannerSpecs{"mrrt",
                             "Manipulation-RRT on the constraint graph with leaf tracking for the "
                             "crossed foliation (Mirabel & Lamiraux, ICRA 2017)",
                             true, true}) {
    for (const ParameterSpec& spec : settingsBindings().specs()) declareParameter(spec);
  }

 protected:
  void doSetup() override {
    search_ = std::make_unique<Search>(sharedProblem(), seed(), parameters());
  }
  void doClear() override { search_.reset(); }

  PlannerStatus doSolve(const StopCondition& stop, const ProgressCallback& progress) override {
    Search& s = *search_;
    StopWatch watch(stop);
    const Problem& p = problem();
    PlannerStatus status = PlannerStatus::IterationLimit;
    std::int64_t iteration = 0;
    double lastReport = -1.0;
    auto report = [&](bool force) {
      if (!progress) return;
      const double now = watch.elapsed();
      if (!force && now - lastReport < 0.05) return;
      lastReport = now;
      Progress pr;
      pr.iterations = iteration;
      pr.nodes = s.roadmap.size();
      pr.connectedComponents = s.roadmap.componentCount();
      pr.statesReached = s.roadmap.statesReached();
      pr.leavesReached = s.roadmap.leaves().size();
      pr.elapsed = now;
      progress(pr);
    };

    if (stop.cancel && stop.cancel->load()) {
      finish(watch, iteration, nullptr);
      return PlannerStatus::Cancelled;
    }
    // The start and the goals (a later solve() goes on growing the same roadmap).
    if (s.roadmap.empty()) {
      const auto s0 = p.graph->stateOf(p.initial, membershipTolerance(*p.graph));
      if (!s0 || !s.extender.validConfiguration(p.initial, *s0)) {
        finish(watch, iteration, nullptr);
        return PlannerStatus::InvalidStart;
      }
      s.roadmap.addNode(p.initial, *s0, -1);
      for (const Vector& g : p.goalConfigurations) {
        const auto sg = p.graph->stateOf(g, membershipTolerance(*p.graph));
        if (sg && s.extender.validConfiguration(g, *sg)) s.roadmap.addNode(g, *sg, s.goalCount++);
      }
      s.initialConnectionsPending = true;
      for (int k = 0; k < s.settings.goalConfigurations; ++k) s.generateGoal();
    }
    if (s.goalCount == 0) {
      finish(watch, iteration, nullptr);
      return PlannerStatus::InvalidGoal;
    }
    report(true);

    while (true) {
      if (auto path = s.roadmap.solutionPath()) {
        finish(watch, iteration, path);
        report(true);
        return PlannerStatus::Solved;
      }
      if (watch.shouldStop(iteration, status)) break;
      if (static_cast<std::int64_t>(s.roadmap.size()) >= s.settings.maxNodes) {
        status = PlannerStatus::IterationLimit;
        break;
      }
      ++iteration;
      if (s.goals.enabled() && iteration % s.settings.goalPeriod == 0) s.generateGoal();
      if (s.initialConnectionsPending) {
        // Iteration 1 first tries to connect the start and the goals directly.
        s.initialConnectionsPending = false;
        for (int n = 0; n < static_cast<int>(s.roadmap.size()); ++n) s.connectNode(n);
        if (s.roadmap.solutionPath()) continue;
      }
      s.iterate(stop);
      report(false);
    }
    finish(watch, iteration, nullptr);
    report(true);
    return status;
  }

 private:
  /// Everything one setup() to clear() grows: made in doSetup, dropped in doClear.
  struct Search {
    Search(const std::shared_ptr<const Problem>& problem, std::uint64_t seed,
           const ParameterSet& parameters)
        : problem(problem),
          graph(*problem->graph),
          settings(settingsBindings().read(parameters)),
          roadmap(graph, std::make_shared<const ConfigurationMetric>(problem->model,
                                                                     problem->distanceWeights)),
          extender(*problem, seed, settings),
          agreement(graph, problem->model),
          tracker(graph, problem->model),
          goals(*problem),
          rng(seed),
          nearestPhase(extender.profile().phase("nearest-neighbours")) {}

    void generateGoal();
    void iterate(const StopCondition& stop);
    void extendFrom(int near, const Vector& target, bool goalSide, bool towardsGoal);
    void followChain(int current, TransitionIndex t, const Vector& target);
    int extendLevelSet(int near, TransitionIndex t, const Vector& target, bool towardsGoal);
    int addExtension(int near, const Extension& e);
    void connectNode(int n);
    template <class Keep>
    int pickLeaf(int r, Keep keep);
    int drawGoalLevel(int r);

    template <class T>
    const T& pick(const std::vector<T>& v) {
      return v[std::uniform_int_distribution<std::size_t>(0, v.size() - 1)(rng)];
    }
    double uniform() { return std::uniform_real_distribution<double>(0.0, 1.0)(rng); }

    std::shared_ptr<const Problem> problem;
    const Graph& graph;
    Settings settings;
    Roadmap roadmap;
    TransitionExtender extender;
    GoalAgreement agreement;
    LeafTracker tracker;
    GoalGenerator goals;
    std::mt19937_64 rng;
    int goalCount = 0;
    bool initialConnectionsPending = false;
    int nearestPhase;
  };

  void finish(const StopWatch& watch, std::int64_t iterations, PathVector::Ptr path) {
    const Search& s = *search_;
    PlannerStatistics& st = mutableStatistics();
    st = PlannerStatistics();
    st.time = watch.elapsed();
    st.iterations = iterations;
    st.nodes = s.roadmap.size();
    st.connectedComponents = s.roadmap.componentCount();
    st.statesReached = s.roadmap.statesReached();
    st.leaves = s.roadmap.leaves().size();
    foliationEstimators(s.roadmap.nodesPerLeaf(), st.eDistribution, st.eFoliation);
    st.transitions = s.extender.statistics();
    st.profile = s.extender.profile().phases();
    if (path) {
      st.pathLength = path->length();
      setSolution(path);
    }
  }

  std::unique_ptr<Search> search_;
};

void MRRT::Search::generateGoal() {
  const auto g = goals.generate(
      rng, [&](const Vector& q, StateIndex s) { return extender.validConfiguration(q, s); });
  if (!g) return;
  const int id = roadmap.addNode(g->q, g->state, goalCount++);
  if (!initialConnectionsPending) connectNode(id);
}

/// A leaf drawn uniformly among the distinct leaves of component r's nodes that satisfy
/// `keep`. Precondition: at least one does.
template <class Keep>
int MRRT::Search::pickLeaf(int r, Keep keep) {
  std::vector<int> leaves;
  for (int n : roadmap.members(r))
    if (keep(n)) leaves.push_back(roadmap.node(n).leaf);
  std::sort(leaves.begin(), leaves.end());
  leaves.erase(std::unique(leaves.begin(), leaves.end()), leaves.end());
  return pick(leaves);
}

/// The goal-agreement level the start component r extends from: k drawn among the levels its
/// nodes reach with weight 2^k (not only the best: a state can be a dead end, the next cube of
/// the tower covered by one that has to come off first); 0 when no node agrees on any part.
int MRRT::Search::drawGoalLevel(int r) {
  agreement.update(roadmap, goalCount);
  std::vector<char> present(agreement.partCount() + 1, 0);
  for (int n : roadmap.members(r)) present[agreement.score(n)] = 1;
  double total = 0.0;
  for (std::size_t k = 1; k < present.size(); ++k)
    if (present[k]) total += std::ldexp(1.0, static_cast<int>(k));
  double u = uniform() * total;
  int level = 0;
  for (std::size_t k = 1; k < present.size() && level == 0; ++k) {
    if (!present[k]) continue;
    u -= std::ldexp(1.0, static_cast<int>(k));
    if (u <= 0.0) level = static_cast<int>(k);
  }
  if (total > 0.0 && level == 0) level = static_cast<int>(present.size()) - 1;
  while (level > 0 && !present[level]) --level;
  return level;
}

void MRRT::Search::iterate(const StopCondition& stop) {
  const Model& m = *problem->model;
  // Component roots at the start of the iteration, in index order.
  const std::vector<int> roots = roadmap.roots();
  Vector qRand = randomConfiguration(m, rng);
  const bool biased = roots.size() > 1 && uniform() < settings.goalBias;
  int biasNode = -1;
  if (biased)
    biasNode = std::uniform_int_distribution<int>(0, static_cast<int>(roadmap.size()) - 1)(rng);
  for (int r : roots) {
    if (stop.cancel && stop.cancel->load()) return;
    if (roadmap.root(r) != r) continue;  // merged during this iteration
    Vector target = qRand;
    if (biased && roadmap.root(biasNode) != r) target = roadmap.node(biasNode).q;
    int leaf = -1;
    if (settings.leafFirst > 0.0 && uniform() < settings.leafFirst)
      leaf = pickLeaf(r, [](int) { return true; });
    // Towards the goal: nodes of the start component that agree with a goal configuration on
    // k objects placed where the goal has them (exact placements the goal side cannot make:
    // its components have no level-set transitions).
    int level = 0;
    if (leaf < 0 && r == roadmap.root(0) && agreement.partCount() > 0 &&
        settings.goalLeafBias > 0.0 && uniform() < settings.goalLeafBias) {
      level = drawGoalLevel(r);
      // Every part as in the goal: head for a goal configuration (same leaf when it agrees on
      // every part), which the connection step can then reach.
      if (level == agreement.partCount()) {
        std::vector<int> goalNodes;
        for (int n = 0; n < static_cast<int>(roadmap.size()); ++n)
          if (roadmap.node(n).goal >= 0 && roadmap.root(n) != r) goalNodes.push_back(n);
        if (!goalNodes.empty()) target = roadmap.node(pick(goalNodes)).q;
      }
      // A leaf of that level drawn uniformly, then its node nearest the sample, so that a
      // dead-end leaf explored at length does not take most of the draws.
      if (level > 0) leaf = pickLeaf(r, [&](int n) { return agreement.score(n) == level; });
    }
    NeighborFilter keep;
    if (leaf >= 0 || level > 0)
      keep = [&, leaf, level](int n) {
        return (leaf < 0 || roadmap.node(n).leaf == leaf) &&
               (level <= 0 || agreement.score(n) == level);
      };
    const Neighbor near = [&] {
      const PhaseProfile::Scope timed(extender.profile(), nearestPhase);
      return roadmap.nearest(r, target, keep);
    }();
    if (near.id < 0) continue;
    if (near.distance > settings.range)
      target = interpolate(m, roadmap.node(near.id).q, target, settings.range / near.distance);
    extendFrom(near.id, target, r != roadmap.root(0), level > 0);
  }
}

/// Chooses a transition out of the node's state by weight (goal-side components only use
/// reversible transitions: their motions are followed backwards) and extends; a level-set
/// transition first, with probability level_set_probability, when leaf tracking is on.
void MRRT::Search::extendFrom(int near, const Vector& target, bool goalSide, bool towardsGoal) {
  const StateIndex s = roadmap.node(near).state;
  std::vector<TransitionIndex> normal, levelSets;
  for (TransitionIndex t : graph.outgoing(s)) {
    const Transition& tr = graph.transition(t);
    if (tr.isLevelSet()) {
      if (settings.leafTracking && !goalSide && tr.weight > 0.0) levelSets.push_back(t);
    } else if (tr.weight > 0.0 && (!goalSide || extender.reverse(t) >= 0)) {
      normal.push_back(t);
    }
  }
  if (!levelSets.empty() && uniform() < settings.levelSetProbability) {
    if (extendLevelSet(near, pick(levelSets), target, towardsGoal) >= 0) return;
  }
  if (normal.empty()) return;
  double total = 0.0;
  for (TransitionIndex t : normal) total += graph.transition(t).weight;
  double u = uniform() * total;
  TransitionIndex chosen = normal.back();
  for (TransitionIndex t : normal) {
    u -= graph.transition(t).weight;
    if (u <= 0.0) {
      chosen = t;
      break;
    }
  }
  followChain(near, chosen, target);
}

int MRRT::Search::addExtension(int near, const Extension& e) {
  const int id = roadmap.addNode(e.end, e.state, -1);
  roadmap.addEdge(near, id, e.path, extender.backward(e.path));
  connectNode(id);
  return id;
}

/// Extends along t and, with waypoints = chain, along the next edges of t's chain while each
/// edge reaches its target state.
void MRRT::Search::followChain(int current, TransitionIndex t, const Vector& target) {
  for (;;) {
    const Transition& tr = graph.transition(t);
    // Targets keep the graph's constraints (resting objects are locked along motions only,
    // where the time goes: docs/benchmarks.md).
    const Solver solver = graph.targetSolver(t, &roadmap.node(current).q);
    // Short (approach, lift) edges project from where the robot is; others towards target.
    Vector q = tr.isShort ? roadmap.node(current).q : target;
    const auto e = extender.extend(roadmap.node(current).q, t, solver, q);
    if (!e) return;
    const int next = addExtension(current, *e);
    if (settings.waypoints != Waypoints::Chain || tr.chain < 0) return;
    const WaypointChain& chain = graph.chain(tr.chain);
    if (tr.chainStep + 1 >= static_cast<int>(chain.edges.size())) return;
    if (roadmap.node(next).state != tr.to) return;  // a cut prefix
    current = next;
    t = chain.edges[tr.chainStep + 1];
  }
}

/// Crossed foliation: a level-set transition towards a leaf another component reached, drawn
/// uniformly among the distinct target leaves (leaf_tracking.hpp), then uniformly among its
/// leaves. `towardsGoal`: extending from nodes that agree with a goal, so the goal's own
/// target values are preferred.
int MRRT::Search::extendLevelSet(int near, TransitionIndex t, const Vector& target,
                                 bool towardsGoal) {
  const Transition& tr = graph.transition(t);
  const std::vector<std::vector<int>> candidates =
      tracker.candidates(t, roadmap.root(near), roadmap, towardsGoal, agreement);
  if (candidates.empty()) return -1;
  const int l = pick(pick(candidates));
  const Vector qNear = roadmap.node(near).q;
  const Vector& qLeaf = roadmap.node(roadmap.leaves()[l].representative).q;
  const Solver solver = graph.levelSetSolver(t, qNear, qLeaf);
  Vector q = target;
  tracker.seedTarget(t, agreement.placementOf(t), qNear, qLeaf, q);
  const auto e = extender.extend(qNear, t, solver, q);
  if (!e) return -1;
  const int id = addExtension(near, *e);
  if (settings.waypoints != Waypoints::Chain || !settings.followLevelSets || tr.realizedBy < 0)
    return id;
  // The end is in a waypoint of the chain realizing the same grasp or release (see extend):
  // go on along that chain (open and retreat, or close and lift) in this iteration, as for a
  // chain selected normally; otherwise that one node must be drawn as q_near again, among
  // thousands, before the new leaf is left and can be connected in.
  const WaypointChain& chain = graph.chain(tr.realizedBy);
  const auto at = std::find(chain.states.begin(), chain.states.end(), roadmap.node(id).state);
  const auto step = static_cast<std::size_t>(at - chain.states.begin());
  if (at != chain.states.end() && step < chain.edges.size())
    followChain(id, chain.edges[step], target);
  return id;
}

/// Tries to connect node n to the closest compatible nodes of every other component: nodes in
/// the target state of a (non level-set) transition out of n's state that satisfy its path
/// constraints with the rhs of n (same leaf), through a straight constrained path. Per
/// transition, each other component is searched closest first for connect_attempts such
/// nodes; the connections made are added in order of distance.
void MRRT::Search::connectNode(int n) {
  if (settings.connectAttempts <= 0) return;
  const StateIndex s = roadmap.node(n).state;
  for (TransitionIndex t : graph.outgoing(s)) {
    const Transition& tr = graph.transition(t);
    if (tr.isLevelSet()) continue;
    const Vector qn = roadmap.node(n).q;
    const int leafN = roadmap.node(n).leaf;
    const Solver pathSolver = graph.pathSolver(t, &qn, std::nullopt, settings.restingObjects);
    SolverData pdata(pathSolver);
    const NeighborFilter compatible = [&](int m) {
      return roadmap.node(m).state == tr.to && (tr.to != s || roadmap.node(m).leaf == leafN);
    };
    struct Connection {
      Neighbor at;
      int a, b;
      PathPtr path;
    };
    std::vector<Connection> made;
    const int rn = roadmap.root(n), r0 = roadmap.root(0);
    for (int r : roadmap.roots()) {
      if (r == rn) continue;
      // Motions of a goal-side component are followed backwards: its edge must reverse.
      const bool towardsStart = r == r0;
      int tries = 0;
      roadmap.visitByDistance(
          r, qn,
          [&](const Neighbor& m) {
            const Vector& qm = roadmap.node(m.id).q;
            if (!pathSolver.isSatisfied(pdata, qm, membershipTolerance(graph))) return true;
            ++tries;
            int a = n, b = m.id;
            TransitionIndex label = t;
            if (towardsStart) {
              if (extender.reverse(t) < 0) return tries < settings.connectAttempts;
              a = m.id, b = n, label = extender.reverse(t);
            }
            if (auto path = extender.connect(label, roadmap.node(a).q, roadmap.node(b).q)) {
              made.push_back({m, a, b, path});
              return false;
            }
            return tries < settings.connectAttempts;
          },
          compatible);
    }
    std::sort(made.begin(), made.end(), [](const Connection& x, const Connection& y) {
      return x.at.distance < y.at.distance || (x.at.distance == y.at.distance && x.at.id < y.at.id);
    });
    for (const Connection& c : made) roadmap.addEdge(c.a, c.b, c.path, extender.backward(c.path));
  }
}

Planner* createMRRT() {
  return new MRRT();
}

}  // namespace
}  // namespace afford

static const AffordPluginFactory kFactories[] = {
    {"mrrt", AFFORD_PLUGIN_PLANNER, "0.1.0",
     "Manipulation-RRT with leaf tracking for the crossed foliation", &afford::createMRRT,
     nullptr}};
AFFORD_DEFINE_PLUGIN("afford-mrrt", kFactories)
