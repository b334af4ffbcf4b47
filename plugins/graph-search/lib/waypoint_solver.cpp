#include "waypoint_solver.hpp"

#include <Eigen/Sparse>
#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>

#include "afford/model/configuration.hpp"
#include "afford/model/kinematics.hpp"

namespace afford::graph_search {

namespace {

std::vector<ImplicitPtr> implicitsOf(const ConstraintSet& set) {
  std::vector<ImplicitPtr> out = set.implicitConstraints;
  for (const ExplicitPtr& x : set.explicitConstraints) out.push_back(x->implicitForm());
  return out;
}

/// rhs of c taken at q (ImplicitConstraint::rightHandSideFromConfiguration without running
/// forward kinematics again: `data` holds them at q).
Vector rhsAt(const Model& model, const ImplicitConstraint& c, Data& data, const Vector& q) {
  const OutputSpace& space = c.function()->outputSpace();
  if (!c.hasParameter()) return space.neutral();
  Vector value;
  c.function()->value(model, data, q, value);
  Vector e = space.difference(space.neutral(), value);
  for (int k = 0; k < c.dimension(); ++k)
    if (c.comparison()[k] != Comparison::Equality) e[c.rows()[k]] = 0.0;
  return space.integrate(space.neutral(), e);
}

/// Inequality rows that hold and discrete rows at their value are inactive (as Solver does).
bool inactive(const ImplicitConstraint& c, int k, double e) {
  const Comparison cmp = c.comparison()[k];
  return (cmp == Comparison::LessOrEqual && e <= 0.0) ||
         (cmp == Comparison::GreaterOrEqual && e >= 0.0) ||
         (c.function()->isDiscreteRow(c.rows()[k]) && std::abs(e) < 0.5);
}

constexpr double kMaxStepNorm = 1.0;
constexpr double kInitialDamping = 1e-6, kMinDamping = 1e-14, kMaxDamping = 1e8;
constexpr int kDampingTries = 16;
/// The smallest damping after a refused step (a tiny λ from a run of good steps would take
/// many refusals to grow).
constexpr double kRetryDamping = 1e-6;
/// Restart k draws the robot joints k·kRestartBlend of the way towards a uniform sample.
constexpr double kRestartBlend = 0.1;
/// A solve gives up when ten iterations lowered ‖e‖ by less than this fraction (a local
/// minimum: another restart does better than more iterations).
constexpr double kStagnation = 0.01;
constexpr int kStagnationWindow = 10;
constexpr double kAtBound = 1e-9;
constexpr int kProjectionTries = 8;

}  // namespace

WaypointProblem::WaypointProblem(const Problem& problem, const StateSequence& sequence,
                                 const Vector* goalConfiguration)
    : problem_(&problem),
      sequence_(&sequence),
      goal_(goalConfiguration),
      n_(static_cast<int>(sequence.transitions.size())),
      nv_(problem.model->nv) {
  const Graph& graph = *problem.graph;
  const Model& model = *problem.model;
  for (int i = 1; i <= n_; ++i) {
    const Transition& tr = graph.transition(sequence.transitions[i - 1]);
    addTerms(i, i - 1, tr.targetConstraints, tr.pathConstraints);
  }
  if (goal_) {
    goalReference_ = *goal_;
    const StateIndex last = sequence.states.back();
    for (TransitionIndex t : graph.outgoing(last)) {
      const Transition& tr = graph.transition(t);
      if (tr.isLoop() && !tr.isLevelSet()) {
        goalLoop_ = t;
        break;
      }
    }
    if (goalLoop_ < 0)
      throw std::invalid_argument("WaypointProblem: goal state '" + graph.state(last).name +
                                  "' has no loop transition to reach the goal configuration in");
    if (n_ > 0) addTerms(n_, n_ + 1, ConstraintSet(), graph.transition(goalLoop_).pathConstraints);
  } else {
    goalReference_ = problem.initial;
    applyGoalJointValues(problem, goalReference_);
    if (n_ > 0) {
      Data data(model);
      forwardKinematics(model, data, goalReference_);
      for (const ImplicitPtr& c : implicitsOf(goalJointLocks(problem))) {
        Term term{c, {}, n_, false, -1, rhsAt(model, *c, data, goalReference_)};
        for (int k = 0; k < c->dimension(); ++k) term.rows.push_back(k);
        rows_ += static_cast<int>(term.rows.size());
        terms_.push_back(std::move(term));
      }
    }
  }
  data_.reserve(n_ + 2);
  for (int i = 0; i < n_ + 2; ++i) data_.emplace_back(model);
}

void WaypointProblem::addTerms(int at, int other, const ConstraintSet& own,
                               const ConstraintSet& shared) {
  std::set<const ImplicitConstraint*> seen;
  for (const ImplicitPtr& c : implicitsOf(shared)) {
    if (!seen.insert(c.get()).second) continue;
    Term term{c, {}, at, true, other, Vector()};
    for (int k = 0; k < c->dimension(); ++k)
      if (c->comparison()[k] == Comparison::Equality) term.rows.push_back(k);
    if (term.rows.empty()) continue;
    rows_ += static_cast<int>(term.rows.size());
    terms_.push_back(std::move(term));
  }
  // Rows that are not leaf parameters: compared with the identity. Equality rows outside the
  // path constraints are validation-only (their rhs is read from the configuration itself).
  std::set<const ImplicitConstraint*> ownSeen;
  std::vector<ImplicitPtr> all = implicitsOf(own);
  for (const ImplicitPtr& c : implicitsOf(shared)) all.push_back(c);
  for (const ImplicitPtr& c : all) {
    if (!ownSeen.insert(c.get()).second) continue;
    Term term{c, {}, at, false, -1, c->neutralRightHandSide()};
    for (int k = 0; k < c->dimension(); ++k)
      if (c->comparison()[k] != Comparison::Equality) term.rows.push_back(k);
    if (term.rows.empty()) continue;
    rows_ += static_cast<int>(term.rows.size());
    terms_.push_back(std::move(term));
  }
}

const Vector& WaypointProblem::waypoint(const std::vector<Vector>& qs, int i) const {
  if (i == 0) return problem_->initial;
  if (i == n_ + 1) return *goal_;
  return qs[i - 1];
}

void WaypointProblem::evaluate(const std::vector<Vector>& qs, Vector& e, Matrix* J) {
  const Model& model = *problem_->model;
  const int last = goal_ ? n_ + 1 : n_;
  for (int i = 0; i <= last; ++i) forwardKinematics(model, data_[i], waypoint(qs, i));
  e.resize(rows_);
  if (J) J->setZero(rows_, static_cast<Eigen::Index>(n_) * nv_);
  Vector ec, eo;
  Matrix Jc, Jo;
  int row = 0;
  for (const Term& term : terms_) {
    const ImplicitConstraint& c = *term.constraint;
    const Vector& q = waypoint(qs, term.at);
    const Vector rhs =
        term.shared ? rhsAt(model, c, data_[term.other], waypoint(qs, term.other)) : term.rhs;
    if (J)
      c.errorAndJacobian(model, data_[term.at], q, rhs, ec, Jc);
    else
      c.error(model, data_[term.at], q, rhs, ec);
    // log(f(q_o)⁻¹ f(q_a)) = −log(f(q_a)⁻¹ f(q_o)): the derivative in q_o is minus the
    // Jacobian of c at q_o with the rhs taken at q_a.
    const bool otherUnknown = term.shared && term.other >= 1 && term.other <= n_;
    if (J && otherUnknown) {
      const Vector& qo = waypoint(qs, term.other);
      c.errorAndJacobian(model, data_[term.other], qo, rhsAt(model, c, data_[term.at], q), eo, Jo);
    }
    for (int k : term.rows) {
      const bool off = inactive(c, k, ec[k]);
      e[row] = off ? 0.0 : ec[k];
      if (J && !off) {
        J->block(row, static_cast<Eigen::Index>(term.at - 1) * nv_, 1, nv_) = Jc.row(k);
        if (otherUnknown)
          J->block(row, static_cast<Eigen::Index>(term.other - 1) * nv_, 1, nv_) = -Jo.row(k);
      }
      ++row;
    }
  }
}

std::vector<Vector> WaypointProblem::initialGuess(int attempt, std::mt19937_64& rng) const {
  const Model& model = *problem_->model;
  const Graph& graph = *problem_->graph;
  std::vector<Vector> qs(n_);
  if (n_ == 0) return qs;
  // Waypoints 1..meet are built forwards from the start, meet+1..n backwards from the goal;
  // restarts cycle through the meeting points.
  const int meet = n_ - attempt % (n_ + 1);
  const double blend = std::min(1.0, kRestartBlend * attempt);
  // The robot where the interpolation to the goal reference puts it, moved towards a uniform
  // sample on restarts (further with each attempt: near guesses converge most often, far ones
  // find other solutions); the objects where the neighbouring waypoint has them.
  auto guess = [&](int i, const Vector& neighbour) {
    const Vector reference =
        interpolate(model, problem_->initial, goalReference_, static_cast<double>(i) / n_);
    const Vector robot = attempt > 0
                             ? interpolate(model, reference, randomConfiguration(model, rng), blend)
                             : reference;
    Vector q = neighbour;
    for (const Joint& j : model.joints)
      if (j.part >= 0 && model.parts[j.part].kind == PartKind::Robot && j.nq > 0)
        q.segment(j.idxQ, j.nq) = robot.segment(j.idxQ, j.nq);
    return q;
  };
  // Projected onto `constraints` with every rhs from `leaf`; when that fails, again from up to
  // kProjectionTries uniform robot samples (a Newton projection from a random arm
  // configuration converges a third of the time on a pregrasp); the guess itself when none
  // converges.
  auto project = [&](int i, const Vector& neighbour, const ConstraintSet& constraints,
                     const Vector& leaf) {
    Solver solver(problem_->model, constraints, problem_->projection);
    solver.setRightHandSideFromConfiguration(leaf);
    SolverData data(solver);
    const Vector first = guess(i, neighbour);
    for (int k = 0; k < kProjectionTries; ++k) {
      Vector q = first;
      if (k > 0) {
        const Vector r = randomConfiguration(model, rng);
        for (const Joint& j : model.joints)
          if (j.part >= 0 && model.parts[j.part].kind == PartKind::Robot && j.nq > 0)
            q.segment(j.idxQ, j.nq) = r.segment(j.idxQ, j.nq);
      }
      if (solver.solve(data, q).converged() && withinBounds(model, q, 1e-9)) return q;
    }
    return first;
  };
  Vector previous = problem_->initial;
  for (int i = 1; i <= meet; ++i) {
    // t_i's target in the previous waypoint's leaf (the extension target of Algorithm 6.1).
    const Transition& t = graph.transition(sequence_->transitions[i - 1]);
    qs[i - 1] = project(i, previous, t.targetConstraints, previous);
    previous = qs[i - 1];
  }
  Vector next = goalReference_;
  for (int i = n_; i > meet; --i) {
    const State& state = graph.state(sequence_->states[i]);
    ConstraintSet set = state.constraints;
    if (i == n_) {
      // In the goal: the goal configuration's loop leaf, or the goal joint values.
      set.merge(goal_ ? graph.transition(goalLoop_).pathConstraints : goalJointLocks(*problem_));
    } else {
      // In the leaf of t_{i+1}, the motion that leaves it, taken at the next waypoint.
      set.merge(graph.transition(sequence_->transitions[i]).pathConstraints);
    }
    qs[i - 1] = project(i, next, set, next);
    next = qs[i - 1];
  }
  return qs;
}

WaypointSolveResult WaypointProblem::solve(std::vector<Vector>& qs, double threshold,
                                           int maxIterations, const std::function<bool()>& stop) {
  const Model& model = *problem_->model;
  WaypointSolveResult result;
  Vector e, eTrial;
  Matrix J;
  evaluate(qs, e, &J);
  result.error = e.norm();
  double lambda = kInitialDamping;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt;
  const Eigen::Index size = static_cast<Eigen::Index>(n_) * nv_;
  Eigen::SparseMatrix<double> identity(size, size);
  identity.setIdentity();
  std::vector<Vector> trial(qs.size());
  std::vector<double> history;
  while (result.error > threshold) {
    history.push_back(result.error);
    if (history.size() > static_cast<std::size_t>(kStagnationWindow) &&
        result.error > (1.0 - kStagnation) * history[history.size() - 1 - kStagnationWindow]) {
      return result;
    }
    if (result.iterations >= maxIterations) return result;
    if (stop && stop()) {
      result.stopped = true;
      return result;
    }
    ++result.iterations;
    // Saturation (as Solver does): a 1-DoF coordinate at a bound that the gradient pushes
    // further out is removed from the step (its column zeroed), so the step slides along the
    // bound instead of being clamped into a step that does not descend.
    const Vector descent = -(J.transpose() * e);
    for (int i = 0; i < n_; ++i)
      for (const Joint& joint : model.joints) {
        if (joint.nq != 1 || joint.nv != 1) continue;
        const double q = qs[i][joint.idxQ];
        const double lo = model.lowerPositionLimit[joint.idxQ];
        const double hi = model.upperPositionLimit[joint.idxQ];
        const Eigen::Index col = static_cast<Eigen::Index>(i) * nv_ + joint.idxV;
        if ((q <= lo + kAtBound && descent[col] < 0.0) ||
            (q >= hi - kAtBound && descent[col] > 0.0))
          J.col(col).setZero();
      }
    const Eigen::SparseMatrix<double> Js = J.sparseView();
    const Eigen::SparseMatrix<double> Jt = Js.transpose();
    const Eigen::SparseMatrix<double> H = Jt * Js;
    const Vector g = Jt * e;
    bool accepted = false;
    for (int attempt = 0; attempt < kDampingTries && !accepted; ++attempt) {
      ldlt.compute(H + lambda * identity);
      if (ldlt.info() != Eigen::Success) {
        lambda = std::min(lambda * 10.0, kMaxDamping);
        continue;
      }
      Vector step = -ldlt.solve(g);
      double largest = 0.0;
      for (int i = 0; i < n_; ++i) largest = std::max(largest, step.segment(i * nv_, nv_).norm());
      if (largest > kMaxStepNorm) step *= kMaxStepNorm / largest;
      for (int i = 0; i < n_; ++i) {
        trial[i] = integrate(model, qs[i], step.segment(i * nv_, nv_));
        normalize(model, trial[i]);
        clampToBounds(model, trial[i]);
      }
      evaluate(trial, eTrial, nullptr);
      if (eTrial.norm() < result.error) {
        accepted = true;
        qs = trial;
        lambda = std::max(lambda / 10.0, kMinDamping);
      } else {
        lambda = std::min(std::max(lambda * 10.0, kRetryDamping), kMaxDamping);
      }
    }
    if (!accepted) return result;
    evaluate(qs, e, &J);
    result.error = e.norm();
  }
  result.converged = true;
  return result;
}

}  // namespace afford::graph_search
