/// @file mrrt.cpp
/// Manipulation-RRT with crossed-foliation handling (seed 001 Algorithms 6.1 and 6.2; seed 000
/// "Manipulation RRT", "Crossed foliation issue"; Mirabel & Lamiraux, ICRA 2017). See
/// plugins/mrrt/README.md for the algorithm as implemented and its parameters.
#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <numeric>
#include <random>
#include <string>
#include <vector>

#include "afford/cell/cell.hpp"
#include "afford/constraints/continuity.hpp"
#include "afford/constraints/functions.hpp"
#include "afford/constraints/solver.hpp"
#include "afford/graph/graph.hpp"
#include "afford/model/configuration.hpp"
#include "afford/planning/collision_filter.hpp"
#include "afford/planning/path.hpp"
#include "afford/planning/planner.hpp"
#include "afford/planning/plugin.hpp"
#include "afford/planning/validation.hpp"

namespace afford {
namespace {

constexpr double kStateTolerance = 1e-6;

struct Node {
  Vector q;
  StateIndex state = -1;
  int leaf = -1;  ///< index into MRRT::leaves_
  int goal = -1;  ///< index of the goal configuration it is, or -1
};

/// An edge of the roadmap: `forward` goes from node `a` to node `b` (labelled with its
/// transition), `backward` from b to a (labelled with the reverse transition, null when the
/// transition has no reverse).
struct Edge {
  int a = -1, b = -1;
  PathPtr forward, backward;
};

/// A leaf reached: a state and the rhs of its parametrization (Graph::leafOf).
struct Leaf {
  StateIndex state = -1;
  Vector rhs;
  int representative = -1;  ///< first node inserted in this leaf
  std::size_t nodes = 0;
};

class MRRT final : public Planner {
 public:
  MRRT()
      : Planner(PlannerSpecs{"mrrt",
                             "Manipulation-RRT on the constraint graph with leaf tracking for the "
                             "crossed foliation (Mirabel & Lamiraux, ICRA 2017)",
                             true, true}) {
    declareParameter({"range",
                      ParameterType::Double,
                      0.8,
                      1e-3,
                      100.0,
                      {},
                      "largest Lie-group distance from q_near towards q_rand before projection"});
    declareParameter({"goal_bias",
                      ParameterType::Double,
                      0.1,
                      0.0,
                      1.0,
                      {},
                      "probability to take q_rand from a node of another connected component"});
    declareParameter({"max_nodes",
                      ParameterType::Int,
                      std::int64_t{20000},
                      2.0,
                      1e7,
                      {},
                      "roadmap size at which the planner stops growing (status IterationLimit)"});
    declareParameter({"leaf_tracking",
                      ParameterType::Bool,
                      true,
                      0,
                      1,
                      {},
                      "use level-set transitions towards leaves reached by other components "
                      "(crossed foliation)"});
    // 1 by default: on swap, 0.25 solved 0 of 1 seeds in 40 s and 1.0 solved 5 of 5 (median
    // 3.8 s, loaded machine); pick-place, drawer, flip, flip-crossed were as fast or faster.
    declareParameter({"level_set_probability",
                      ParameterType::Double,
                      1.0,
                      0.0,
                      1.0,
                      {},
                      "when leaf_tracking is on and q_near's state has level-set transitions, "
                      "probability to first try one towards another component's leaf (a "
                      "normal extension follows when it fails)"});
    declareParameter({"follow_level_sets",
                      ParameterType::Bool,
                      true,
                      0,
                      1,
                      {},
                      "with waypoints = chain, a level-set extension that ends in a waypoint "
                      "of the chain realizing the same grasp or release goes on along that "
                      "chain's next edges in the same iteration"});
    declareParameter({"leaf_first",
                      ParameterType::Double,
                      0.0,
                      0.0,
                      1.0,
                      {},
                      "probability that q_near is the nearest node of a leaf drawn uniformly "
                      "among the component's leaves, instead of the component's nearest node: "
                      "spreads extensions over the leaves (e_distri) rather than over space"});
    declareParameter({"goal_leaf_bias",
                      ParameterType::Double,
                      0.5,
                      0.0,
                      1.0,
                      {},
                      "probability that the start component extends from a leaf whose nodes "
                      "agree with a goal configuration on k objects placed where the goal has "
                      "them (k drawn among the levels reached, weight 2^k), its level-set "
                      "targets being the goal's placements: builds sequences of exact "
                      "placements (stack)"});
    declareParameter({"waypoints",
                      ParameterType::Choice,
                      std::string("chain"),
                      0,
                      0,
                      {"chain", "edge"},
                      "chain: a selected waypoint chain is expanded edge by edge in one "
                      "iteration; edge: one edge per iteration (later edges from waypoint nodes)"});
    declareParameter({"resting_objects",
                      ParameterType::Choice,
                      std::string("locked"),
                      0,
                      0,
                      {"locked", "constrained"},
                      "objects resting on a fixed support along motions and connections: locked "
                      "at their pose (explicit, six fewer unknowns each) or kept by their "
                      "placement and complement constraints (the graph's form; slower, same "
                      "solutions). Extension targets always use the graph's form"});
    declareParameter({"projector",
                      ParameterType::Choice,
                      std::string("progressive"),
                      0,
                      0,
                      {"progressive", "dichotomy"},
                      "continuous path projector along the transition's path constraints"});
    declareParameter({"validation",
                      ParameterType::Choice,
                      std::string("progressive"),
                      0,
                      0,
                      {"progressive", "dichotomy", "discretized"},
                      "path validation method (validation.hpp)"});
    declareParameter({"connect_attempts",
                      ParameterType::Int,
                      std::int64_t{4},
                      0,
                      1000,
                      {},
                      "per new node and other component: closest compatible nodes tried"});
    declareParameter({"goal_configurations",
                      ParameterType::Int,
                      std::int64_t{2},
                      1,
                      100,
                      {},
                      "goal configurations generated from goalJointValues (one more is "
                      "generated lazily every goal_period iterations while unsolved)"});
    declareParameter({"goal_period",
                      ParameterType::Int,
                      std::int64_t{500},
                      1,
                      1e9,
                      {},
                      "iterations between lazily generated goal configurations"});
    declareParameter({"hessian_samples",
                      ParameterType::Int,
                      std::int64_t{20},
                      0,
                      10000,
                      {},
                      "samples of the per-transition Hessian bound estimate (0: use "
                      "hessian_bound for every transition)"});
    declareParameter({"hessian_bound",
                      ParameterType::Double,
                      10.0,
                      1e-6,
                      1e9,
                      {},
                      "M of the continuity radius when not estimated"});
    declareParameter({"tolerance",
                      ParameterType::Double,
                      1e-4,
                      1e-7,
                      1.0,
                      {},
                      "continuous validation tolerance (m)"});
  }

 protected:
  void doSetup() override {
    const Problem& p = problem();
    graph_ = p.graph.get();
    model_ = p.model;
    weights_ = p.distanceWeights;
    validation_ = std::make_unique<ValidationModel>(p.collision);
    vdata_ = std::make_unique<ValidationData>(*validation_);
    filters_ = std::make_unique<CollisionFilters>(*graph_, *p.collision);
    landingData_ = std::make_unique<CollisionData>(*p.collision);
    landingKinematics_ = std::make_unique<Data>(*model_);
    seedKinematics_ = std::make_unique<Data>(*model_);
    // Long motions (not short, not level sets) are also checked with the containing state's
    // mask: the transition mask of an edge leaving a preplace waypoint skips the object against
    // its support along the whole transfer, which would let it pass through the table.
    // Level-set motions end in contact (the object placed, or grasped), which their transition
    // mask allows along the whole motion; strictMasks_ also applies the containing state's
    // mask, used on all but the end of the motion (see validate), so that the object does not
    // pass through its support, nor the fingers through the object, on the way.
    masks_.clear();
    strictMasks_.clear();
    landingOnly_.clear();
    for (int t = 0; t < static_cast<int>(graph_->transitions().size()); ++t) {
      const Transition& tr = graph_->transition(t);
      std::vector<char> mask = filters_->transition(t);
      std::vector<char> strict = mask;
      const std::vector<char>& inState = filters_->state(tr.containingState);
      for (std::size_t k = 0; k < strict.size(); ++k) strict[k] = strict[k] && inState[k];
      if (!tr.isShort && !tr.isLevelSet()) mask = strict;
      // Pairs the motion may bring into contact: skipped by its mask, checked in its state.
      std::vector<char> landing(mask.size(), 1);
      for (std::size_t k = 0; k < mask.size(); ++k) landing[k] = !(mask[k] && !strict[k]);
      landingOnly_.push_back(std::move(landing));
      masks_.push_back(std::move(mask));
      strictMasks_.push_back(std::move(strict));
    }
    rng_.seed(seed());
    const int nt = static_cast<int>(graph_->transitions().size());
    hessian_.clear();
    stats_.assign(nt, TransitionStatistics{});
    for (int t = 0; t < nt; ++t) stats_[t].name = graph_->transition(t).name;
    computeReverses();
    nodes_.clear();
    edges_.clear();
    leaves_.clear();
    parent_.clear();
    members_.clear();
    adjacency_.clear();
    levelSetTargets_.assign(nt, {});
    setupTargetParts();
    goalsGenerated_ = 0;
    goalCount_ = 0;
    initialConnectionsPending_ = false;
  }

  void doClear() override {
    nodes_.clear();
    edges_.clear();
    leaves_.clear();
    parent_.clear();
    members_.clear();
    adjacency_.clear();
    validation_.reset();
    vdata_.reset();
    filters_.reset();
    graph_ = nullptr;
  }

  PlannerStatus doSolve(const StopCondition& stop, const ProgressCallback& progress) override {
    StopWatch watch(stop);
    readParameters();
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
      pr.nodes = nodes_.size();
      pr.connectedComponents = componentCount();
      pr.statesReached = statesReached();
      pr.leavesReached = leaves_.size();
      pr.elapsed = now;
      progress(pr);
    };

    if (stop.cancel && stop.cancel->load()) {
      finish(watch, iteration, nullptr);
      return PlannerStatus::Cancelled;
    }
    // The start and the goals (a later solve() goes on growing the same roadmap).
    if (nodes_.empty()) {
      ConfigurationValidationResult cres;
      const auto s0 = graph_->stateOf(p.initial, kStateTolerance);
      if (!s0 || !validateConfiguration(*validation_, *vdata_, p.initial, cres, 1e-9,
                                        &filters_->state(*s0))) {
        finish(watch, iteration, nullptr);
        return PlannerStatus::InvalidStart;
      }
      addNode(p.initial, *s0, -1);
      for (const Vector& g : p.goalConfigurations) {
        const auto s = graph_->stateOf(g, kStateTolerance);
        if (s && validateConfiguration(*validation_, *vdata_, g, cres, 1e-9, &filters_->state(*s)))
          addNode(g, *s, goalCount_++);
      }
      initialConnectionsPending_ = true;
      for (int k = 0; k < goalConfigurations_; ++k) generateGoal();
    }
    if (goalCount_ == 0) {
      finish(watch, iteration, nullptr);
      return PlannerStatus::InvalidGoal;
    }
    report(true);

    while (true) {
      if (auto path = solutionPath()) {
        finish(watch, iteration, path);
        report(true);
        return PlannerStatus::Solved;
      }
      if (watch.shouldStop(iteration, status)) break;
      if (static_cast<std::int64_t>(nodes_.size()) >= maxNodes_) {
        status = PlannerStatus::IterationLimit;
        break;
      }
      ++iteration;
      if (generatesGoals(p) && iteration % goalPeriod_ == 0) generateGoal();
      if (initialConnectionsPending_) {
        // Iteration 1 first tries to connect the start and the goals directly.
        initialConnectionsPending_ = false;
        for (int n = 0; n < static_cast<int>(nodes_.size()); ++n) connectNode(n);
        if (solutionPath()) continue;
      }
      iterate(stop);
      report(false);
    }
    finish(watch, iteration, nullptr);
    report(true);
    return status;
  }

 private:
  // --- parameters -------------------------------------------------------------------------
  void readParameters() {
    const ParameterSet& ps = parameters();
    range_ = ps.getDouble("range");
    goalBias_ = ps.getDouble("goal_bias");
    maxNodes_ = ps.getInt("max_nodes");
    leafTracking_ = ps.getBool("leaf_tracking");
    levelSetProbability_ = ps.getDouble("level_set_probability");
    leafFirst_ = ps.getDouble("leaf_first");
    goalLeafBias_ = ps.getDouble("goal_leaf_bias");
    followLevelSets_ = ps.getBool("follow_level_sets");
    wholeChain_ = ps.getChoice("waypoints") == "chain";
    dichotomy_ = ps.getChoice("projector") == "dichotomy";
    resting_ = ps.getChoice("resting_objects") == "locked" ? RestingObjects::Locked
                                                           : RestingObjects::Constrained;
    const std::string& v = ps.getChoice("validation");
    request_ = PathValidationRequest();
    request_.method = v == "dichotomy"     ? ValidationMethod::Dichotomy
                      : v == "discretized" ? ValidationMethod::Discretized
                                           : ValidationMethod::Progressive;
    request_.tolerance = ps.getDouble("tolerance");
    connectAttempts_ = static_cast<int>(ps.getInt("connect_attempts"));
    goalConfigurations_ = static_cast<int>(ps.getInt("goal_configurations"));
    goalPeriod_ = ps.getInt("goal_period");
    hessianSamples_ = static_cast<int>(ps.getInt("hessian_samples"));
    hessianBound_ = ps.getDouble("hessian_bound");
  }

  // --- graph helpers ----------------------------------------------------------------------
  /// reverse_[t]: the transition running the same motions backwards (from t.to to t.from, same
  /// containing state and parametrization), or -1 (level sets). prefix_[t]: the transition
  /// labelling a cut prefix of a motion along t (from t.from to t.containingState), or -1.
  void computeReverses() {
    const auto& ts = graph_->transitions();
    const int nt = static_cast<int>(ts.size());
    reverse_.assign(nt, -1);
    prefix_.assign(nt, -1);
    auto sameSet = [](const ConstraintSet& a, const ConstraintSet& b) {
      return a.implicitConstraints == b.implicitConstraints &&
             a.explicitConstraints == b.explicitConstraints;
    };
    for (int t = 0; t < nt; ++t) {
      if (ts[t].isLevelSet()) continue;
      for (int r = 0; r < nt && reverse_[t] < 0; ++r)
        if (!ts[r].isLevelSet() && ts[r].from == ts[t].to && ts[r].to == ts[t].from &&
            ts[r].containingState == ts[t].containingState &&
            sameSet(ts[r].pathConstraints, ts[t].pathConstraints))
          reverse_[t] = r;
      for (int r = 0; r < nt && prefix_[t] < 0; ++r)
        if (!ts[r].isLevelSet() && ts[r].from == ts[t].from && ts[r].to == ts[t].containingState &&
            ts[r].containingState == ts[t].containingState &&
            sameSet(ts[r].pathConstraints, ts[t].pathConstraints))
          prefix_[t] = r;
    }
  }

  /// M for motions along t with `solver` (the motion's solver): estimated once per transition
  /// and set of locked resting objects, on that solver, which has no placement function for
  /// them — cheaper than on the graph's constraints (a quarter of a swap solve went there)
  /// and a bound of the constraints the motion is actually projected on.
  double hessianBound(TransitionIndex t, const Solver& solver) {
    std::vector<int> locked;
    for (const auto& x : solver.explicitConstraints())
      if (dynamic_cast<const ExplicitLockedJoint*>(x.get())) locked.push_back(x->outputJoint());
    std::sort(locked.begin(), locked.end());
    const auto key = std::make_pair(static_cast<int>(t), locked);
    if (const auto it = hessian_.find(key); it != hessian_.end()) return it->second;
    if (hessianSamples_ <= 0) return hessian_[key] = hessianBound_;
    SolverData data(solver);
    std::uint64_t salt = static_cast<std::uint64_t>(t);
    for (int j : locked) salt = salt * 1000003ull + static_cast<std::uint64_t>(j);
    std::mt19937_64 rng(seed() * 1000003ull + salt);
    HessianBoundOptions o;
    o.samples = hessianSamples_;
    return hessian_[key] = estimateHessianBound(solver, data, rng, o);
  }

  // --- roadmap ----------------------------------------------------------------------------
  int root(int c) {
    while (parent_[c] != c) c = parent_[c] = parent_[parent_[c]];
    return c;
  }
  void unite(int a, int b) {
    a = root(a);
    b = root(b);
    if (a == b) return;
    if (b < a) std::swap(a, b);  // the smaller root stays: the start's component is root 0
    parent_[b] = a;
    members_[a].insert(members_[a].end(), members_[b].begin(), members_[b].end());
    members_[b].clear();
  }
  std::size_t componentCount() {
    std::size_t n = 0;
    for (int i = 0; i < static_cast<int>(parent_.size()); ++i)
      if (parent_[i] == i) ++n;
    return n;
  }
  std::size_t statesReached() const {
    std::vector<char> seen(graph_->states().size(), 0);
    for (const Node& n : nodes_) seen[n.state] = 1;
    return static_cast<std::size_t>(std::count(seen.begin(), seen.end(), 1));
  }

  static Vector flatten(const std::vector<Vector>& parts) {
    Eigen::Index n = 0;
    for (const Vector& v : parts) n += v.size();
    Vector rhs(n);
    n = 0;
    for (const Vector& v : parts) {
      rhs.segment(n, v.size()) = v;
      n += v.size();
    }
    return rhs;
  }

  int leafIndex(StateIndex state, const Vector& q) {
    const Vector rhs = flatten(graph_->leafOf(graph_->state(state).parametrization, q));
    for (int i = 0; i < static_cast<int>(leaves_.size()); ++i)
      if (leaves_[i].state == state && leaves_[i].rhs.size() == rhs.size() &&
          (leaves_[i].rhs - rhs).norm() <= 1e-6)
        return i;
    leaves_.push_back(Leaf{state, rhs, -1, 0});
    return static_cast<int>(leaves_.size()) - 1;
  }

  /// A node in a new component.
  int addNode(const Vector& q, StateIndex state, int goal) {
    const int id = static_cast<int>(nodes_.size());
    Node n;
    n.q = q;
    n.state = state;
    n.goal = goal;
    n.leaf = leafIndex(state, q);
    Leaf& leaf = leaves_[n.leaf];
    if (leaf.representative < 0) leaf.representative = id;
    ++leaf.nodes;
    nodes_.push_back(std::move(n));
    parent_.push_back(id);
    members_.push_back({id});
    adjacency_.emplace_back();
    return id;
  }

  void addEdge(int a, int b, PathPtr forward) {
    Edge e;
    e.a = a;
    e.b = b;
    const int t = forward->transition();
    if (const auto* cp = dynamic_cast<const ConstrainedPath*>(forward.get());
        cp && reverse_[t] >= 0) {
      std::vector<Vector> w(cp->waypoints().rbegin(), cp->waypoints().rend());
      e.backward = ConstrainedPath::create(cp->sharedSolver(), std::move(w), cp->certified(),
                                           reverse_[t], cp->weights());
    }
    e.forward = std::move(forward);
    const int id = static_cast<int>(edges_.size());
    edges_.push_back(std::move(e));
    adjacency_[a].push_back(id);
    adjacency_[b].push_back(id);
    unite(a, b);
  }

  /// Whether any node of a goal configuration is in the start's component.
  PathVector::Ptr solutionPath() {
    const int r0 = root(0);
    int goalNode = -1;
    for (int n : members_[r0])
      if (nodes_[n].goal >= 0 && (goalNode < 0 || n < goalNode)) goalNode = n;
    if (goalNode < 0) return nullptr;
    // Breadth-first search from the start over traversable edge directions, in index order.
    std::vector<int> via(nodes_.size(), -2);
    std::vector<int> queue{0};
    via[0] = -1;
    for (std::size_t k = 0; k < queue.size(); ++k) {
      const int n = queue[k];
      if (n == goalNode) break;
      for (int e : adjacency_[n]) {
        const Edge& ed = edges_[e];
        const int other = ed.a == n ? ed.b : ed.a;
        const bool usable = ed.a == n ? true : ed.backward != nullptr;
        if (!usable || via[other] != -2) continue;
        via[other] = e;
        queue.push_back(other);
      }
    }
    if (via[goalNode] == -2) return nullptr;  // connected only through irreversible edges
    std::vector<PathPtr> segments;
    for (int n = goalNode; n != 0;) {
      const Edge& ed = edges_[via[n]];
      if (ed.b == n) {
        segments.push_back(ed.forward);
        n = ed.a;
      } else {
        segments.push_back(ed.backward);
        n = ed.b;
      }
    }
    std::reverse(segments.begin(), segments.end());
    try {
      return PathVector::create(std::move(segments), 1e-5);
    } catch (const std::invalid_argument&) {
      return nullptr;
    }
  }

  void finish(const StopWatch& watch, std::int64_t iterations, PathVector::Ptr path) {
    PlannerStatistics& s = mutableStatistics();
    s = PlannerStatistics();
    s.time = watch.elapsed();
    s.iterations = iterations;
    s.nodes = nodes_.size();
    s.connectedComponents = componentCount();
    s.statesReached = statesReached();
    s.leaves = leaves_.size();
    std::vector<std::size_t> perLeaf;
    for (const Leaf& l : leaves_) perLeaf.push_back(l.nodes);
    foliationEstimators(perLeaf, s.eDistribution, s.eFoliation);
    s.transitions = stats_;
    if (path) {
      s.pathLength = path->length();
      setSolution(path);
    }
  }

  // --- goals ------------------------------------------------------------------------------
  /// A goal configuration by projection: random q, goal joints set, projected onto a goal
  /// state's constraints with the goal joints locked, collision-checked. Tries 20 samples.
  void generateGoal() {
    const Problem& p = problem();
    if (!generatesGoals(p)) return;
    const Model& m = *model_;
    const ConstraintSet locks = goalJointLocks(p);
    const std::vector<StateIndex> freeStates = goalGenerationStates(p);
    if (freeStates.empty()) return;
    ConfigurationValidationResult cres;
    for (int attempt = 0; attempt < 20; ++attempt) {
      ++goalsGenerated_;
      const StateIndex s =
          freeStates[std::uniform_int_distribution<std::size_t>(0, freeStates.size() - 1)(rng_)];
      Vector q = randomConfiguration(m, rng_);
      applyGoalJointValues(p, q);
      Solver solver(model_, ConstraintSet::merged(graph_->state(s).constraints, locks));
      solver.setRightHandSideFromConfiguration(q);
      SolverData data(solver);
      if (!solver.solve(data, q).converged()) continue;
      if (graph_->stateOf(q, kStateTolerance) != s) continue;
      if (!validateConfiguration(*validation_, *vdata_, q, cres, 1e-9, &filters_->state(s)))
        continue;
      const int id = addNode(q, s, goalCount_++);
      if (!initialConnectionsPending_) connectNode(id);
      return;
    }
  }

  // --- one iteration ----------------------------------------------------------------------
  template <class T>
  const T& pick(const std::vector<T>& v) {
    return v[std::uniform_int_distribution<std::size_t>(0, v.size() - 1)(rng_)];
  }
  double uniform() { return std::uniform_real_distribution<double>(0.0, 1.0)(rng_); }

  void iterate(const StopCondition& stop) {
    const Model& m = *model_;
    // Component roots at the start of the iteration, in index order.
    std::vector<int> roots;
    for (int i = 0; i < static_cast<int>(parent_.size()); ++i)
      if (parent_[i] == i) roots.push_back(i);
    Vector qRand = randomConfiguration(m, rng_);
    const bool biased = roots.size() > 1 && uniform() < goalBias_;
    int biasNode = -1;
    if (biased)
      biasNode = std::uniform_int_distribution<int>(0, static_cast<int>(nodes_.size()) - 1)(rng_);
    for (int r : roots) {
      if (stop.cancel && stop.cancel->load()) return;
      if (root(r) != r) continue;  // merged during this iteration
      Vector target = qRand;
      if (biased && root(biasNode) != r) target = nodes_[biasNode].q;
      int leaf = -1;
      if (leafFirst_ > 0.0 && uniform() < leafFirst_) leaf = pickLeaf(r, [](int) { return true; });
      // Towards the goal: nodes of the start component that agree with a goal configuration
      // on k objects placed where the goal has them (exact placements the goal side cannot
      // make: its components have no level-set transitions), k drawn among the levels reached
      // with weight 2^k. Not only the best level: a state can be a dead end (the next cube of
      // the tower covered by one that has to come off first).
      int level = 0;
      if (leaf < 0 && r == root(0) && !targetParts_.empty() && goalLeafBias_ > 0.0 &&
          uniform() < goalLeafBias_) {
        updateNodeScores();
        std::vector<char> present(targetParts_.size() + 1, 0);
        for (int n : members_[r]) present[nodeScore_[n]] = 1;
        double total = 0.0;
        for (std::size_t k = 1; k < present.size(); ++k)
          if (present[k]) total += std::ldexp(1.0, static_cast<int>(k));
        double u = uniform() * total;
        for (std::size_t k = 1; k < present.size() && level == 0; ++k) {
          if (!present[k]) continue;
          u -= std::ldexp(1.0, static_cast<int>(k));
          if (u <= 0.0) level = static_cast<int>(k);
        }
        if (total > 0.0 && level == 0) level = static_cast<int>(present.size()) - 1;
        while (level > 0 && !present[level]) --level;
        // Every part as in the goal: head for a goal configuration (same leaf when it agrees
        // on every part), which the connection step can then reach.
        if (level == static_cast<int>(targetParts_.size())) {
          std::vector<int> goals;
          for (int n = 0; n < static_cast<int>(nodes_.size()); ++n)
            if (nodes_[n].goal >= 0 && root(n) != r) goals.push_back(n);
          if (!goals.empty()) target = nodes_[pick(goals)].q;
        }
        // A leaf of that level drawn uniformly, then its node nearest the sample: a dead-end
        // leaf explored at length (hundreds of nodes) no longer takes most of the draws.
        // (stack, 20 seeds: 18/20 in 60 s with the level's nearest node, 20/20 so).
        if (level > 0) leaf = pickLeaf(r, [&](int n) { return nodeScore_[n] == level; });
      }
      int near = -1;
      double best = std::numeric_limits<double>::infinity();
      for (int n : members_[r]) {
        if (leaf >= 0 && nodes_[n].leaf != leaf) continue;
        if (level > 0 && nodeScore_[n] != level) continue;
        const double d = distance(m, nodes_[n].q, target, weights_);
        if (d < best) {
          best = d, near = n;
        }
      }
      if (near < 0) continue;
      if (best > range_) target = interpolate(m, nodes_[near].q, target, range_ / best);
      towardsGoal_ = level > 0;
      extendFrom(near, target, r != root(0));
      towardsGoal_ = false;
    }
  }

  /// A leaf drawn uniformly among the distinct leaves of component r's nodes that satisfy
  /// `keep`. Precondition: at least one does.
  template <class Keep>
  int pickLeaf(int r, Keep keep) {
    std::vector<int> leaves;
    for (int n : members_[r])
      if (keep(n)) leaves.push_back(nodes_[n].leaf);
    std::sort(leaves.begin(), leaves.end());
    leaves.erase(std::unique(leaves.begin(), leaves.end()), leaves.end());
    return pick(leaves);
  }

  // --- target leaves and goal agreement -----------------------------------------------------
  /// The distinct target leaves of the level-set transitions (one per object's placement, shared
  /// by the releases of every handle of the object).
  void setupTargetParts() {
    targetParts_.clear();
    partOf_.assign(graph_->transitions().size(), -1);
    leafParts_.clear();
    nodeScore_.clear();
    goals_.clear();
    scoredGoals_ = -1;
    for (int t = 0; t < static_cast<int>(graph_->transitions().size()); ++t) {
      const Transition& tr = graph_->transition(t);
      if (!tr.isLevelSet()) continue;
      std::string key;
      for (const auto& c : tr.levelSet->targetLeaf.implicitConstraints) key += c->name() + ";";
      for (const auto& c : tr.levelSet->condition.implicitConstraints) key += c->name() + ";";
      int p = 0;
      while (p < static_cast<int>(targetParts_.size()) && targetParts_[p].key != key) ++p;
      if (p == static_cast<int>(targetParts_.size())) {
        TargetPart part;
        part.key = key;
        part.targetLeaf = &tr.levelSet->targetLeaf;
        part.condition = std::make_shared<Solver>(model_, tr.levelSet->condition);
        for (const auto& c : tr.levelSet->targetLeaf.implicitConstraints)
          if (const auto* f = dynamic_cast<const ContactPlacement*>(c->function().get()))
            part.placement = f;
        targetParts_.push_back(std::move(part));
      }
      partOf_[t] = p;
    }
  }

  /// Per target part: its value at q (flattened leafOf), or empty when the condition fails.
  std::vector<Vector> partValues(const Vector& q) const {
    std::vector<Vector> values;
    for (const TargetPart& part : targetParts_) {
      SolverData data(*part.condition);
      values.push_back(part.condition->isSatisfied(data, q, kStateTolerance)
                           ? flatten(graph_->leafOf(*part.targetLeaf, q))
                           : Vector());
    }
    return values;
  }

  static bool sameValue(const Vector& a, const Vector& b) {
    return a.size() > 0 && a.size() == b.size() && (a - b).norm() <= 1e-6;
  }

  /// Per target part: the world pose of the placed object's contact frame at q (kinematics
  /// already computed), or the identity for parts that are not placements.
  std::vector<SE3> partPoses(const Data& data) const {
    std::vector<SE3> poses;
    for (const TargetPart& part : targetParts_) {
      if (!part.placement) {
        poses.emplace_back();
        continue;
      }
      const AttachedFrame& f = part.placement->objectPolygons().front().frame;
      poses.push_back(data.oMi[f.joint] * f.placement);
    }
    return poses;
  }

  /// nodeScore_[n]: the largest number of target parts on which node n agrees with one goal
  /// configuration: a placed object where the goal has it in the world (its relative
  /// placement alone could be on a support that is not yet in place), other parts by value.
  /// Recomputed when goals are added.
  void updateNodeScores() {
    if (scoredGoals_ != goalCount_) {
      goals_.clear();
      for (const Node& n : nodes_)
        if (n.goal >= 0) {
          forwardKinematics(*model_, *landingKinematics_, n.q);
          goals_.push_back({partValues(n.q), partPoses(*landingKinematics_)});
        }
      nodeScore_.clear();
      scoredGoals_ = goalCount_;
    }
    while (leafParts_.size() < leaves_.size())
      leafParts_.push_back(partValues(nodes_[leaves_[leafParts_.size()].representative].q));
    while (nodeScore_.size() < nodes_.size()) {
      const Node& node = nodes_[nodeScore_.size()];
      const std::vector<Vector>& v = leafParts_[node.leaf];
      forwardKinematics(*model_, *landingKinematics_, node.q);
      const std::vector<SE3> poses = partPoses(*landingKinematics_);
      int score = 0;
      for (const GoalParts& g : goals_) {
        int agree = 0;
        for (std::size_t p = 0; p < v.size(); ++p) {
          if (v[p].size() == 0 || g.values[p].size() == 0) continue;
          if (targetParts_[p].placement)
            agree += (poses[p].t - g.poses[p].t).norm() <= 1e-5 &&
                     log3(g.poses[p].R.transpose() * poses[p].R).norm() <= 1e-5;
          else
            agree += sameValue(v[p], g.values[p]);
        }
        score = std::max(score, agree);
      }
      nodeScore_.push_back(score);
    }
  }

  /// Whether a target-leaf value of level-set transition t is the value of a goal configuration.
  bool isGoalValue(TransitionIndex t, const Vector& rhs) const {
    const int p = partOf_[t];
    for (const GoalParts& g : goals_)
      if (sameValue(rhs, g.values[p])) return true;
    return false;
  }

  /// Chooses a transition out of the node's state by weight (goal-side components only use
  /// reversible transitions: their motions are followed backwards) and extends.
  void extendFrom(int near, const Vector& target, bool goalSide) {
    const StateIndex s = nodes_[near].state;
    std::vector<TransitionIndex> normal, levelSets;
    for (TransitionIndex t : graph_->outgoing(s)) {
      const Transition& tr = graph_->transition(t);
      if (tr.isLevelSet()) {
        if (leafTracking_ && !goalSide && tr.weight > 0.0) levelSets.push_back(t);
      } else if (tr.weight > 0.0 && (!goalSide || reverse_[t] >= 0)) {
        normal.push_back(t);
      }
    }
    if (!levelSets.empty() && uniform() < levelSetProbability_) {
      if (extendLevelSet(near, pick(levelSets), target) >= 0) return;
    }
    if (normal.empty()) return;
    double total = 0.0;
    for (TransitionIndex t : normal) total += graph_->transition(t).weight;
    double u = uniform() * total;
    TransitionIndex chosen = normal.back();
    for (TransitionIndex t : normal) {
      u -= graph_->transition(t).weight;
      if (u <= 0.0) {
        chosen = t;
        break;
      }
    }
    followChain(near, chosen, target);
  }

  /// Extends along t and, with waypoints = chain, along the next edges of t's chain while
  /// each edge reaches its target state.
  void followChain(int current, TransitionIndex t, const Vector& target) {
    for (;;) {
      const Transition& tr = graph_->transition(t);
      // Targets keep the graph's constraints: locking resting objects here too made flip
      // need 4x the iterations (seeds 1, 3, 5: 3000+, 3000+, 1687 against 342, 138, 1464 with
      // paths and connections locked only); motions (pathSolver) are where the time goes.
      Solver solver = graph_->targetSolver(t, &nodes_[current].q);
      // Short (approach, lift) edges project from where the robot is; others towards target.
      Vector q = tr.isShort ? nodes_[current].q : target;
      const int next = extend(current, t, solver, q);
      if (next < 0 || !wholeChain_ || tr.chain < 0) return;
      const WaypointChain& chain = graph_->chain(tr.chain);
      if (tr.chainStep + 1 >= static_cast<int>(chain.edges.size())) return;
      if (nodes_[next].state != tr.to) return;  // a cut prefix
      current = next;
      t = chain.edges[tr.chainStep + 1];
    }
  }

  /// Crossed foliation: a level-set transition towards a leaf reached by another component.
  /// The target is drawn uniformly among the distinct *target leaves* (values of
  /// levelSet.targetLeaf, e.g. one object's placement) that other components reached, not
  /// among their state leaves: a goal-side component keeps the object it does not move at the
  /// same placement in hundreds of leaves, and drawing leaves would almost always offer that
  /// one placement (on swap, where it is occupied by the other box, 9 tries in 10).
  int extendLevelSet(int near, TransitionIndex t, const Vector& target) {
    const Transition& tr = graph_->transition(t);
    const int myRoot = root(near);
    LevelSetTargets& targets = levelSetTargets_[t];
    if (targets.groupOfLeaf.size() < leaves_.size()) {
      std::unique_ptr<Solver> condition;
      std::unique_ptr<SolverData> cdata;
      for (int l = static_cast<int>(targets.groupOfLeaf.size());
           l < static_cast<int>(leaves_.size()); ++l) {
        if (!condition) {
          condition = std::make_unique<Solver>(model_, tr.levelSet->condition);
          cdata = std::make_unique<SolverData>(*condition);
        }
        const Vector& q = nodes_[leaves_[l].representative].q;
        int group = -1;
        if (condition->isSatisfied(*cdata, q, kStateTolerance)) {
          const Vector rhs = flatten(graph_->leafOf(tr.levelSet->targetLeaf, q));
          for (int g = 0; g < static_cast<int>(targets.groups.size()) && group < 0; ++g)
            if ((targets.groups[g].rhs - rhs).norm() <= 1e-6) group = g;
          if (group < 0) {
            group = static_cast<int>(targets.groups.size());
            targets.groups.push_back({rhs, {}});
          }
          targets.groups[group].leaves.push_back(l);
        }
        targets.groupOfLeaf.push_back(group);
      }
    }
    // Groups with a leaf of another component, and those leaves.
    std::vector<std::vector<int>> candidates;
    for (const LevelSetTargets::Group& g : targets.groups) {
      std::vector<int> usable;
      for (int l : g.leaves)
        if (root(leaves_[l].representative) != myRoot) usable.push_back(l);
      if (!usable.empty()) candidates.push_back(std::move(usable));
    }
    if (candidates.empty()) return -1;
    if (towardsGoal_) {
      // Extending from the leaves closest to the goal: target the goal's own value.
      std::vector<std::vector<int>> goalValued;
      for (const auto& c : candidates)
        if (isGoalValue(t, targets.groups[targets.groupOfLeaf[c.front()]].rhs))
          goalValued.push_back(c);
      if (!goalValued.empty()) candidates = std::move(goalValued);
    }
    const int l = pick(pick(candidates));
    Solver solver = graph_->levelSetSolver(t, nodes_[near].q, nodes_[leaves_[l].representative].q);
    Vector q = target;
    seedLevelSetTarget(t, nodes_[near].q, nodes_[leaves_[l].representative].q, q);
    const int id = extend(near, t, solver, q);
    if (id < 0 || !wholeChain_ || !followLevelSets_ || tr.realizedBy < 0) return id;
    // The end is in a waypoint of the chain realizing the same grasp or release (see extend):
    // go on along that chain (open and retreat, or close and lift) in this iteration, as for a
    // chain selected normally; otherwise that one node must be drawn as q_near again, among
    // thousands, before the new leaf is left and can be connected in.
    const WaypointChain& chain = graph_->chain(tr.realizedBy);
    const auto at = std::find(chain.states.begin(), chain.states.end(), nodes_[id].state);
    const auto step = static_cast<std::size_t>(at - chain.states.begin());
    if (at != chain.states.end() && step < chain.edges.size())
      followChain(id, chain.edges[step], target);
    return id;
  }

  /// The start of a level-set target's projection, for a placement: the robot holding the
  /// object where the target leaf puts it, on its support as the support stands in q_near
  /// (the pose relative to the support taken from q_leaf). From q_rand the object is rarely
  /// above the support of the target leaf, so the placement's polygon pair, chosen by
  /// proximity, names another surface than the target's and the projection fails on the
  /// surface row. First an inverse-kinematics solve: t's target constraints without the
  /// object's placement, and its joint locked at that pose (the grasp makes it an output of
  /// the robot's joints); q is left alone when that fails or the object is not on a floating
  /// joint at the root.
  void seedLevelSetTarget(TransitionIndex t, const Vector& qNear, const Vector& qLeaf, Vector& q) {
    const int p = partOf_[t];
    if (p < 0 || !targetParts_[p].placement) return;
    const ContactPlacement& f = *targetParts_[p].placement;
    Data& leaf = *landingKinematics_;
    forwardKinematics(*model_, leaf, qLeaf);
    const auto [o, s] = f.selectPair(leaf);
    const JointIndex jo = f.objectPolygons()[o].frame.joint;
    const JointIndex js = f.supportPolygons()[s].frame.joint;
    const Joint& joint = model_->joints[jo];
    if (joint.type != JointType::Floating || joint.parent != 0) return;
    const SE3 supportToObject = leaf.oMi[js].inverse() * leaf.oMi[jo];
    forwardKinematics(*model_, *seedKinematics_, qNear);
    const SE3 world = seedKinematics_->oMi[js] * supportToObject;
    Vector pose(7);
    setFloatingPose(pose, 0, joint.placement.inverse() * world);
    ConstraintSet ik;
    for (const auto& c : graph_->transition(t).targetConstraints.implicitConstraints) {
      const auto* cp = dynamic_cast<const ContactPlacement*>(c->function().get());
      if (!cp || cp->objectPolygons().front().frame.joint != jo) ik.add(c);
    }
    for (const auto& c : graph_->transition(t).targetConstraints.explicitConstraints) ik.add(c);
    ik.merge(lockedJoint(*model_, joint.name));
    Solver solver(model_, ik);
    solver.setRightHandSideFromConfiguration(qNear);
    solver.setRightHandSide(joint.name, pose);
    SolverData data(solver);
    Vector seeded = q;
    setFloatingPose(seeded, joint.idxQ, joint.placement.inverse() * world);
    if (solver.solve(data, seeded).converged()) q = seeded;
  }

  /// Projects q with `targetSolver`, builds the continuous path along t's path constraints from
  /// the node, validates it and inserts the end of its longest valid prefix. Returns the new
  /// node or -1.
  int extend(int near, TransitionIndex t, const Solver& targetSolver, Vector& q) {
    TransitionStatistics& st = stats_[t];
    ++st.tries;
    SolverData tdata(targetSolver);
    if (!targetSolver.solve(tdata, q).converged() || !withinBounds(*model_, q, 1e-9)) {
      ++st.projectionFailures;
      return -1;
    }
    const Transition& tr = graph_->transition(t);
    const Vector& qNear = nodes_[near].q;
    const Solver pathSolver = graph_->pathSolver(t, &qNear, SolverOptions(), resting_);
    bool complete = false;
    ConstrainedPath::Ptr path = projectPath(t, pathSolver, qNear, q, complete);
    if (!path) {
      ++st.continuityFailures;
      return -1;
    }
    PathValidationResult vres;
    const bool valid = validate(t, *path, vres);
    PathPtr kept = valid ? PathPtr(path) : vres.validPart;
    if (!valid) complete = false;
    if (!kept || kept->length() < 1e-3) {
      if (valid)
        ++st.continuityFailures;
      else
        ++st.collisionFailures;
      return -1;
    }
    StateIndex endState = tr.to;
    TransitionIndex label = t;
    if (!complete) {
      // A prefix lies in the containing state: labelled by the transition into it, if any.
      if (tr.isShort || prefix_[t] < 0) {
        ++st.collisionFailures;
        return -1;
      }
      label = prefix_[t];
      endState = tr.containingState;
    }
    const Vector qEnd = kept->end();
    if (complete && tr.isLevelSet() && tr.realizedBy >= 0) {
      // A level-set target is in both leaves: the object grasped and placed. It is in the
      // grasp-while-placed waypoint of the chain realizing the same grasp or release, whose
      // edges (lift, retreat) are the ones that may leave it; the node is put in that state.
      const auto& chainStates = graph_->chain(tr.realizedBy).states;
      const auto s = graph_->stateOf(qEnd, kStateTolerance);
      if (s && std::find(chainStates.begin(), chainStates.end(), *s) != chainStates.end())
        endState = *s;
    }
    if (!graph_->contains(endState, qEnd, kStateTolerance)) {
      ++st.projectionFailures;
      return -1;
    }
    if (label != t) kept = relabel(kept, label);
    if (!kept) return -1;
    ++st.successes;
    const int id = addNode(qEnd, endState, -1);
    addEdge(near, id, kept);
    connectNode(id);
    return id;
  }

  /// Continuous validation with the transition's collision mask (see doSetup).
  bool validate(TransitionIndex t, const Path& path, PathValidationResult& result) {
    PathValidationRequest request = request_;
    request.ignoredPairs = &masks_[t];
    if (!validatePath(*validation_, *vdata_, path, request, result)) return false;
    if (!graph_->transition(t).isLevelSet()) return true;
    // The contact of a level-set motion is made in the last kContactApproach of its length;
    // before that, the containing state's pairs are checked too.
    const double length = path.length();
    const double head = length * (1.0 - kContactApproach);
    if (head <= 0.0) return true;
    const PathPtr part = path.extract(0.0, head);
    if (!part) return false;
    request.ignoredPairs = &strictMasks_[t];
    PathValidationResult strict;
    if (!validatePath(*validation_, *vdata_, *part, request, strict)) {
      result = strict;  // its valid part is a prefix of `path` too
      return false;
    }
    if (graph_->transition(t).kind != TransitionKind::Release) return true;
    // The released object lands in the tail, where its pair with the support is not checked
    // continuously: it must touch, not sink (the joint-space motion can dip a corner into the
    // table before the end: 6e-5 m on flip-crossed seed 7). Sampled with contact depths.
    CollisionRequest creq;
    creq.validateConfiguration = false;
    creq.stopAtFirstCollision = false;
    creq.enableContact = true;
    creq.ignoredPairs = &landingOnly_[t];
    Vector q;
    for (int k = 0; k <= kLandingSamples; ++k) {
      path.eval(head + (length - head) * k / kLandingSamples, q);
      if (!checkCollision(*problem().collision, *landingData_, *model_, *landingKinematics_, q,
                          creq, landingResult_))
        continue;
      for (const CollisionContact& c : landingResult_.contacts)
        if (!c.withinMarginOnly && c.penetrationDepth > kRestingDepth) {
          result.status = Validity::Collision;
          result.validPart = nullptr;
          return false;
        }
    }
    return true;
  }

  PathPtr relabel(const PathPtr& path, TransitionIndex label) {
    const auto* cp = dynamic_cast<const ConstrainedPath*>(path.get());
    if (!cp) return nullptr;
    return ConstrainedPath::create(cp->sharedSolver(), cp->waypoints(), cp->certified(), label,
                                   cp->weights());
  }

  ConstrainedPath::Ptr projectPath(TransitionIndex t, const Solver& solver, const Vector& q0,
                                   const Vector& q1, bool& complete) {
    SolverData data(solver);
    ProjectorOptions o;
    o.hessianBound = hessianBound(t, solver);
    o.maxSamples = 2000;
    const ProjectedPath pp = dichotomy_ ? projectDichotomy(solver, data, q0, q1, o)
                                        : projectProgressive(solver, data, q0, q1, o);
    complete = pp.complete();
    if (complete && distance(*model_, pp.configurations.back(), q1) > 1e-6) complete = false;
    if (pp.configurations.size() < 2) return nullptr;
    return ConstrainedPath::fromProjection(solver, pp, t, weights_);
  }

  /// Tries to connect node n to the closest compatible nodes of every other component: nodes in
  /// the target state of a (non level-set) transition out of n's state that satisfy its path
  /// constraints with the rhs of n (same leaf), through a straight constrained path.
  void connectNode(int n) {
    if (connectAttempts_ <= 0) return;
    const StateIndex s = nodes_[n].state;
    for (TransitionIndex t : graph_->outgoing(s)) {
      const Transition& tr = graph_->transition(t);
      if (tr.isLevelSet()) continue;
      const Solver pathSolver = graph_->pathSolver(t, &nodes_[n].q, SolverOptions(), resting_);
      SolverData pdata(pathSolver);
      // Candidates by component, closest first.
      std::vector<std::pair<double, int>> cand;
      for (int m = 0; m < static_cast<int>(nodes_.size()); ++m) {
        if (nodes_[m].state != tr.to || root(m) == root(n)) continue;
        if (tr.to == s && nodes_[m].leaf != nodes_[n].leaf) continue;
        cand.emplace_back(distance(*model_, nodes_[n].q, nodes_[m].q, weights_), m);
      }
      std::sort(cand.begin(), cand.end());
      std::vector<std::pair<int, int>> triesPerRoot;  // (root, tries)
      for (const auto& [d, m] : cand) {
        const int rm = root(m);
        if (rm == root(n)) continue;
        auto it = std::find_if(triesPerRoot.begin(), triesPerRoot.end(),
                               [&](const auto& p) { return p.first == rm; });
        if (it == triesPerRoot.end()) {
          triesPerRoot.emplace_back(rm, 0);
          it = triesPerRoot.end() - 1;
        }
        if (it->second >= connectAttempts_) continue;
        if (!pathSolver.isSatisfied(pdata, nodes_[m].q, kStateTolerance)) continue;
        ++it->second;
        // Motions of a goal-side component are followed backwards: its edge must reverse.
        const bool towardsStart = root(m) == root(0);
        int a = n, b = m;
        TransitionIndex label = t;
        if (towardsStart) {
          if (reverse_[t] < 0) continue;
          a = m, b = n, label = reverse_[t];
        }
        const Solver solver = graph_->pathSolver(label, &nodes_[a].q, SolverOptions(), resting_);
        bool complete = false;
        ConstrainedPath::Ptr path = projectPath(label, solver, nodes_[a].q, nodes_[b].q, complete);
        ++stats_[label].tries;
        if (!path || !complete) {
          ++stats_[label].continuityFailures;
          continue;
        }
        PathValidationResult vres;
        if (!validate(label, *path, vres)) {
          ++stats_[label].collisionFailures;
          continue;
        }
        ++stats_[label].successes;
        addEdge(a, b, path);
      }
    }
  }

  // --- state ------------------------------------------------------------------------------
  const Graph* graph_ = nullptr;
  std::shared_ptr<const Model> model_;
  Vector weights_;
  std::unique_ptr<ValidationModel> validation_;
  std::unique_ptr<ValidationData> vdata_;
  std::unique_ptr<CollisionFilters> filters_;
  std::vector<std::vector<char>> masks_, strictMasks_, landingOnly_;
  /// Samples of a release's landing, and the depth the solution checker accepts for an object
  /// resting on its support (SolutionCheckOptions::restingDepth).
  static constexpr int kLandingSamples = 200;
  static constexpr double kRestingDepth = 1e-5;
  std::unique_ptr<CollisionData> landingData_;
  std::unique_ptr<Data> landingKinematics_, seedKinematics_;
  CollisionResult landingResult_;
  /// Fraction of a level-set motion, at its end, within which the contact it makes may appear.
  static constexpr double kContactApproach = 0.25;
  std::mt19937_64 rng_;
  std::map<std::pair<int, std::vector<int>>, double> hessian_;
  std::vector<TransitionStatistics> stats_;
  std::vector<TransitionIndex> reverse_, prefix_;
  std::vector<Node> nodes_;
  std::vector<Edge> edges_;
  std::vector<Leaf> leaves_;
  std::vector<int> parent_;
  std::vector<std::vector<int>> members_;
  std::vector<std::vector<int>> adjacency_;
  /// Per level-set transition: the distinct target leaves among the leaves reached (grown as
  /// leaves are added; a leaf's representative never changes).
  struct LevelSetTargets {
    struct Group {
      Vector rhs;
      std::vector<int> leaves;
    };
    std::vector<Group> groups;
    std::vector<int> groupOfLeaf;  ///< per leaf: its group, -1 when the condition fails
  };
  std::vector<LevelSetTargets> levelSetTargets_;
  /// A level-set target leaf shared by transitions (one object's placement): its constraints
  /// and the condition under which a configuration has a value for it.
  struct TargetPart {
    std::string key;
    const ConstraintSet* targetLeaf = nullptr;  ///< owned by the graph
    std::shared_ptr<Solver> condition;
    /// An object's placement: its function (owned by the graph), or null. Agreement with a
    /// goal is then in world poses of its first contact polygon.
    const ContactPlacement* placement = nullptr;
  };
  struct GoalParts {
    std::vector<Vector> values;
    std::vector<SE3> poses;
  };
  std::vector<TargetPart> targetParts_;
  std::vector<int> partOf_;                     ///< per transition: its part, or -1
  std::vector<std::vector<Vector>> leafParts_;  ///< per leaf: partValues of its representative
  std::vector<int> nodeScore_;                  ///< per node (updateNodeScores)
  std::vector<GoalParts> goals_;                ///< per goal node
  int scoredGoals_ = -1;
  bool towardsGoal_ = false;
  int goalCount_ = 0;
  bool initialConnectionsPending_ = false;
  std::int64_t goalsGenerated_ = 0;
  // parameters
  double range_ = 0.8, goalBias_ = 0.1, levelSetProbability_ = 1.0, hessianBound_ = 10.0,
         leafFirst_ = 0.0, goalLeafBias_ = 0.5;
  std::int64_t maxNodes_ = 20000, goalPeriod_ = 500;
  bool leafTracking_ = true, wholeChain_ = true, dichotomy_ = false, followLevelSets_ = true;
  int connectAttempts_ = 4, goalConfigurations_ = 2, hessianSamples_ = 20;
  RestingObjects resting_ = RestingObjects::Locked;
  PathValidationRequest request_;
};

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
