/// @file graph_search.cpp
/// The graph-search planner: candidate state sequences shortest first (state_sequences), all
/// waypoint configurations of a sequence in one stacked Newton solve with random restarts
/// (waypoint_solver), then every leg planned inside its transition's leaf by a constrained
/// bidirectional RRT (leg_planner). In the spirit of HPP's StatesPathFinder (hpp-manipulation);
/// plugins/graph-search/README.md describes the algorithm as implemented and its parameters.
#include <algorithm>
#include <limits>
#include <memory>
#include <optional>
#include <random>
#include <set>
#include <stdexcept>
#include <vector>

#include "afford/graph/graph.hpp"
#include "afford/graph/membership.hpp"
#include "afford/model/configuration.hpp"
#include "afford/planning/path.hpp"
#include "afford/planning/planner.hpp"
#include "afford/planning/plugin.hpp"
#include "graph_search_settings.hpp"
#include "leg_planner.hpp"
#include "mrrt_settings.hpp"
#include "state_sequences.hpp"
#include "transition_extension.hpp"
#include "waypoint_solver.hpp"

namespace afford {
namespace {

using namespace graph_search;

constexpr double kReportPeriod = 0.05;  // seconds between progress reports

/// The extender's settings: the projector, validation and Hessian bound of graph-search's own.
mrrt::Settings extenderSettings(const Settings& s) {
  mrrt::Settings m;
  m.restingObjects = s.restingObjects;
  m.validation = s.validation;
  m.hessianSamples = s.hessianSamples;
  m.hessianBound = s.hessianBound;
  m.tolerance = s.tolerance;
  return m;
}

/// Where a sequence may end: a state with a goal configuration (index into
/// Problem::goalConfigurations), or a goal state of the goal joint values (configuration -1).
struct GoalTarget {
  StateIndex state = -1;
  int configuration = -1;
  /// Object parts the goal moves (objectsMoved from the initial configuration).
  std::vector<int> objects;
};

class GraphSearch final : public Planner {
 public:
  GraphSearch()
      : Planner(PlannerSpecs{"graph-search",
                             "Graph search over state sequences, one stacked Newton solve of "
                             "their waypoint configurations, legs by a constrained "
                             "bidirectional RRT (after HPP's StatesPathFinder)",
                             true, true}) {
    for (const ParameterSpec& spec : settingsBindings().specs()) declareParameter(spec);
  }

 protected:
  void doSetup() override {
    search_ = std::make_unique<Search>(sharedProblem(), seed(), parameters());
  }
  void doClear() override { search_.reset(); }
  PlannerStatus doSolve(const StopCondition& stop, const ProgressCallback& progress) override;

 private:
  /// A sequence tried, and how many times.
  struct Visited {
    StateSequence sequence;
    int visits = 0;
    int attempts = 0;  ///< initial guesses drawn so far (restarts go on where they stopped)
  };
  /// Everything one setup() to clear() keeps: made in doSetup, dropped in doClear.
  struct Search {
    Search(const std::shared_ptr<const Problem>& problem, std::uint64_t seed,
           const ParameterSet& parameters)
        : problem(problem),
          graph(*problem->graph),
          settings(settingsBindings().read(parameters)),
          extender(*problem, seed, extenderSettings(settings)),
          legs(*problem, extender, settings),
          rng(seed),
          waypointPhase(extender.profile().phase("waypoint-solve")) {
      const std::size_t nt = graph.transitions().size();
      penalty.assign(nt, 0.0);
      excluded.assign(nt, 0);
      failures.assign(nt, 0);
      legStats.assign(nt, TransitionStatistics{});
      for (std::size_t t = 0; t < nt; ++t) legStats[t].name = graph.transitions()[t].name;
    }

    std::shared_ptr<const Problem> problem;
    const Graph& graph;
    Settings settings;
    mrrt::TransitionExtender extender;
    LegPlanner legs;
    std::mt19937_64 rng;
    /// The stacked waypoint solves, beside the extender's phases (legs: projection,
    /// continuity, collision).
    int waypointPhase;
    std::optional<SequenceFinder> finder;
    std::vector<GoalTarget> targets;
    std::set<std::vector<TransitionIndex>> tried;
    std::vector<Visited> visited;
    std::vector<double> penalty;
    std::vector<char> excluded;
    std::vector<int> failures;
    std::vector<TransitionStatistics> legStats;
    std::set<StateIndex> statesReached;
    std::int64_t iterations = 0;
    std::size_t nodes = 0;
    std::int64_t sequencesTried = 0, sequenceVisits = 0, waypointSolves = 0,
                 waypointSolveFailures = 0, waypointRejections = 0, legsPlanned = 0,
                 legFailures = 0;
  };

  /// The cost of trying v again: its transitions' costs with their leg-failure penalties, plus
  /// sequence_penalty per visit; +inf when it uses an excluded transition.
  double sequenceCost(const Visited& v) const {
    const Search& s = *search_;
    double c = s.settings.sequencePenalty * v.visits;
    for (TransitionIndex t : v.sequence.transitions) {
      if (s.excluded[t]) return std::numeric_limits<double>::infinity();
      c += s.finder->baseCost(t) + s.penalty[t];
    }
    return c;
  }
  /// Why a sequence attempt ended.
  enum class Attempt { Solved, Failed, Stopped };
  Attempt trySequence(const StateSequence& seq, const GoalTarget& target, int& attempt,
                      const std::function<bool()>& shouldStop, const StopWatch& watch);
  bool validWaypoints(const StateSequence& seq, const std::vector<Vector>& qs);
  /// Whether the sequence ends in the target's state and can move the objects it moves.
  bool reaches(const StateSequence& seq, const GoalTarget& target) const {
    return seq.states.back() == target.state && canMoveObjects(search_->graph, seq, target.objects);
  }
  /// Plans the leg along t from a to b; null (counted, t penalized) when it fails.
  ConstrainedPath::Ptr planLeg(TransitionIndex t, const Vector& a, const Vector& b,
                               const std::function<bool()>& shouldStop, bool& stopped);
  void finish(const StopWatch& watch, PathVector::Ptr path);

  std::unique_ptr<Search> search_;
};

PlannerStatus GraphSearch::doSolve(const StopCondition& stop, const ProgressCallback& progress) {
  Search& s = *search_;
  const Problem& p = problem();
  StopWatch watch(stop);
  PlannerStatus status = PlannerStatus::IterationLimit;
  double lastReport = -1.0;
  auto report = [&](bool force) {
    if (!progress) return;
    const double now = watch.elapsed();
    if (!force && now - lastReport < kReportPeriod) return;
    lastReport = now;
    Progress pr;
    pr.iterations = s.iterations;
    pr.nodes = s.nodes;
    pr.connectedComponents = 0;
    pr.statesReached = s.statesReached.size();
    pr.elapsed = now;
    progress(pr);
  };
  const std::function<bool()> shouldStop = [&] {
    report(false);
    return watch.shouldStop(s.iterations, status);
  };
  if (stop.cancel && stop.cancel->load()) {
    finish(watch, nullptr);
    return PlannerStatus::Cancelled;
  }
  if (!s.finder) {
    const auto s0 = s.graph.stateOf(p.initial, membershipTolerance(s.graph));
    if (!s0 || !s.extender.validConfiguration(p.initial, *s0)) {
      finish(watch, nullptr);
      return PlannerStatus::InvalidStart;
    }
    for (std::size_t g = 0; g < p.goalConfigurations.size(); ++g) {
      const Vector& q = p.goalConfigurations[g];
      const auto sg = s.graph.stateOf(q, membershipTolerance(s.graph));
      if (sg && s.extender.validConfiguration(q, *sg))
        s.targets.push_back({*sg, static_cast<int>(g), objectsMoved(*p.model, p.initial, q)});
    }
    if (generatesGoals(p)) {
      Vector reference = p.initial;
      applyGoalJointValues(p, reference);
      const std::vector<int> moved = objectsMoved(*p.model, p.initial, reference);
      for (StateIndex g : goalGenerationStates(p)) s.targets.push_back({g, -1, moved});
    }
    if (s.targets.empty()) {
      finish(watch, nullptr);
      return PlannerStatus::InvalidGoal;
    }
    std::vector<StateIndex> goalStates;
    bool goalInStartState = false;
    for (const GoalTarget& t : s.targets) {
      goalStates.push_back(t.state);
      goalInStartState = goalInStartState || (t.state == *s0 && t.configuration >= 0);
    }
    s.finder.emplace(
        s.graph, *s0, goalStates,
        SequenceOptions{s.settings.levelSets, s.settings.maxSequenceLength, goalInStartState});
    s.statesReached.insert(*s0);
  }
  report(true);
  const auto acceptable = [&](const StateSequence& q) {
    return std::any_of(s.targets.begin(), s.targets.end(),
                       [&](const GoalTarget& t) { return reaches(q, t); });
  };
  while (!shouldStop()) {
    // The next sequence: the cheapest of the next one not yet tried (under the current
    // transition penalties) and the ones tried, each of which costs sequence_penalty more per
    // visit that failed; equal costs go to the new one.
    const auto fresh = s.finder->shortest(s.penalty, s.excluded, s.tried, acceptable);
    int revisit = -1;
    double revisitCost = std::numeric_limits<double>::infinity();
    for (std::size_t v = 0; v < s.visited.size(); ++v) {
      const double c = sequenceCost(s.visited[v]);
      if (c < revisitCost) revisitCost = c, revisit = static_cast<int>(v);
    }
    if (!fresh && revisit < 0) {
      if (s.visited.empty() && s.tried.empty()) {
        // No sequence of the graph leads from the start's state to a goal state.
        finish(watch, nullptr);
        report(true);
        return PlannerStatus::InvalidGoal;
      }
      break;  // every sequence left uses an excluded transition
    }
    Visited* visit = nullptr;
    if (fresh && (revisit < 0 || fresh->cost <= revisitCost)) {
      s.tried.insert(fresh->transitions);
      s.visited.push_back({*fresh, 0, 0});
      ++s.sequencesTried;
      visit = &s.visited.back();
    } else {
      visit = &s.visited[revisit];
    }
    ++visit->visits;
    ++s.sequenceVisits;
    const StateSequence seq = visit->sequence;
    int& attempts = visit->attempts;
    for (const GoalTarget& target : s.targets) {
      if (!reaches(seq, target)) continue;
      const Attempt a = trySequence(seq, target, attempts, shouldStop, watch);
      if (a == Attempt::Stopped) break;
      if (a == Attempt::Solved) {
        report(true);
        return PlannerStatus::Solved;
      }
    }
  }
  finish(watch, nullptr);
  report(true);
  return status;
}

GraphSearch::Attempt GraphSearch::trySequence(const StateSequence& seq, const GoalTarget& target,
                                              int& attempt, const std::function<bool()>& shouldStop,
                                              const StopWatch& watch) {
  Search& s = *search_;
  const Problem& p = problem();
  const Vector* goal =
      target.configuration >= 0 ? &p.goalConfigurations[target.configuration] : nullptr;
  const int n = static_cast<int>(seq.transitions.size());
  // A sequence without transitions needs a goal configuration in the start's leaf.
  if (n == 0 && !goal) return Attempt::Failed;
  std::optional<WaypointProblem> waypoints;
  try {
    waypoints.emplace(p, seq, goal);
  } catch (const std::invalid_argument&) {
    return Attempt::Failed;  // the goal state has no loop to reach the goal configuration in
  }
  const double threshold = p.projection.errorThreshold;
  for (int solution = 0; solution < s.settings.waypointSolutions; ++solution) {
    std::vector<Vector> qs;
    bool found = n == 0;
    for (int restart = 0; restart < s.settings.restarts && !found; ++restart) {
      qs = waypoints->initialGuess(attempt++, s.rng);
      ++s.waypointSolves;
      ++s.iterations;
      const WaypointSolveResult r = [&] {
        const PhaseProfile::Scope timed(s.extender.profile(), s.waypointPhase);
        return waypoints->solve(qs, threshold, s.settings.newtonIterations, shouldStop);
      }();
      if (r.stopped) return Attempt::Stopped;
      if (!r.converged) {
        ++s.waypointSolveFailures;
        continue;
      }
      if (!validWaypoints(seq, qs)) {
        ++s.waypointRejections;
        continue;
      }
      found = true;
    }
    if (!found) return Attempt::Failed;
    for (StateIndex st : seq.states) s.statesReached.insert(st);
    std::vector<PathPtr> segments;
    Vector current = p.initial;
    bool stopped = false, failed = false;
    for (int i = 0; i < n && !failed; ++i) {
      const auto leg = planLeg(seq.transitions[i], current, qs[i], shouldStop, stopped);
      if (stopped) return Attempt::Stopped;
      if (!leg) {
        failed = true;
        break;
      }
      current = leg->end();
      segments.push_back(leg);
    }
    if (!failed && goal) {
      const auto leg = planLeg(waypoints->goalLoop(), current, *goal, shouldStop, stopped);
      if (stopped) return Attempt::Stopped;
      if (!leg) failed = true;
      if (leg) segments.push_back(leg);
    }
    if (failed) {
      if (n == 0) return Attempt::Failed;
      continue;  // another waypoint solution
    }
    const PathVector::Ptr path = PathVector::create(std::move(segments));
    finish(watch, path);
    return Attempt::Solved;
  }
  return Attempt::Failed;
}

bool GraphSearch::validWaypoints(const StateSequence& seq, const std::vector<Vector>& qs) {
  Search& s = *search_;
  const Model& m = *problem().model;
  for (std::size_t i = 0; i < qs.size(); ++i) {
    const StateIndex st = seq.states[i + 1];
    if (!withinBounds(m, qs[i], 1e-9) ||
        !s.graph.contains(st, qs[i], membershipTolerance(s.graph)) ||
        !s.extender.validConfiguration(qs[i], st))
      return false;
  }
  return true;
}

ConstrainedPath::Ptr GraphSearch::planLeg(TransitionIndex t, const Vector& a, const Vector& b,
                                          const std::function<bool()>& shouldStop, bool& stopped) {
  Search& s = *search_;
  ++s.legsPlanned;
  ++s.legStats[t].tries;
  const LegResult r = s.legs.plan(t, a, b, s.settings.legIterations, s.rng, [&] {
    ++s.iterations;
    return shouldStop();
  });
  s.nodes += r.nodes;
  stopped = r.stopped;
  if (stopped) return nullptr;
  const Transition& tr = s.graph.transition(t);
  bool ok = r.path && s.graph.contains(tr.to, r.path->end(), membershipTolerance(s.graph));
  if (ok && tr.isLevelSet()) {
    // Level-set legs are checked once more as a whole (their contact is made at the end).
    PathValidationResult vres;
    ok = s.extender.validate(t, *r.path, vres);
  }
  if (!ok) {
    ++s.legFailures;
    ++s.legStats[t].collisionFailures;
    s.penalty[t] += s.settings.failurePenalty;
    if (s.settings.maxTransitionFailures > 0 && ++s.failures[t] >= s.settings.maxTransitionFailures)
      s.excluded[t] = 1;
    return nullptr;
  }
  ++s.legStats[t].successes;
  return r.path;
}

void GraphSearch::finish(const StopWatch& watch, PathVector::Ptr path) {
  const Search& s = *search_;
  PlannerStatistics& st = mutableStatistics();
  st = PlannerStatistics();
  st.time = watch.elapsed();
  st.iterations = s.iterations;
  st.nodes = s.nodes;
  st.statesReached = s.statesReached.size();
  st.transitions = s.legStats;
  st.profile = s.extender.profile().phases();
  st.counters = {{"sequences_tried", s.sequencesTried},
                 {"sequence_visits", s.sequenceVisits},
                 {"waypoint_solves", s.waypointSolves},
                 {"waypoint_solve_failures", s.waypointSolveFailures},
                 {"waypoint_rejections", s.waypointRejections},
                 {"legs_planned", s.legsPlanned},
                 {"leg_failures", s.legFailures}};
  if (path) {
    st.pathLength = path->length();
    setSolution(path);
  }
}

Planner* createGraphSearch() {
  return new GraphSearch();
}

}  // namespace
}  // namespace afford

static const AffordPluginFactory kFactories[] = {
    {"graph-search", AFFORD_PLUGIN_PLANNER, "0.1.0",
     "Graph search over state sequences with a stacked waypoint solve (after StatesPathFinder)",
     &afford::createGraphSearch, nullptr}};
AFFORD_DEFINE_PLUGIN("afford-graph-search", kFactories)
