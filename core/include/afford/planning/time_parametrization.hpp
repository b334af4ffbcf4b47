/// @file time_parametrization.hpp
/// Time parametrization of a solution path (DESIGN §4 step 4): a time-optimal-ish profile
/// along the path parameter that respects per-coordinate joint velocity and acceleration limits
/// (Model::velocityLimit / accelerationLimit), stops at grasp and release events and holds the
/// configuration for a gripper close / open dwell. See docs/post-processing.md for the
/// formulas ("TOPP-lite": maximum velocity curve from finite-difference path derivatives,
/// forward and backward acceleration passes, then a check-and-repair of the sampled profile).
///
/// Guarantee: at every output sample |v_j| ≤ vmax_j, and for every pair of consecutive samples
/// with distinct times |v_j(k+1) − v_j(k)| / (t_{k+1} − t_k) ≤ amax_j (finite-difference
/// acceleration), for every velocity coordinate j with a finite limit (up to round-off,
/// relative 1e-9). Between samples the motion is the path's own (the samples are exact path
/// points); limits are enforced at sample resolution.
///
/// Thread safety: reentrant (pure function of its arguments).
#pragma once

#include <limits>
#include <vector>

#include "afford/model/model.hpp"

namespace afford {

class Graph;
class PathVector;

struct TimeParametrizationOptions {
  /// Largest spacing of samples in path parameter, per segment (each segment gets
  /// ceil(length / step) intervals, at least one).
  double step = 0.01;
  /// Acceleration limit used for velocity coordinates that have a finite velocity limit but no
  /// acceleration limit (URDF has no acceleration tag): units of the coordinate per s².
  double defaultAcceleration = 5.0;
  /// Scales applied to every limit (e.g. 0.5 for half speed).
  double velocityScale = 1.0;
  double accelerationScale = 1.0;
  /// Caps on the path-parameter velocity ds/dt and acceleration d²s/dt², used when no joint
  /// limit bounds them (a segment moving only unlimited coordinates, e.g. object roots).
  double maxParameterVelocity = 10.0;
  double maxParameterAcceleration = 10.0;
  /// Dwell at a gripper event, seconds (the configuration is held while the gripper closes or
  /// opens).
  double gripperCloseDuration = 0.5;
  double gripperOpenDuration = 0.5;
  /// Samples over each finger motion of a dwell (GripperAnnotation::fingers): the fingers move
  /// on a quintic profile while the rest of the configuration is held; a dwell is lengthened
  /// when the fingers need longer within their velocity and acceleration limits. 1: the
  /// fingers jump at the dwell's end.
  int fingerSamples = 10;
  /// Check-and-repair passes before the global slow-down that enforces the guarantee.
  int repairIterations = 30;
};

struct GripperEvent {
  enum class Kind { Close, Open };
  double time = 0.0;  ///< start of the dwell
  double duration = 0.0;
  int gripper = -1;  ///< index into Model::grippers
  int handle = -1;   ///< index into Model::handles
  Kind kind = Kind::Close;
};
const char* toString(GripperEvent::Kind kind);

/// A sampled trajectory. Samples are ordered by time (strictly increasing but where a dwell of
/// zero duration repeats a sample). Inside a dwell only the finger joints of the acting
/// gripper move (TimeParametrizationOptions::fingerSamples); every finger joint is at its
/// closed value while its gripper holds and at its open value elsewhere.
struct Trajectory {
  std::vector<double> times;
  std::vector<Vector> configurations;  ///< size nq each
  std::vector<Vector> velocities;      ///< size nv each (tangent coordinates)
  /// Path parameter of each sample (of the flattened path vector).
  std::vector<double> parameters;
  /// Segment of the flattened path vector each sample lies on, and that segment's label.
  std::vector<int> segments;
  std::vector<int> transitions;
  /// Indices of samples where the motion stops (start, end and event boundaries).
  std::vector<std::size_t> stops;
  std::vector<GripperEvent> events;
  /// Cycle time: times.back().
  double duration = 0.0;
  /// The global slow-down factor applied after the repair passes (1 when none was needed).
  double slowdown = 1.0;
  std::size_t size() const { return times.size(); }
};

/// Per velocity coordinate: the velocity and acceleration limits the parametrization uses
/// (scaled; defaultAcceleration where needed; +inf where unconstrained).
void effectiveLimits(const Model& model, const TimeParametrizationOptions& options,
                     Vector& velocity, Vector& acceleration);

/// Time-parametrizes `path` (flattened). With `graph`, segment labels are transitions of it:
/// the motion stops where the transition kind changes or where the grasps held (the containing
/// state's assignment) change, and a dwell is added per gripper that closes or opens there.
/// Without a graph, it stops only at the ends. Throws std::invalid_argument for a bad option
/// (non-positive step or cap, negative duration), a label that is not a transition of `graph`,
/// or a path point that cannot be evaluated (the message names the segment).
Trajectory timeParametrize(const PathVector& path, const Graph* graph,
                           const TimeParametrizationOptions& options = {});

}  // namespace afford
