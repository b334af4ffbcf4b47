/// @file waypoint_solver.hpp
/// All waypoint configurations of one state sequence solved together (the idea of HPP's
/// StatesPathFinder): one stacked Newton problem over q_1..q_n, where q_i ends transition t_i
/// of the sequence:
///  - q_i satisfies t_i's target constraints (its state's and its containing state's
///    constraints: every row that is not a leaf parameter, inequalities included);
///  - consecutive configurations share the leaf of the motion between them: every Equality row
///    of t_i's path constraints (containing state + parametrization; for a level set its source
///    leaf) takes the same value at q_{i-1} and q_i, e = log(f(q_{i-1})⁻¹ f(q_i)) = 0; the
///    target leaf of a level set is left to the solve;
///  - q_0 is the initial configuration (fixed);
///  - q_n satisfies the goal: the goal joint values (Problem::goalJointValues and
///    lockedJointValues, as locked joints), or, for a goal configuration q_g, the leaf of the
///    goal state's loop transition shared with q_g (the last leg runs inside that loop).
///
/// The unknowns are the n tangent increments (n × nv). The Jacobian is assembled by blocks
/// (each row touches one or two waypoints) into a sparse matrix, and each iterate solves the
/// Levenberg–Marquardt system (JᵀJ + λI) δ = −Jᵀe with a sparse LDLT: block tridiagonal, so
/// linear in n, where a dense pseudo-inverse would be cubic in n·nv. λ decreases after a step
/// that lowers ‖e‖ and increases otherwise; as λ → 0 the step tends to the minimum-norm
/// Gauss–Newton step of the pseudo-inverse. Steps integrate on the configuration Lie group
/// (q_i ⊕ δ_i, as Solver does), are scaled to a tangent norm of at most 1 per waypoint, and
/// bounded coordinates are clamped. Explicit constraints enter through their implicit forms.
///
/// Thread safety: a WaypointProblem is immutable after construction except for its scratch:
/// one thread per object.
#pragma once

#include <functional>
#include <memory>
#include <random>
#include <vector>

#include "afford/graph/graph.hpp"
#include "afford/planning/planner.hpp"
#include "state_sequences.hpp"

namespace afford::graph_search {

struct WaypointSolveResult {
  bool converged = false;
  bool stopped = false;  ///< the stop callback asked to stop
  int iterations = 0;
  double error = 0.0;  ///< final ‖e‖
};

class WaypointProblem {
 public:
  /// `goalConfiguration`: the configuration the path must end at (its state is the
  /// sequence's last state, and that state has a loop transition), or null: then q_n carries
  /// the problem's goal joint values. Preconditions: `problem` and `sequence` outlive this;
  /// the sequence starts in the initial configuration's state. Throws std::invalid_argument
  /// when the goal state has no loop transition for a goal configuration.
  WaypointProblem(const Problem& problem, const StateSequence& sequence,
                  const Vector* goalConfiguration);

  /// Number of unknown waypoints n (the sequence's transitions).
  int waypoints() const { return n_; }
  int rows() const { return rows_; }
  /// The goal state's loop transition (goal configuration given), else -1.
  TransitionIndex goalLoop() const { return goalLoop_; }

  /// Stacked residual at qs = (q_1..q_n) (inactive inequality rows are 0), and its Jacobian
  /// (rows() × n·nv, block j for the tangent of q_{j+1}) when J is not null. Precondition:
  /// qs has n configurations of size nq.
  void evaluate(const std::vector<Vector>& qs, Vector& e, Matrix* J);

  /// The initial guess of restart `attempt`: waypoints 1..m built forwards from the initial
  /// configuration (each projected onto t_i's target constraints in the previous waypoint's
  /// leaf), m+1..n backwards from the goal reference (the goal configuration, or the initial one
  /// with the goal joint values; each projected onto its state and the leaf of the motion
  /// leaving it, taken at the next waypoint); m = n − attempt mod (n + 1), so restarts cycle
  /// through the meeting points. The robot joints come from the interpolation between the
  /// start and the goal reference, moved towards a uniform sample (rng) by attempt·10 % on
  /// restarts; the objects' from the neighbouring waypoint. A projection that fails keeps its
  /// guess.
  std::vector<Vector> initialGuess(int attempt, std::mt19937_64& rng) const;

  /// Levenberg–Marquardt from qs (modified in place) until ‖e‖ ≤ threshold, maxIterations, or
  /// stop() returns true (checked every iteration).
  WaypointSolveResult solve(std::vector<Vector>& qs, double threshold, int maxIterations,
                            const std::function<bool()>& stop);

 private:
  /// One block of rows: constraint c at waypoint `at` (1..n), either compared with a fixed
  /// rhs, or (shared) with the value of c at waypoint `other` (0: the initial configuration,
  /// n + 1: the goal configuration, else an unknown).
  struct Term {
    ImplicitPtr constraint;
    std::vector<int> rows;  ///< indices into the constraint's rows
    int at = 0;
    bool shared = false;
    int other = -1;
    Vector rhs;  ///< for unshared terms
  };
  void addTerms(int at, int other, const ConstraintSet& own, const ConstraintSet& shared);
  const Vector& waypoint(const std::vector<Vector>& qs, int i) const;

  const Problem* problem_;
  const StateSequence* sequence_;
  const Vector* goal_;
  TransitionIndex goalLoop_ = -1;
  int n_ = 0, nv_ = 0, rows_ = 0;
  Vector goalReference_;
  std::vector<Term> terms_;
  std::vector<Data> data_;  ///< per waypoint 0..n+1
};

}  // namespace afford::graph_search
