#include "afford/graph/graph.hpp"

#include <algorithm>
#include <stdexcept>

namespace afford {

const char* toString(WaypointKind kind) {
  switch (kind) {
    case WaypointKind::None:
      return "none";
    case WaypointKind::Pregrasp:
      return "pregrasp";
    case WaypointKind::GraspWhilePlaced:
      return "grasp-while-placed";
    case WaypointKind::Preplace:
      return "preplace";
  }
  return "?";
}

const char* toString(TransitionKind kind) {
  switch (kind) {
    case TransitionKind::Transit:
      return "transit";
    case TransitionKind::Transfer:
      return "transfer";
    case TransitionKind::Grasp:
      return "grasp";
    case TransitionKind::Release:
      return "release";
  }
  return "?";
}

int State::numberOfGrasps() const {
  int n = 0;
  for (int h : assignment)
    if (h >= 0) ++n;
  // A grasp-while-placed or preplace waypoint holds the new grasp too.
  if (waypoint == WaypointKind::GraspWhilePlaced || waypoint == WaypointKind::Preplace) ++n;
  return n;
}

std::vector<std::string> constraintNames(const ConstraintSet& set) {
  std::vector<std::string> out;
  for (const auto& c : set.implicitConstraints) out.push_back(c->name());
  for (const auto& c : set.explicitConstraints) out.push_back(c->name() + " (explicit)");
  return out;
}

Graph::Graph(std::shared_ptr<const Model> model, std::vector<State> states,
             std::vector<Transition> transitions, std::vector<WaypointChain> chains,
             std::vector<std::string> warnings, SolverOptions projection)
    : model_(std::move(model)),
      states_(std::move(states)),
      transitions_(std::move(transitions)),
      chains_(std::move(chains)),
      warnings_(std::move(warnings)),
      projection_(projection) {
  if (!model_) throw std::invalid_argument("constraint graph: null model");
  const int ns = static_cast<int>(states_.size());
  const int nt = static_cast<int>(transitions_.size());
  const auto checkState = [&](StateIndex s, const std::string& what) {
    if (s < 0 || s >= ns)
      throw std::invalid_argument("constraint graph: " + what + " names state " +
                                  std::to_string(s) + " of " + std::to_string(ns));
  };
  for (StateIndex i = 0; i < ns; ++i) {
    if (!stateByName_.emplace(states_[i].name, i).second)
      throw std::invalid_argument("constraint graph: two states named '" + states_[i].name + "'");
  }
  outgoing_.resize(ns);
  for (TransitionIndex i = 0; i < nt; ++i) {
    const Transition& t = transitions_[i];
    checkState(t.from, "transition '" + t.name + "'");
    checkState(t.to, "transition '" + t.name + "'");
    checkState(t.containingState, "transition '" + t.name + "'");
    if (t.weight < 0.0 || !(t.weight == t.weight))
      throw std::invalid_argument("constraint graph: transition '" + t.name +
                                  "' has a negative weight");
    if (!transitionByName_.emplace(t.name, i).second)
      throw std::invalid_argument("constraint graph: two transitions named '" + t.name + "'");
    outgoing_[t.from].push_back(i);
  }
  for (ChainIndex i = 0; i < static_cast<int>(chains_.size()); ++i) {
    const WaypointChain& c = chains_[i];
    if (c.states.size() != c.edges.size() + 1 || c.edges.empty())
      throw std::invalid_argument("constraint graph: chain '" + c.name + "' is malformed");
    for (std::size_t k = 0; k < c.edges.size(); ++k) {
      if (c.edges[k] < 0 || c.edges[k] >= nt)
        throw std::invalid_argument("constraint graph: chain '" + c.name + "' names no edge");
      const Transition& e = transitions_[c.edges[k]];
      if (e.from != c.states[k] || e.to != c.states[k + 1])
        throw std::invalid_argument("constraint graph: chain '" + c.name + "' edge '" + e.name +
                                    "' does not join its waypoints");
    }
    if (!chainByName_.emplace(c.name, i).second)
      throw std::invalid_argument("constraint graph: two chains named '" + c.name + "'");
  }
  priority_.resize(ns);
  for (StateIndex i = 0; i < ns; ++i) priority_[i] = i;
  std::stable_sort(priority_.begin(), priority_.end(), [&](StateIndex a, StateIndex b) {
    const State& sa = states_[a];
    const State& sb = states_[b];
    if (sa.numberOfGrasps() != sb.numberOfGrasps())
      return sa.numberOfGrasps() > sb.numberOfGrasps();
    return sa.isWaypoint() && !sb.isWaypoint();
  });
  for (int rank = 0; rank < ns; ++rank) states_[priority_[rank]].priority = rank;
  stateSolvers_.reserve(ns);
  for (const State& s : states_) stateSolvers_.emplace_back(model_, s.constraints, projection_);
}

std::optional<StateIndex> Graph::findState(const std::string& name) const {
  auto it = stateByName_.find(name);
  if (it == stateByName_.end()) return std::nullopt;
  return it->second;
}
std::optional<TransitionIndex> Graph::findTransition(const std::string& name) const {
  auto it = transitionByName_.find(name);
  if (it == transitionByName_.end()) return std::nullopt;
  return it->second;
}
std::optional<ChainIndex> Graph::findChain(const std::string& name) const {
  auto it = chainByName_.find(name);
  if (it == chainByName_.end()) return std::nullopt;
  return it->second;
}

int Graph::numberOfGraspStates() const {
  return static_cast<int>(std::count_if(states_.begin(), states_.end(),
                                        [](const State& s) { return !s.isWaypoint(); }));
}

bool Graph::contains(StateIndex state, const Vector& q, double tolerance) const {
  Solver solver = stateSolvers_.at(state);
  solver.setRightHandSideFromConfiguration(q);
  SolverData data(solver);
  return solver.errorNorm(data, q) <= tolerance;
}

std::optional<StateIndex> Graph::stateOf(const Vector& q, double tolerance,
                                         bool includeWaypoints) const {
  for (StateIndex s : priority_) {
    if (!includeWaypoints && states_[s].isWaypoint()) continue;
    if (contains(s, q, tolerance)) return s;
  }
  return std::nullopt;
}

namespace {
Solver solverFrom(const std::shared_ptr<const Model>& model, const ConstraintSet& set,
                  const Vector* qStart, const SolverOptions& options, RestingObjects resting) {
  if (!qStart) return Solver(model, set, options);
  Solver solver(model,
                resting == RestingObjects::Locked ? lockRestingObjects(*model, set, *qStart) : set,
                options);
  solver.setRightHandSideFromConfiguration(*qStart);
  return solver;
}
}  // namespace

Solver Graph::pathSolver(TransitionIndex t, const Vector* qStart,
                         const std::optional<SolverOptions>& options,
                         RestingObjects resting) const {
  return solverFrom(model_, transitions_.at(t).pathConstraints, qStart,
                    options.value_or(projection_), resting);
}

Solver Graph::targetSolver(TransitionIndex t, const Vector* qStart,
                           const std::optional<SolverOptions>& options,
                           RestingObjects resting) const {
  return solverFrom(model_, transitions_.at(t).targetConstraints, qStart,
                    options.value_or(projection_), resting);
}

std::vector<Vector> Graph::leafOf(const ConstraintSet& set, const Vector& q) const {
  Data data(*model_);
  std::vector<Vector> out;
  for (const auto& c : set.implicitConstraints)
    out.push_back(c->rightHandSideFromConfiguration(*model_, data, q));
  return out;
}

Solver Graph::levelSetSolver(TransitionIndex t, const Vector& qSource, const Vector& qLeaf,
                             const std::optional<SolverOptions>& options) const {
  const Transition& tr = transitions_.at(t);
  if (!tr.levelSet)
    throw std::invalid_argument("transition '" + tr.name + "' is not a level-set transition");
  return levelSetSolver(t, qSource, leafOf(tr.levelSet->targetLeaf, qLeaf), options);
}

Solver Graph::levelSetSolver(TransitionIndex t, const Vector& qSource,
                             const std::vector<Vector>& targetLeafRhs,
                             const std::optional<SolverOptions>& options) const {
  const Transition& tr = transitions_.at(t);
  if (!tr.levelSet)
    throw std::invalid_argument("transition '" + tr.name + "' is not a level-set transition");
  const auto& leaf = tr.levelSet->targetLeaf.implicitConstraints;
  if (targetLeafRhs.size() != leaf.size())
    throw std::invalid_argument("level-set transition '" + tr.name +
                                "': " + std::to_string(targetLeafRhs.size()) + " target rhs for " +
                                std::to_string(leaf.size()) + " target-leaf constraints");
  Solver solver(model_, ConstraintSet::merged(tr.targetConstraints, tr.levelSet->targetLeaf),
                options.value_or(projection_));
  solver.setRightHandSideFromConfiguration(qSource);
  for (std::size_t i = 0; i < leaf.size(); ++i)
    solver.setRightHandSide(leaf[i]->name(), targetLeafRhs[i]);
  return solver;
}

}  // namespace afford
