/// @file path.hpp
/// Immutable paths in a Model's configuration space (a product of Lie groups, see
/// configuration.hpp and docs/paths-and-validation.md).
///
/// A Path is parametrized by t ∈ [0, length()], where length is the (optionally weighted)
/// Lie-group distance travelled by its underlying straight pieces. Paths are immutable values
/// shared as PathPtr = shared_ptr<const Path>; extract() builds new paths. Evaluation is const
/// and thread-safe: scratch that a constrained evaluation needs (SolverData) comes from a
/// per-thread PathWorkspace, or is allocated per call when none is given.
///
///  - StraightPath: the geodesic q0 ⊕ (t/L) (q1 ⊖ q0).
///  - ConstrainedPath: a piecewise-straight path (waypoints) whose every evaluation is
///    projected by a constraint Solver (a copy carrying its right-hand sides: the leaf), with
///    an opaque label `transition` (index of the constraint-graph transition it follows).
///    Built from a ProjectedPath of the progressive or dichotomy projector (continuity.hpp), it
///    is *certified continuous*: every piece lies in the continuity ball of its first waypoint.
///  - PathVector: a concatenation of paths, each segment keeping its label.
///
/// Error channels (DESIGN §8.8): bad input (NaN parameter, mismatched sizes, segments that do
/// not join) throws std::invalid_argument; a projection that fails is an expected outcome and
/// makes eval() return false.
#pragma once

#include <memory>
#include <utility>
#include <vector>

#include "afford/constraints/continuity.hpp"
#include "afford/constraints/solver.hpp"
#include "afford/model/model.hpp"

namespace afford {

class Path;
using PathPtr = std::shared_ptr<const Path>;

/// Per-thread scratch for evaluating paths: one SolverData per Solver met (at most 8 kept,
/// least recently used evicted). The workspace holds a reference to each Solver, so cached
/// entries never dangle. Not thread-safe: one per thread.
class PathWorkspace {
 public:
  SolverData& solverData(const std::shared_ptr<const Solver>& solver);

 private:
  std::vector<std::pair<std::shared_ptr<const Solver>, std::unique_ptr<SolverData>>> cache_;
};

/// Abstract immutable path. Public entry points check their input and call the protected
/// do…() hooks (DESIGN §8.5).
class Path {
 public:
  virtual ~Path() = default;
  Path(const Path&) = delete;
  Path& operator=(const Path&) = delete;

  const Model& model() const { return *model_; }
  const std::shared_ptr<const Model>& sharedModel() const { return model_; }
  /// Parameter range [0, length()].
  double length() const { return length_; }
  /// eval(0) and eval(length()), exactly.
  const Vector& initial() const { return initial_; }
  const Vector& end() const { return end_; }
  /// Index of the constraint-graph transition the path follows; -1 when unlabelled (and for
  /// PathVector, whose segments carry their own labels).
  int transition() const { return transition_; }

  /// q(t). t is clamped to [0, length()]; NaN throws std::invalid_argument. Returns false when
  /// the configuration cannot be computed (a ConstrainedPath whose projection fails; q then
  /// holds the solver's last iterate).
  bool eval(double t, Vector& q, PathWorkspace* workspace = nullptr) const;
  /// eval(s · length()), s ∈ [0, 1].
  bool evalNormalized(double s, Vector& q, PathWorkspace* workspace = nullptr) const;
  /// The sub-path from eval(t0) to eval(t1), reversed when t0 > t1, with length |t1 − t0|
  /// (up to round-off) and the same label. Parameters are clamped to [0, length()]. Returns
  /// nullptr when the sub-path's end cannot be projected (ConstrainedPath).
  PathPtr extract(double t0, double t1) const;
  /// extract(length(), 0).
  PathPtr reversed() const { return extract(length_, 0.0); }

 protected:
  Path(std::shared_ptr<const Model> model, int transition);
  /// Precondition: t ∈ [0, length()].
  virtual bool doEval(double t, Vector& q, PathWorkspace* workspace) const = 0;
  /// Preconditions: t0, t1 ∈ [0, length()].
  virtual PathPtr doExtract(double t0, double t1) const = 0;

  std::shared_ptr<const Model> model_;
  double length_ = 0.0;
  Vector initial_, end_;
  int transition_ = -1;
};

/// The geodesic from q0 to q1: q(t) = q0 ⊕ (t / L)(q1 ⊖ q0), L = ‖w ∘ (q1 ⊖ q0)‖.
class StraightPath : public Path {
 public:
  /// Throws std::invalid_argument for a null model, sizes other than nq (weights: nv or empty)
  /// or a non-positive or non-finite weight.
  static std::shared_ptr<const StraightPath> create(std::shared_ptr<const Model> model,
                                                    const Vector& q0, const Vector& q1,
                                                    const Vector& weights = Vector(),
                                                    int transition = -1);
  const Vector& weights() const { return weights_; }
  /// q1 ⊖ q0: the constant body velocity per unit of normalized parameter s = t / L.
  const Vector& velocity() const { return velocity_; }

 protected:
  bool doEval(double t, Vector& q, PathWorkspace* workspace) const override;
  PathPtr doExtract(double t0, double t1) const override;

 private:
  StraightPath(std::shared_ptr<const Model> model, int transition);
  Vector weights_, velocity_;
};

/// A piecewise-straight path through `waypoints()` whose evaluations are projected onto the
/// Solver's constraints (Solver::solve starting from the interpolated configuration):
///   q(t) = proj(w_i ⊕ ((t − t_i)/ℓ_i)(w_{i+1} ⊖ w_i)),  t_i ≤ t ≤ t_{i+1},
/// where ℓ_i = ‖w ∘ (w_{i+1} ⊖ w_i)‖ and t_i their running sum. The parameter measures the
/// straight pieces, not the arc length of the projected curve. Endpoints are projected once at
/// construction. Continuity: when `certified()`, each piece lies in the continuity ball
/// (radius λσ/M, continuity.hpp) of its first waypoint, which is on the constraints, so
/// t ↦ q(t) is continuous (see docs/paths-and-validation.md); otherwise use certify().
class ConstrainedPath : public Path {
 public:
  using Ptr = std::shared_ptr<const ConstrainedPath>;

  /// One straight piece q0 → q1, projected on evaluation. `solver` is copied (with its
  /// right-hand sides). Returns nullptr when q0 or q1 cannot be projected. Not certified.
  /// Throws std::invalid_argument as StraightPath::create.
  static Ptr create(const Solver& solver, const Vector& q0, const Vector& q1, int transition = -1,
                    const Vector& weights = Vector(), PathWorkspace* workspace = nullptr);
  /// The certified path through the projected samples of `projected` (a ProjectedPath of
  /// projectProgressive or projectDichotomy, complete or the certified prefix of a cut path):
  /// pieces p_k → p_{k+1}, each checked to lie within radii[k] of p_k (free distance).
  /// Returns nullptr when there are fewer than two samples. `certified()` is false when a piece
  /// exceeds its radius or radii are missing (point-wise projection).
  static Ptr fromProjection(const Solver& solver, const ProjectedPath& projected,
                            int transition = -1, const Vector& weights = Vector(),
                            PathWorkspace* workspace = nullptr);
  /// Shares an existing solver copy (used by extract and certify).
  static Ptr create(std::shared_ptr<const Solver> solver, std::vector<Vector> waypoints,
                    bool certified, int transition, const Vector& weights,
                    PathWorkspace* workspace = nullptr);

  const Solver& solver() const { return *solver_; }
  const std::shared_ptr<const Solver>& sharedSolver() const { return solver_; }
  /// Unprojected corners of the piecewise-straight path (projected samples when built by
  /// fromProjection or certify).
  const std::vector<Vector>& waypoints() const { return waypoints_; }
  /// Parameter of each waypoint (front 0, back length()).
  const std::vector<double>& waypointParameters() const { return parameters_; }
  const Vector& weights() const { return weights_; }
  bool certified() const { return certified_; }

 protected:
  bool doEval(double t, Vector& q, PathWorkspace* workspace) const override;
  PathPtr doExtract(double t0, double t1) const override;

 private:
  ConstrainedPath(std::shared_ptr<const Model> model, int transition);
  /// Unprojected point of the polyline at t.
  Vector interpolated(double t) const;
  std::shared_ptr<const Solver> solver_;
  std::vector<Vector> waypoints_;
  std::vector<double> parameters_;
  Vector weights_;
  bool certified_ = false;
};

struct CertifyResult {
  /// The certified prefix (nullptr when not even one step could be certified).
  ConstrainedPath::Ptr path;
  /// Complete when the whole path was certified; otherwise why the projector stopped.
  ProjectionStatus status = ProjectionStatus::Complete;
};

/// Runs the progressive projector (continuity.hpp) along each piece of `path`, from the
/// projection of its first waypoint to the next waypoint, and returns the certified path
/// through all projected samples (same solver, label and weights), or its certified prefix.
/// The result's parametrization differs from `path`'s (the samples are new waypoints).
CertifyResult certify(const ConstrainedPath& path, SolverData& data,
                      const ProjectorOptions& options);

/// Concatenation of paths: segment i covers [T_i, T_i + length_i], T_i the sum of the previous
/// lengths. Each segment keeps its label.
class PathVector : public Path {
 public:
  using Ptr = std::shared_ptr<const PathVector>;
  /// Throws std::invalid_argument when `segments` is empty, holds a null path or paths of
  /// another model, or when a segment does not start where the previous one ends (Lie-group
  /// distance above `joinTolerance`, message names the index and the gap).
  static Ptr create(std::vector<PathPtr> segments, double joinTolerance = 1e-6);

  std::size_t numSegments() const { return segments_.size(); }
  const PathPtr& segment(std::size_t i) const { return segments_.at(i); }
  const std::vector<PathPtr>& segments() const { return segments_; }
  /// Parameter at which segment i starts.
  double segmentStart(std::size_t i) const { return starts_.at(i); }
  /// The segment holding t (the later one at a boundary), and t relative to it.
  std::pair<std::size_t, double> locate(double t) const;
  /// Nested PathVectors expanded into one level of leaf segments.
  Ptr flatten() const;
  /// This path followed by `other` (as one level: other's segments are appended as they are).
  Ptr concatenate(const PathPtr& other, double joinTolerance = 1e-6) const;

 protected:
  bool doEval(double t, Vector& q, PathWorkspace* workspace) const override;
  PathPtr doExtract(double t0, double t1) const override;

 private:
  explicit PathVector(std::shared_ptr<const Model> model);
  std::vector<PathPtr> segments_;
  std::vector<double> starts_;
};

}  // namespace afford
