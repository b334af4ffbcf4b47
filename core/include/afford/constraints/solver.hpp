/// @file solver.hpp
/// Newton–Raphson projection onto a constraint set (Algorithm 4.1 of the KTH thesis, with the
/// Moore–Penrose pseudo-inverse), with explicit constraints substituted in dependency order so
/// that Newton runs only on the remaining free variables.
///
/// A Solver is a value: it shares the immutable model and constraints and owns the right-hand
/// sides (the leaf it projects into). Copy it to project into another leaf. solve() is const and
/// reentrant: threads share one Solver and each uses its own SolverData.
#pragma once

#include <Eigen/QR>

#include "afford/constraints/constraint.hpp"

namespace afford {

enum class LineSearch {
  Constant,      ///< α = 1 (plain Newton)
  Backtracking,  ///< α halved until the error norm decreases (Armijo, c = 1e-4), α ≥ 1/64
  Adaptive,      ///< Algorithm 4.1: α ← α_max − w (α_max − α), from α0
};

struct SolverOptions {
  double errorThreshold = 1e-10;  ///< on the 2-norm of the active error rows
  int maxIterations = 60;
  LineSearch lineSearch = LineSearch::Backtracking;
  double alpha0 = 0.2, alphaMax = 0.95, alphaW = 0.8;  ///< Adaptive only
  /// Singular values below rankThreshold * (largest singular value) are treated as zero.
  double rankThreshold = 1e-10;
  /// Newton steps longer than this (tangent 2-norm) are scaled down; inf disables.
  double maxStepNorm = 1.0;
  /// Clamp bounded coordinates after each step; 1-DoF joints at a bound that the step pushes
  /// further out are removed from the step (saturation).
  bool respectBounds = true;
};

enum class SolverStatus {
  Converged,
  MaxIterations,  ///< the iteration cap was hit with the error above threshold
  Singular,       ///< the reduced Jacobian has rank 0 with the error above threshold
  OutOfBounds,    ///< saturated joints prevent convergence, or an explicit output is out of
                  ///< its bounds
  NoProgress,     ///< the line search could not decrease the error for 5 iterations
};
const char* toString(SolverStatus s);

/// A row above threshold at the end of a solve.
struct ViolatedRow {
  std::string constraint;  ///< constraint name
  std::string row;         ///< e.g. "tz", "rx", "inside"
  double error = 0.0;      ///< signed error
};

struct SolverResult {
  SolverStatus status = SolverStatus::MaxIterations;
  double error = 0.0;  ///< final error norm (implicit rows, inequalities filtered)
  int iterations = 0;
  std::vector<ViolatedRow> violated;
  /// Configuration coordinates clamped or saturated at a bound at the end.
  std::vector<int> saturated;
  bool converged() const { return status == SolverStatus::Converged; }
};

class Solver;

/// Per-thread scratch for one Solver (DESIGN §8).
struct SolverData {
  explicit SolverData(const Solver& solver);
  Data kinematics;
  Vector e, eTrial, step, vFull, qTrial;
  Matrix J, Jred, T, G, Jc;
  Vector ec;
  std::vector<char> active;  ///< per implicit row: not an inactive inequality
  Eigen::CompleteOrthogonalDecomposition<Matrix> cod;
  /// Householder-preconditioned: a distinct instantiation from the one OMPL ships (see the
  /// benchmark), so the two never interpose.
  Eigen::JacobiSVD<Matrix, Eigen::HouseholderQRPreconditioner> svd;
};

class Solver {
 public:
  /// Orders explicit constraints by dependency; an explicit constraint whose output joint is
  /// already the output of another, or whose inputs depend on its own output, is replaced by its
  /// implicit form. Throws std::invalid_argument for a constraint built on another model size.
  Solver(std::shared_ptr<const Model> model, const ConstraintSet& constraints,
         SolverOptions options = SolverOptions());

  const Model& model() const { return *model_; }
  const std::shared_ptr<const Model>& modelPtr() const { return model_; }
  const SolverOptions& options() const { return options_; }
  SolverOptions& options() { return options_; }
  const std::vector<ImplicitPtr>& implicitConstraints() const { return implicit_; }
  /// In substitution order.
  const std::vector<ExplicitPtr>& explicitConstraints() const { return explicit_; }
  /// Number of implicit rows.
  int dimension() const { return rows_; }
  /// Velocity coordinates left to Newton (not outputs of explicit constraints), increasing.
  const std::vector<int>& freeVelocities() const { return free_; }
  int reducedSize() const { return static_cast<int>(free_.size()); }

  /// Every constraint's rhs from q (leaf of q). Explicit constraints take the rhs of their
  /// implicit form.
  void setRightHandSideFromConfiguration(const Vector& q);
  /// Sets the rhs of the constraint whose function has this name (implicit or explicit).
  void setRightHandSide(const std::string& constraintName, const Vector& rhs);
  const Vector& implicitRightHandSide(std::size_t i) const { return rhsImplicit_[i]; }
  const Vector& explicitRightHandSide(std::size_t i) const { return rhsExplicit_[i]; }

  /// Projects q in place. Never throws for expected outcomes (see SolverStatus).
  SolverResult solve(SolverData& data, Vector& q) const;

  /// Writes explicit outputs into q in dependency order; returns false when an output is out
  /// of its joint bounds. Leaves forward kinematics computed at the final q.
  bool substituteExplicit(SolverData& data, Vector& q) const;
  /// Active implicit error (inequalities filtered) at q; requires explicit outputs substituted
  /// and forward kinematics at q.
  void implicitError(SolverData& data, const Vector& q, Vector& e) const;
  /// Active error rows and the reduced Jacobian (rows x reducedSize()) at q, through the chain
  /// rule J_red = J T, where T maps free tangent coordinates to the full tangent (identity on
  /// free coordinates, explicit output Jacobians on outputs). Requires substituted q and
  /// forward kinematics at q.
  void reducedJacobian(SolverData& data, const Vector& q, Vector& e, Matrix& Jred) const;
  /// Error norm of q including explicit constraints (q_out ⊖ g(q_in)); q is not modified.
  double errorNorm(SolverData& data, const Vector& q) const;
  bool isSatisfied(SolverData& data, const Vector& q, double tolerance = -1.0) const;
  /// Smallest singular value of the reduced Jacobian of the active rows at q (q substituted);
  /// +inf when there are no active rows.
  double smallestSingularValue(SolverData& data, const Vector& q) const;
  /// Norm of (q1 ⊖ q0) restricted to the free velocity coordinates: the metric in which
  /// continuity radii are measured.
  double freeDistance(const Vector& q0, const Vector& q1) const;

 private:
  void rowNames(std::vector<ViolatedRow>& out, const Vector& eRaw, const Vector& q,
                SolverData& data) const;
  std::shared_ptr<const Model> model_;
  SolverOptions options_;
  std::vector<ImplicitPtr> implicit_;
  std::vector<ExplicitPtr> explicit_;
  std::vector<Vector> rhsImplicit_, rhsExplicit_;
  std::vector<int> free_;
  std::vector<int> rowOffset_;
  std::vector<bool> isFree_;
  int rows_ = 0;
};

}  // namespace afford
