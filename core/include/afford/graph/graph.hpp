/// @file graph.hpp
/// The constraint graph (Mirabel 2017, "Constraint graph"; KTH thesis §5–6): states are sets of
/// configurations given by validation constraints (which grasps hold, which objects are placed
/// or locked), transitions are sets of motions given by parametrization constraints (which leaf
/// parameters stay constant along the motion). Grasps and releases pass through waypoint states
/// (pregrasp, grasp-while-placed, preplace) grouped in waypoint chains (HPP's WaypointEdge), and
/// level-set transitions target a leaf chosen among leaves already reached (crossed foliation,
/// Mirabel & Lamiraux, ICRA 2017). See docs/graph.md.
///
/// A Graph is immutable once built (by buildGraph in factory.hpp) and shared as
/// shared_ptr<const Graph>; many threads may query it. It holds ConstraintSets (shared immutable
/// constraints); right-hand sides (leaves) live in the Solvers made from them: copy a Solver and
/// set its rhs from a configuration to select a leaf.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "afford/constraints/solver.hpp"

namespace afford {

using StateIndex = int;
using TransitionIndex = int;
using ChainIndex = int;

/// A gripper holding a handle: indices into Model::grippers and Model::handles.
struct GraspPair {
  int gripper = -1;
  int handle = -1;
  friend bool operator==(const GraspPair&, const GraspPair&) = default;
};

enum class WaypointKind {
  None,              ///< a grasp state (a grasp assignment)
  Pregrasp,          ///< the base state's constraints + the new gripper at its pregrasp pose
  GraspWhilePlaced,  ///< the base state's constraints (object placed) + the new grasp
  Preplace,          ///< the target state's constraints + the object lifted (preplacement)
};
const char* toString(WaypointKind kind);

struct State {
  std::string name;
  /// Per gripper (index into Model::grippers), the handle it holds (index into Model::handles)
  /// or -1. For a waypoint state: the assignment of its base state (without the new grasp).
  std::vector<int> assignment;
  WaypointKind waypoint = WaypointKind::None;
  /// Waypoint states: the grasp being made or released, and the chain's two ends (`base` without
  /// the grasp, `grasped` with it). -1 / empty for grasp states.
  GraspPair waypointGrasp;
  StateIndex base = -1, grasped = -1;
  /// Validation constraints: a configuration is in the state when they hold (Equality rows,
  /// e.g. locked joints, with the rhs taken from the configuration itself).
  ConstraintSet constraints;
  /// The leaf parameters of the state's loop transition (grasp complements of held grasps,
  /// placement complements of placed objects, locked joints of objects that do not move).
  ConstraintSet parametrization;
  /// Lower values are tried first by Graph::stateOf (see Graph::priorityOrder).
  int priority = 0;

  bool isWaypoint() const { return waypoint != WaypointKind::None; }
  int numberOfGrasps() const;
};

enum class TransitionKind {
  Transit,   ///< loop, no grasp: robots move, objects fixed
  Transfer,  ///< loop with grasps: held objects move with their grippers, others fixed
  Grasp,     ///< part of (or a level-set shortcut for) a grasp: towards a state with one grasp more
  Release,   ///< the reverse
};
const char* toString(TransitionKind kind);

/// The crossed-foliation data of a level-set transition: the target configuration is the
/// projection onto `Transition::targetConstraints` (rhs from the source configuration: the
/// source leaf) and onto `targetLeaf`, whose rhs is taken from a configuration already reached
/// that satisfies `condition` (the target leaf, chosen among reached leaves).
struct LevelSet {
  ConstraintSet sourceLeaf;  ///< = the transition's parametrization (rhs from q_near)
  ConstraintSet targetLeaf;  ///< parameters naming the target leaf (rhs from a reached config)
  ConstraintSet condition;   ///< a reached configuration names a usable leaf when these hold
};

/// How a solver built for a motion from a configuration treats objects at rest.
enum class RestingObjects {
  Constrained,  ///< by their placement and its complement, as the graph states them
  Locked,       ///< locked at their pose in the start configuration (lockRestingObjects)
};

struct Transition {
  std::string name;
  TransitionKind kind = TransitionKind::Transit;
  StateIndex from = -1, to = -1;
  /// The state every configuration of the motion lies in (for a grasp from "free", "free").
  StateIndex containingState = -1;
  /// Leaf parameters constant along the motion (Equality rows; rhs from the start).
  ConstraintSet parametrization;
  /// Constraints of the motion: containing state's constraints + parametrization.
  ConstraintSet pathConstraints;
  /// Constraints of the extension's end (Algorithm 6.1's extendSet): the target state's
  /// constraints + pathConstraints.
  ConstraintSet targetConstraints;
  /// Selection weight among the transitions leaving `from` (transition probability up to
  /// normalization). Inner chain edges carry 1; a chain's weight is on its first edge.
  double weight = 1.0;
  /// Approach, lift or retreat: a short straight motion near contact.
  bool isShort = false;
  /// The waypoint chain this edge belongs to and its position in it, or -1.
  ChainIndex chain = -1;
  int chainStep = -1;
  /// Level-set transitions only: the foliation data, and the waypoint chain that realizes the
  /// same grasp or release with approach motions.
  std::optional<LevelSet> levelSet;
  ChainIndex realizedBy = -1;

  bool isLoop() const { return from == to; }
  bool isLevelSet() const { return levelSet.has_value(); }
};

/// A grasp or release from one grasp state to another through waypoint states (HPP's
/// WaypointEdge): states[0] = from, states.back() = to, edge k goes states[k] → states[k+1].
/// A planner selects the chain through its first edge (which carries the chain's weight) and
/// expands it edge by edge.
struct WaypointChain {
  std::string name;
  TransitionKind kind = TransitionKind::Grasp;
  GraspPair grasp;
  StateIndex from = -1, to = -1;
  std::vector<StateIndex> states;
  std::vector<TransitionIndex> edges;
  double weight = 1.0;
};

class Graph {
 public:
  /// Checks indices and precomputes one Solver per state (for stateOf). Normally called by
  /// buildGraph. `projection` is the Newton setting of every solver the graph makes (the
  /// problem's error threshold and iteration cap, HPP's setErrorThreshold and
  /// setMaxIterProjection). Throws std::invalid_argument for inconsistent indices or duplicate
  /// names.
  Graph(std::shared_ptr<const Model> model, std::vector<State> states,
        std::vector<Transition> transitions, std::vector<WaypointChain> chains,
        std::vector<std::string> warnings = {}, SolverOptions projection = SolverOptions());

  const Model& model() const { return *model_; }
  const std::shared_ptr<const Model>& modelPtr() const { return model_; }
  const std::vector<State>& states() const { return states_; }
  const std::vector<Transition>& transitions() const { return transitions_; }
  const std::vector<WaypointChain>& chains() const { return chains_; }
  const State& state(StateIndex i) const { return states_.at(i); }
  /// The Newton setting of the solvers below when a call gives none: the problem's.
  const SolverOptions& projection() const { return projection_; }
  const Transition& transition(TransitionIndex i) const { return transitions_.at(i); }
  const WaypointChain& chain(ChainIndex i) const { return chains_.at(i); }
  /// Findings of the factory (e.g. an object with several contact annotations).
  const std::vector<std::string>& warnings() const { return warnings_; }

  std::optional<StateIndex> findState(const std::string& name) const;
  std::optional<TransitionIndex> findTransition(const std::string& name) const;
  std::optional<ChainIndex> findChain(const std::string& name) const;
  /// Transitions leaving `state` (loop, first edges of chains, level-set transitions; for a
  /// waypoint state, the chain edges leaving it), in index order.
  const std::vector<TransitionIndex>& outgoing(StateIndex state) const {
    return outgoing_.at(state);
  }
  /// Number of grasp states (waypoint states excluded).
  int numberOfGraspStates() const;

  /// States in the order stateOf tries them: more grasps first; at equal grasps, waypoint
  /// states (more specific: they add constraints to a grasp state) before grasp states; then
  /// by index.
  const std::vector<StateIndex>& priorityOrder() const { return priority_; }

  /// The first state in priority order whose constraints hold at q within `tolerance` (error
  /// norm, Equality rhs taken from q itself), or nullopt. `includeWaypoints = false` classifies
  /// among grasp states only. Thread-safe (own scratch).
  std::optional<StateIndex> stateOf(const Vector& q, double tolerance = 1e-6,
                                    bool includeWaypoints = true) const;
  /// Whether q is in `state` (same test as stateOf).
  bool contains(StateIndex state, const Vector& q, double tolerance = 1e-6) const;

  /// A solver on the state's validation constraints (rhs neutral; set it from a configuration
  /// to select the leaf for Equality rows, e.g. locked joints).
  const Solver& stateSolver(StateIndex state) const { return stateSolvers_.at(state); }
  /// A solver on the transition's path constraints (rhs from `qStart` when given). With
  /// RestingObjects::Locked (and qStart), objects resting on a support that does not move are
  /// locked at their pose in qStart instead (lockRestingObjects): the same solutions near
  /// qStart, found with six fewer unknowns per object; what planners use for motions.
  /// Every solver factory below takes its Newton setting from `options`, or from projection()
  /// when none is given: a planner need not pass the problem's settings on to reach them.
  Solver pathSolver(TransitionIndex t, const Vector* qStart = nullptr,
                    const std::optional<SolverOptions>& options = std::nullopt,
                    RestingObjects resting = RestingObjects::Constrained) const;
  /// A solver on the transition's targetConstraints (Algorithm 6.1's extendSet), rhs from
  /// `qStart` when given: projecting onto it gives an end reachable from qStart. `resting` as
  /// for pathSolver; Locked also keeps an unheld object from jumping to another support
  /// polygon with the same placement parameter (x, y, θ are measured in a frame shared by the
  /// polygons of one link).
  Solver targetSolver(TransitionIndex t, const Vector* qStart = nullptr,
                      const std::optional<SolverOptions>& options = std::nullopt,
                      RestingObjects resting = RestingObjects::Constrained) const;
  /// Level-set transitions: a solver on targetConstraints ∪ levelSet.targetLeaf, with every rhs
  /// from qSource (the source leaf) and the targetLeaf rhs from qLeaf (a reached configuration
  /// that names the target leaf). Throws std::invalid_argument when t is not a level set.
  Solver levelSetSolver(TransitionIndex t, const Vector& qSource, const Vector& qLeaf,
                        const std::optional<SolverOptions>& options = std::nullopt) const;
  /// Same with the target leaf given as rhs values, one per levelSet.targetLeaf implicit
  /// constraint (in order, as returned by leafOf).
  Solver levelSetSolver(TransitionIndex t, const Vector& qSource,
                        const std::vector<Vector>& targetLeafRhs,
                        const std::optional<SolverOptions>& options = std::nullopt) const;
  /// The rhs of every implicit constraint of `set` at q (the leaf of q), in order.
  std::vector<Vector> leafOf(const ConstraintSet& set, const Vector& q) const;

 private:
  std::shared_ptr<const Model> model_;
  std::vector<State> states_;
  std::vector<Transition> transitions_;
  std::vector<WaypointChain> chains_;
  std::vector<std::string> warnings_;
  SolverOptions projection_;
  std::vector<std::vector<TransitionIndex>> outgoing_;
  std::vector<StateIndex> priority_;
  std::vector<Solver> stateSolvers_;
  std::unordered_map<std::string, StateIndex> stateByName_;
  std::unordered_map<std::string, TransitionIndex> transitionByName_;
  std::unordered_map<std::string, ChainIndex> chainByName_;
};

/// Names of the constraints of a set, implicit first, explicit marked " (explicit)".
std::vector<std::string> constraintNames(const ConstraintSet& set);

}  // namespace afford
