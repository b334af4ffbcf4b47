#include "afford/constraints/solver.hpp"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <stdexcept>

#include "afford/model/configuration.hpp"

namespace afford {

const char* toString(SolverStatus s) {
  switch (s) {
    case SolverStatus::Converged:
      return "converged";
    case SolverStatus::MaxIterations:
      return "max-iterations";
    case SolverStatus::Singular:
      return "singular";
    case SolverStatus::OutOfBounds:
      return "out-of-bounds";
    case SolverStatus::NoProgress:
      return "no-progress";
  }
  return "?";
}

SolverData::SolverData(const Solver& solver) : kinematics(solver.model()) {
  const Model& m = solver.model();
  e.resize(solver.dimension());
  J.resize(solver.dimension(), m.nv);
  Jred.resize(solver.dimension(), solver.reducedSize());
  T.resize(m.nv, solver.reducedSize());
  vFull.resize(m.nv);
  qTrial.resize(m.nq);
}

Solver::Solver(std::shared_ptr<const Model> model, const ConstraintSet& constraints,
               SolverOptions options)
    : model_(std::move(model)), options_(options), implicit_(constraints.implicitConstraints) {
  if (!model_) throw std::invalid_argument("Solver: null model");
  const Model& m = *model_;
  for (const auto& c : implicit_)
    if (!c) throw std::invalid_argument("Solver: null implicit constraint");

  // Order explicit constraints: a constraint is placed when none of its inputs is the output of
  // a constraint not yet placed; duplicates of an output and cycles fall back to implicit form.
  auto outputVelocities = [&](const ExplicitConstraint& c) {
    const Joint& j = m.joints.at(c.outputJoint());
    std::vector<int> v;
    for (int k = 0; k < j.nv; ++k) v.push_back(j.idxV + k);
    return v;
  };
  std::vector<ExplicitPtr> pending;
  std::set<JointIndex> claimed;
  for (const auto& c : constraints.explicitConstraints) {
    if (!c) throw std::invalid_argument("Solver: null explicit constraint");
    if (!claimed.insert(c->outputJoint()).second) {
      implicit_.push_back(c->implicitForm());
      continue;
    }
    pending.push_back(c);
  }
  bool progress = true;
  while (!pending.empty() && progress) {
    progress = false;
    for (auto it = pending.begin(); it != pending.end(); ++it) {
      std::set<int> blocked;
      for (const auto& p : pending)
        for (int v : outputVelocities(*p)) blocked.insert(v);
      bool ready = true;
      for (int v : (*it)->inputVelocities())
        if (blocked.count(v)) ready = false;
      if (ready) {
        explicit_.push_back(*it);
        pending.erase(it);
        progress = true;
        break;
      }
    }
  }
  for (const auto& c : pending) implicit_.push_back(c->implicitForm());

  isFree_.assign(m.nv, true);
  for (const auto& c : explicit_)
    for (int v : outputVelocities(*c)) isFree_[v] = false;
  for (int v = 0; v < m.nv; ++v)
    if (isFree_[v]) free_.push_back(v);
  for (const auto& c : implicit_) {
    rowOffset_.push_back(rows_);
    rows_ += c->dimension();
    rhsImplicit_.push_back(c->neutralRightHandSide());
  }
  for (const auto& c : explicit_) rhsExplicit_.push_back(c->implicitForm()->neutralRightHandSide());
}

void Solver::setRightHandSideFromConfiguration(const Vector& q) {
  Data kin(*model_);
  for (std::size_t i = 0; i < implicit_.size(); ++i)
    rhsImplicit_[i] = implicit_[i]->rightHandSideFromConfiguration(*model_, kin, q);
  for (std::size_t i = 0; i < explicit_.size(); ++i)
    rhsExplicit_[i] = explicit_[i]->implicitForm()->rightHandSideFromConfiguration(*model_, kin, q);
}

void Solver::setRightHandSide(const std::string& name, const Vector& rhs) {
  bool found = false;
  for (std::size_t i = 0; i < implicit_.size(); ++i)
    if (implicit_[i]->name() == name) {
      if (rhs.size() != implicit_[i]->function()->outputSpace().nq())
        throw std::invalid_argument("rhs of '" + name + "' has the wrong size");
      rhsImplicit_[i] = rhs, found = true;
    }
  for (std::size_t i = 0; i < explicit_.size(); ++i)
    if (explicit_[i]->name() == name) {
      if (rhs.size() != explicit_[i]->implicitForm()->function()->outputSpace().nq())
        throw std::invalid_argument("rhs of '" + name + "' has the wrong size");
      rhsExplicit_[i] = rhs, found = true;
    }
  if (!found) throw std::invalid_argument("no constraint named '" + name + "' in this solver");
}

bool Solver::substituteExplicit(SolverData& data, Vector& q) const {
  const Model& m = *model_;
  bool inBounds = true;
  for (std::size_t i = 0; i < explicit_.size(); ++i) {
    forwardKinematics(m, data.kinematics, q);
    explicit_[i]->computeOutput(m, data.kinematics, q, rhsExplicit_[i]);
    const Joint& j = m.joints[explicit_[i]->outputJoint()];
    const int nt = j.type == JointType::Floating ? 3 : (j.type == JointType::Planar ? 2 : j.nq);
    for (int k = 0; k < nt; ++k) {
      const int c = j.idxQ + k;
      if (q[c] < m.lowerPositionLimit[c] || q[c] > m.upperPositionLimit[c]) inBounds = false;
    }
  }
  forwardKinematics(m, data.kinematics, q);
  return inBounds;
}

namespace {
// A converged solve above this error takes up to kPolishSteps more Newton steps (Solver::solve).
constexpr double kPolishedError = 1e-10;
constexpr int kPolishSteps = 4;

// Inequality rows that hold, and discrete rows at their value, are inactive: error and
// Jacobian row set to zero.
void filterInactiveRows(const ImplicitConstraint& c, Vector& e, Matrix* J, char* active = nullptr) {
  const DifferentiableFunction& f = *c.function();
  for (int k = 0; k < c.dimension(); ++k) {
    const Comparison cmp = c.comparison()[k];
    const bool inactive = (cmp == Comparison::LessOrEqual && e[k] <= 0.0) ||
                          (cmp == Comparison::GreaterOrEqual && e[k] >= 0.0) ||
                          (f.isDiscreteRow(c.rows()[k]) && std::abs(e[k]) < 0.5);
    if (active) active[k] = !inactive;
    if (inactive) {
      e[k] = 0.0;
      if (J) J->row(k).setZero();
    }
  }
}
}  // namespace

void Solver::implicitError(SolverData& data, const Vector& q, Vector& e) const {
  e.resize(rows_);
  for (std::size_t i = 0; i < implicit_.size(); ++i) {
    implicit_[i]->error(*model_, data.kinematics, q, rhsImplicit_[i], data.ec);
    filterInactiveRows(*implicit_[i], data.ec, nullptr);
    e.segment(rowOffset_[i], implicit_[i]->dimension()) = data.ec;
  }
}

void Solver::reducedJacobian(SolverData& data, const Vector& q, Vector& e, Matrix& Jred) const {
  const Model& m = *model_;
  e.resize(rows_);
  data.J.resize(rows_, m.nv);
  data.active.assign(rows_, 1);
  for (std::size_t i = 0; i < implicit_.size(); ++i) {
    const int d = implicit_[i]->dimension();
    implicit_[i]->errorAndJacobian(m, data.kinematics, q, rhsImplicit_[i], data.ec, data.Jc);
    filterInactiveRows(*implicit_[i], data.ec, &data.Jc, data.active.data() + rowOffset_[i]);
    e.segment(rowOffset_[i], d) = data.ec;
    data.J.middleRows(rowOffset_[i], d) = data.Jc;
  }
  if (explicit_.empty()) {
    Jred = data.J;
    return;
  }
  // T: full tangent as a function of the free tangent coordinates (chain rule).
  const int nf = reducedSize();
  data.T.setZero(m.nv, nf);
  for (int k = 0; k < nf; ++k) data.T(free_[k], k) = 1.0;
  for (std::size_t i = 0; i < explicit_.size(); ++i) {
    explicit_[i]->outputJacobian(m, data.kinematics, q, rhsExplicit_[i], data.G);
    const Joint& j = m.joints[explicit_[i]->outputJoint()];
    data.T.middleRows(j.idxV, j.nv) = data.G * data.T;
  }
  Jred.noalias() = data.J * data.T;
}

SolverResult Solver::solve(SolverData& data, Vector& q) const {
  const Model& m = *model_;
  SolverResult result;
  const int nf = reducedSize();
  if (options_.respectBounds) clampToBounds(m, q);
  bool inBounds = substituteExplicit(data, q);
  double alpha = options_.lineSearch == LineSearch::Adaptive ? options_.alpha0 : 1.0;
  int stalled = 0, polished = 0;
  std::vector<int> saturatedV;
  auto trial = [&](double a) {
    data.vFull.setZero(m.nv);
    for (int k = 0; k < nf; ++k) data.vFull[free_[k]] = a * data.step[k];
    data.qTrial = integrate(m, q, data.vFull);
    if (options_.respectBounds) clampToBounds(m, data.qTrial);
    return substituteExplicit(data, data.qTrial);
  };
  for (int it = 0;; ++it) {
    result.iterations = it;
    reducedJacobian(data, q, data.e, data.Jred);
    const double err = data.e.norm();
    result.error = err;
    if (err <= options_.errorThreshold) {
      // Converged. Below a coarse threshold (HPP's problems give 1e-3), a few more full Newton
      // steps, each kept only when it lowers the error, make the configuration precise at the
      // cost of one or two iterations (quadratic convergence): what planners build on it
      // (leaf parameters, continuity balls, the grasp a release starts from) then does not
      // inherit the threshold's millimetre.
      if (inBounds && err > kPolishedError && polished < kPolishSteps) {
        data.cod.setThreshold(options_.rankThreshold);
        data.cod.compute(data.Jred);
        if (data.cod.rank() > 0) {
          data.step = -data.cod.solve(data.e);
          const bool trialInBounds = trial(1.0);
          implicitError(data, data.qTrial, data.eTrial);
          if (trialInBounds && data.eTrial.norm() < err) {
            ++polished;
            q.swap(data.qTrial);
            continue;
          }
        }
      }
      result.status = inBounds ? SolverStatus::Converged : SolverStatus::OutOfBounds;
      break;
    }
    if (it >= options_.maxIterations) {
      result.status = saturatedV.empty() ? SolverStatus::MaxIterations : SolverStatus::OutOfBounds;
      break;
    }
    if (stalled >= 5) {
      result.status = saturatedV.empty() ? SolverStatus::NoProgress : SolverStatus::OutOfBounds;
      break;
    }
    data.cod.setThreshold(options_.rankThreshold);
    data.cod.compute(data.Jred);
    if (data.cod.rank() == 0) {
      result.status = SolverStatus::Singular;
      break;
    }
    data.step = -data.cod.solve(data.e);
    // Saturation: 1-DoF joints at a bound pushed further out leave the step.
    saturatedV.clear();
    if (options_.respectBounds) {
      for (int k = 0; k < nf; ++k) {
        const int v = free_[k];
        const Joint& j = m.joints[m.jointOfV[v]];
        if (j.type != JointType::Revolute && j.type != JointType::Prismatic) continue;
        const int c = j.idxQ;
        if ((q[c] <= m.lowerPositionLimit[c] && data.step[k] < 0) ||
            (q[c] >= m.upperPositionLimit[c] && data.step[k] > 0))
          saturatedV.push_back(k);
      }
      if (!saturatedV.empty()) {
        for (int k : saturatedV) data.Jred.col(k).setZero();
        data.cod.compute(data.Jred);
        data.step =
            data.cod.rank() == 0 ? Vector(Vector::Zero(nf)) : Vector(-data.cod.solve(data.e));
        for (int k : saturatedV) data.step[k] = 0.0;
      }
    }
    const double sn = data.step.norm();
    if (sn > options_.maxStepNorm) data.step *= options_.maxStepNorm / sn;

    switch (options_.lineSearch) {
      case LineSearch::Constant:
        inBounds = trial(1.0);
        break;
      case LineSearch::Adaptive:
        inBounds = trial(alpha);
        alpha = options_.alphaMax - options_.alphaW * (options_.alphaMax - alpha);
        break;
      case LineSearch::Backtracking: {
        double a = 1.0;
        bool accepted = false;
        for (;;) {
          inBounds = trial(a);
          implicitError(data, data.qTrial, data.eTrial);
          if (data.eTrial.norm() <= (1.0 - 1e-4 * a) * err) {
            accepted = true;
            break;
          }
          if (a < 1.0 / 64) break;
          a *= 0.5;
        }
        stalled = accepted ? 0 : stalled + 1;
        break;
      }
    }
    q.swap(data.qTrial);
  }
  // Report.
  for (int k : saturatedV) result.saturated.push_back(m.joints[m.jointOfV[free_[k]]].idxQ);
  for (int c = 0; c < m.nq; ++c) {
    const bool atBound = q[c] <= m.lowerPositionLimit[c] || q[c] >= m.upperPositionLimit[c];
    const Joint& j = m.joints[m.jointOfQ[c]];
    const bool isValue = j.type == JointType::Revolute || j.type == JointType::Prismatic ||
                         (j.type == JointType::Floating && c < j.idxQ + 3) ||
                         (j.type == JointType::Planar && c < j.idxQ + 2);
    if (atBound && isValue &&
        std::find(result.saturated.begin(), result.saturated.end(), c) == result.saturated.end())
      result.saturated.push_back(c);
  }
  std::sort(result.saturated.begin(), result.saturated.end());
  if (!result.converged()) rowNames(result.violated, data.e, q, data);
  return result;
}

void Solver::rowNames(std::vector<ViolatedRow>& out, const Vector& e, const Vector&,
                      SolverData&) const {
  const double tol = options_.errorThreshold / std::sqrt(std::max(1, rows_));
  for (std::size_t i = 0; i < implicit_.size(); ++i) {
    const ImplicitConstraint& c = *implicit_[i];
    for (int k = 0; k < c.dimension(); ++k) {
      const double v = e[rowOffset_[i] + k];
      if (std::abs(v) <= tol) continue;
      std::string row = c.function()->outputSpace().rowName(c.rows()[k]);
      if (dynamic_cast<const ContactPlacement*>(c.function().get()) &&
          c.rows()[k] == ContactPlacement::kInside)
        row = "inside";
      if (dynamic_cast<const ContactPlacement*>(c.function().get()) &&
          c.rows()[k] == ContactPlacement::kSurface)
        row = "surface";
      out.push_back({c.name(), row, v});
    }
  }
}

double Solver::errorNorm(SolverData& data, const Vector& q) const {
  const Model& m = *model_;
  forwardKinematics(m, data.kinematics, q);
  double sq = 0.0;
  for (std::size_t i = 0; i < explicit_.size(); ++i) {
    // The explicit output compared to g(q_in): q_out ⊖ g(q_in) on the joint's group.
    data.qTrial = q;
    explicit_[i]->computeOutput(m, data.kinematics, data.qTrial, rhsExplicit_[i]);
    sq += difference(m, data.qTrial, q).squaredNorm();
  }
  implicitError(data, q, data.eTrial);
  return std::sqrt(sq + data.eTrial.squaredNorm());
}

bool Solver::isSatisfied(SolverData& data, const Vector& q, double tolerance) const {
  if (tolerance < 0) tolerance = options_.errorThreshold;
  return errorNorm(data, q) <= tolerance;
}

double Solver::smallestSingularValue(SolverData& data, const Vector& q) const {
  forwardKinematics(*model_, data.kinematics, q);
  reducedJacobian(data, q, data.e, data.Jred);
  std::vector<int> active;
  for (int r = 0; r < rows_; ++r)
    if (data.active[r]) active.push_back(r);
  if (active.empty() || reducedSize() == 0) return std::numeric_limits<double>::infinity();
  Matrix A(active.size(), reducedSize());
  for (std::size_t k = 0; k < active.size(); ++k) A.row(k) = data.Jred.row(active[k]);
  // Rows beyond the number of free variables cannot all be satisfied locally: σ is the
  // min(m, n)-th singular value either way, the square root of the smallest eigenvalue of the
  // smaller Gram matrix (A Aᵀ or AᵀA). A symmetric eigensolve of that matrix costs a fraction
  // of a Jacobi SVD of A (continuity certification asks this at every step of every path:
  // Romeo's 40 free joints); its rounding (about ε λ_max per eigenvalue) is taken off, so the
  // value returned is never above σ.
  const Matrix gram = A.rows() <= A.cols() ? Matrix(A * A.transpose()) : Matrix(A.transpose() * A);
  const Eigen::SelfAdjointEigenSolver<Matrix> eigen(gram, Eigen::EigenvaluesOnly);
  const Vector& lambda = eigen.eigenvalues();  // increasing
  const double rounding = 4.0 * std::numeric_limits<double>::epsilon() *
                          static_cast<double>(gram.rows()) *
                          std::max(lambda[lambda.size() - 1], 0.0);
  return std::sqrt(std::max(lambda[0] - rounding, 0.0));
}

double Solver::freeDistance(const Vector& q0, const Vector& q1) const {
  const Vector d = difference(*model_, q0, q1);
  if (explicit_.empty()) return d.norm();
  double sq = 0.0;
  for (int v : free_) sq += d[v] * d[v];
  return std::sqrt(sq);
}

}  // namespace afford
