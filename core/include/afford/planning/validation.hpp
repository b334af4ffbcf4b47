/// @file validation.hpp
/// Configuration and continuous path validation (collision, joint bounds, finite values), as
/// immutable model + per-thread data + free functions with request/result (DESIGN §8).
///
/// Continuous validation (ValidationMethod::Progressive and Dichotomy) certifies a straight
/// segment q(s) = qa ⊕ s v from distance lower bounds and per-geometry velocity bounds
/// (velocity_bound.hpp): if active pair (g1, g2) has clearance d(s) (distance − margin) and
/// every point of g_i moves at most V_i per unit s, the pair cannot collide on
/// [s, s + d(s) / (V_1 + V_2)] — no fixed step, so thin obstacles are never skipped. It is
/// conservative by `tolerance`: a pair whose clearance is at most `tolerance` is reported as
/// colliding, and steps advance to where the clearance may have dropped to tolerance / 2, so
/// every step is at least tolerance / (2 V) long (finite) and the configuration at the end of
/// the valid prefix keeps a clearance of at least tolerance / 2 (strictly collision-free).
/// Progressive advances each pair on its own (conservative advancement, HPP's "progressive"
/// continuous validation); Dichotomy certifies balls around midpoints in breadth-first order (finds
/// a collision in the middle of a long path fast), then finds the first collision progressively.
/// Pairs whose world AABBs, inflated by how far both geometries can move over the rest of the
/// segment, cannot meet are certified from the AABB distance alone (no narrow phase).
///
/// Constrained paths (and any non-straight Path): validated as the chords between projected
/// configurations at breakpoints — every waypoint of a ConstrainedPath plus a uniform
/// subdivision of at most `chordStep` in path parameter. Assumption: between breakpoints the
/// projected curve stays close to its chord (it does to second order in the chord length for a
/// certified path, whose pieces lie in continuity balls); the security margins should cover
/// the deviation. See docs/paths-and-validation.md.
#pragma once

#include <cstddef>
#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "afford/collision/collision.hpp"
#include "afford/planning/path.hpp"
#include "afford/planning/velocity_bound.hpp"

namespace afford {

/// Immutable: the collision model and the velocity-bound constants. Shared by threads.
class ValidationModel {
 public:
  /// Throws std::invalid_argument for a null collision model.
  explicit ValidationModel(std::shared_ptr<const CollisionModel> collision);
  const CollisionModel& collision() const { return *collision_; }
  const std::shared_ptr<const CollisionModel>& sharedCollision() const { return collision_; }
  const Model& model() const { return collision_->model(); }
  const BodyVelocityBounds& velocityBounds() const { return bounds_; }
  /// Per active pair: jointsBelowCommonAncestor of each geometry (for relative bounds).
  const std::vector<std::pair<int, int>>& pairChains() const { return pairChains_; }
  /// Per active pair: nonzero when one of its geometries is a mesh, whose exact distance costs
  /// far more than the distance between convex hulls (hullClearance).
  const std::vector<char>& meshPairs() const { return meshPairs_; }

 private:
  std::shared_ptr<const CollisionModel> collision_;
  BodyVelocityBounds bounds_;
  std::vector<std::pair<int, int>> pairChains_;
  std::vector<char> meshPairs_;
};

/// Per-thread scratch. Never shared between threads.
struct ValidationData {
  explicit ValidationData(const ValidationModel& model);
  CollisionData collision;
  Data kinematics;
  PathWorkspace workspace;
  CollisionResult collisionResult;
  SegmentVelocityBounds velocityBounds;
};

enum class Validity {
  Valid,
  NotFinite,         ///< a NaN or infinite coordinate, or a non-unit quaternion / (cos, sin)
  OutOfBounds,       ///< a bounded coordinate outside its limits
  Collision,         ///< an active pair collides (distance below its margin)
  ProjectionFailed,  ///< a constrained path could not be evaluated
  MaxIterations,     ///< path validation gave up (request.maxIterations)
};
const char* toString(Validity v);

/// The colliding pair, for messages and the GUI.
struct CollidingPair {
  int geometry1 = -1, geometry2 = -1;
  std::string geometryName1, geometryName2;
  FrameIndex body1 = -1, body2 = -1;
  std::string bodyName1, bodyName2;
  /// Clearance that triggered the report (≤ tolerance; continuous methods only, NaN
  /// otherwise).
  double clearance = std::numeric_limits<double>::quiet_NaN();
};

struct ConfigurationValidationResult {
  Validity status = Validity::Valid;
  /// OutOfBounds / NotFinite: the first offending configuration coordinate and a message
  /// naming its joint.
  int coordinate = -1;
  std::string message;
  CollidingPair pair;  ///< Collision
  bool valid() const { return status == Validity::Valid; }
  void clear();
};

/// Checks q: size (throws std::invalid_argument: bad input), finite values and unit
/// rotations, joint bounds (within boundTolerance), then collision (checkCollision, margins
/// included). Returns result.valid().
bool validateConfiguration(const ValidationModel& model, ValidationData& data, const Vector& q,
                           ConfigurationValidationResult& result, double boundTolerance = 1e-9,
                           const std::vector<char>* ignoredPairs = nullptr);

enum class ValidationMethod {
  Progressive,  ///< per-pair conservative advancement (default)
  Dichotomy,    ///< balls around midpoints, breadth first; then the first collision
  Discretized,  ///< checkCollision every `step` of path parameter: may miss thin obstacles
};
const char* toString(ValidationMethod m);

struct PathValidationRequest {
  ValidationMethod method = ValidationMethod::Progressive;
  /// Continuous methods: metres; a pair with clearance ≤ tolerance is reported as colliding.
  double tolerance = 1e-4;
  /// Continuous methods: FCL's GJK distance (libccd) is not guaranteed to be a lower bound;
  /// the clearance used is reduced by this fraction of the distance. 1 % covers what the tests
  /// observed (about 1 % over 4 m between boxes; far smaller at short range).
  double relativeDistanceError = 0.01;
  /// Discretized: sample spacing in path parameter (the end is always checked).
  double step = 0.05;
  /// Continuous methods on constrained (non-straight) paths: largest parameter spacing of the
  /// breakpoints whose chords are validated.
  double chordStep = 0.1;
  /// Check joint bounds at every evaluated configuration.
  bool checkBounds = true;
  double boundTolerance = 1e-9;
  /// Continuous methods: cap on evaluated configurations (status MaxIterations beyond).
  std::size_t maxIterations = 1000000;
  /// Active pairs not to check (indexed like CollisionModel::activePairs(), nonzero = skip):
  /// pairs whose relative pose is constant along the motion, an object and its support while it
  /// rests there (transitionIgnoredPairs in collision_filter.hpp). Null: all. Must outlive the
  /// call.
  const std::vector<char>* ignoredPairs = nullptr;
  /// Continuous methods: for a pair with a mesh, first the distance between the convex hulls
  /// (hullClearance, a lower bound); the exact query runs only when the hulls are within the
  /// tolerance. Off: every uncertified pair gets the exact query (the same validity, more time).
  bool hullBounds = true;
};

struct PathValidationResult {
  Validity status = Validity::Valid;
  /// [0, validLength] is certified (continuous methods) or its samples are (Discretized).
  /// length() when valid.
  double validLength = 0.0;
  /// Where the problem was found (NaN when valid): the parameter of the configuration whose
  /// clearance fell to the tolerance (continuous), or of the first invalid sample.
  double invalidParameter = std::numeric_limits<double>::quiet_NaN();
  CollidingPair pair;  ///< Collision
  std::string message;
  /// validatePath only: path.extract(0, validLength) (nullptr when that fails to project).
  PathPtr validPart;
  /// Statistics: configurations evaluated, exact pair distances, pairs certified from their
  /// AABBs alone, hull distances (hullBounds) and how many of them stood in for the exact one,
  /// checkCollision calls (Discretized).
  std::size_t configurations = 0, distanceQueries = 0, aabbCertified = 0, hullQueries = 0,
              hullUsed = 0, collisionChecks = 0;
  bool valid() const { return status == Validity::Valid; }
  void clear();
};

/// Validates `path` from t = 0 and stops at the first problem; fills result (cleared first),
/// including result.validPart, the longest valid prefix as a Path. Returns result.valid().
/// Preconditions: path is a path of model.model(). Thread safety: concurrent calls are safe with
/// distinct ValidationData. Complexity (Progressive): per active pair, about
/// V / clearance steps (V: relative speed bound), each one narrow-phase distance.
bool validatePath(const ValidationModel& model, ValidationData& data, const Path& path,
                  const PathValidationRequest& request, PathValidationResult& result);

}  // namespace afford
