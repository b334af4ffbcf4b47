/// @file continuity.hpp
/// Continuity of constrained paths (Mirabel 2017, "Continuity in constrained motion planning").
///
/// Theorem (Mirabel, PhD 2017): if the constraint is not singular at q, the Newton–Raphson
/// iteration function is continuous on the ball of radius σ(q)/M around q, where σ(q) is the
/// smallest singular value of the (reduced) constraint Jacobian and M bounds the norm of the
/// constraint's second derivative. The projectors below project the straight interpolation
/// q0 → q1 (on the Lie group) and return the projected samples; the progressive projector keeps
/// each sample in the continuity ball of the previous projected one and cuts the path where it
/// cannot. Radii and distances use Solver::freeDistance. See docs/constraints.md.
#pragma once

#include <random>

#include "afford/constraints/solver.hpp"

namespace afford {

struct HessianBoundOptions {
  int samples = 200;          ///< random configurations (projected when possible)
  double step = 1e-5;         ///< finite-difference step along unit tangent directions
  int directions = 4;         ///< random unit directions per sample
  double safetyFactor = 2.0;  ///< multiplies the largest observed value
};

/// M: analytic when every implicit function gives hessianBound() and there are no explicit
/// constraints (M = sqrt(Σ M_i²)); otherwise the estimate
///   M ≈ safety · max_{q, u} ‖J_red(q ⊕ h u) − J_red(q ⊖ h u)‖₂ / (2h)
/// over `samples` random configurations (projected onto the constraints when the solver
/// converges, since paths live near the manifold) and random unit free directions u.
/// A direction whose difference quotient does not settle when h is halved (the two values
/// differ by more than a third of the larger) crosses a discontinuity of J — a piecewise
/// function switching pieces, such as ContactPlacement selecting another polygon pair — and
/// is left out: there the quotient grows like 1/h and says nothing of the curvature (it made
/// M ≈ 2·10⁵ instead of ≈ 3 for lifting a cube among seven support polygons on `stack`).
/// Never returns less than 1e-9.
double estimateHessianBound(const Solver& solver, SolverData& data, std::mt19937_64& rng,
                            const HessianBoundOptions& options = HessianBoundOptions());

enum class ProjectionStatus {
  Complete,          ///< the whole path was projected
  NotContinuous,     ///< continuity could not be certified past the last sample
  Singular,          ///< σ fell below the minimum at the last sample
  ProjectionFailed,  ///< the solver failed on a sample
  InvalidStart,      ///< q0 does not satisfy the constraints
  MaxSamples,        ///< the sample budget ran out
};
const char* toString(ProjectionStatus s);

struct ProjectedPath {
  std::vector<Vector> configurations;  ///< projected samples, configurations.front() == q0
  /// t of the straight-path sample each one projects (FollowPath, dichotomy, point-wise), or
  /// the progress 1 − d(p_k, q1) / d(q0, q1) (TowardsEnd).
  std::vector<double> parameters;
  /// radii[k]: continuity radius σ/M (times the safety factor λ) at configurations[k], for the
  /// step k → k+1 (progressive and dichotomy); empty for point-wise.
  std::vector<double> radii;
  ProjectionStatus status = ProjectionStatus::Complete;
  /// Largest free distance between consecutive samples.
  double maxStep = 0.0;
  bool complete() const { return status == ProjectionStatus::Complete; }
};

/// Where the progressive projector takes its next sample.
enum class ProgressiveMode {
  /// On the input straight path γ(t): the projected path follows γ, and is cut as soon as γ
  /// leaves the continuity ball of the last projected sample (strict; long paths whose
  /// interpolation leaves the manifold are cut early).
  FollowPath,
  /// On the straight segment from the last projected sample p_k towards q1, at most r_k away
  /// (HPP's progressive projector): the projected path is the image of a piecewise-straight
  /// path each piece of which lies in a continuity ball; cut when the distance to q1 stops
  /// decreasing.
  TowardsEnd,
};

struct ProjectorOptions {
  ProgressiveMode mode = ProgressiveMode::TowardsEnd;
  double hessianBound = 1.0;      ///< M
  double radiusFactor = 0.9;      ///< λ ∈ (0, 1]: steps use λ σ / M
  double minRadius = 1e-6;        ///< below this the path is cut (Singular)
  double minRelativeStep = 1e-3;  ///< smallest step in t before cutting (NotContinuous)
  int maxSamples = 100000;
  int maxDepth = 16;            ///< dichotomy recursion depth
  double pointwiseStep = 0.05;  ///< point-wise sample spacing (free distance)
};

/// Progressive projection: from p_k (projected), the next sample is taken as far as possible
/// within r_k = λ σ(p_k)/M of p_k (on γ or towards q1, see ProgressiveMode), projected, and
/// accepted when the projection also lies within r_k; the step is halved otherwise. The path is
/// cut when no step of at least minRelativeStep (relative to the path length, FollowPath; to
/// r_k, TowardsEnd) fits.
ProjectedPath projectProgressive(const Solver& solver, SolverData& data, const Vector& q0,
                                 const Vector& q1, const ProjectorOptions& options);
/// Dichotomy: projects both ends, then recursively projects midpoints until consecutive
/// projected samples are within the continuity radius of the first; cut at maxDepth.
ProjectedPath projectDichotomy(const Solver& solver, SolverData& data, const Vector& q0,
                               const Vector& q1, const ProjectorOptions& options);
/// Point-wise (naive, for comparison): projects evenly spaced samples independently; no
/// continuity check (maxStep reports the largest jump).
ProjectedPath projectPointwise(const Solver& solver, SolverData& data, const Vector& q0,
                               const Vector& q1, const ProjectorOptions& options);

}  // namespace afford
