/// @file solution_checker.hpp
/// An independent check of a manipulation solution (a labelled PathVector) against its Problem,
/// used by every planner test. It samples the path at a fine, fixed resolution and, wherever it
/// can, recomputes what it checks from the model (forward kinematics, contact polygons, joint
/// slices) instead of reusing the planner's machinery:
///
///  - Start / goal: the path starts at Problem::initial and ends at a goal (one of
///    goalConfigurations, or every goalJointValues joint), Lie-group distance ≤
///    configurationTolerance.
///  - Labels and the graph: every segment carries a transition of the problem's graph; its
///    start is in the transition's `from` state and in its `containingState`, its end in its
///    `to` state (Graph::contains, stateTolerance); segment k + 1 starts where segment k ends
///    (configurationTolerance) and follows a transition leaving the state segment k entered
///    (transition(k + 1).from == transition(k).to). Consecutive segments with one label are
///    one motion cut into pieces: only the first starts in `from`, only the last ends in `to`
///    (and is checked as a release), the joins between them lie in the containing state.
///  - Every sample (t = 0, step, 2 step, …, and the segment's end): finite with unit rotations,
///    within joint bounds (boundTolerance), collision-free (a fresh checkCollision query on
///    Problem::collision, margins included, every active pair collected) but for the tolerated
///    contacts below, and on its segment's path constraints (Graph::pathSolver with the rhs
///    taken at the segment's start: the leaf is constant; error norm ≤ constraintTolerance).
///    Consecutive samples of a segment are at most maxSampleDistance apart (a jump between
///    solution branches of a projected path).
///  - Rigid grasps: for each grasp held along a segment (the containing state's grasps), the
///    relative pose gripper⁻¹·handle, from forwardKinematics, stays that of the segment's start
///    (translation and rotation angle ≤ rigidTolerance).
///  - Still objects: each Object part none of whose handles is held along the segment keeps
///    every joint of its own (root and articulations) at its value at the segment's start
///    (norm of the Lie-group difference over the part's velocity slice ≤ rigidTolerance).
///    Strict on purpose: an object standing on a held object (a cube on the cube being
///    carried) is reported as moving, though its placement constraint would follow the
///    support.
///  - Stable releases: an object that becomes placed at the end of a segment (placed in the
///    `to` state, not in the `from` state, e.g. the "place" edge of a release chain or a
///    level-set release) rests there on a support: one of its contact polygons has its
///    centroid in the plane of a support polygon (distance ≤ placementTolerance), inside it
///    (each edge, within placementTolerance), with opposed normals (n_o·n_s ≤ −cos(angle
///    tolerance)). Polygons come from Model::contacts (world vertices by forward kinematics,
///    normal by Newell's formula); supports are the contacts of every other part that is not a
///    robot.
///
/// Tolerated contacts (the precise rule): a colliding active pair (body a, body b) found with
/// contact information is accepted when it is not a margin-only violation, its penetration
/// depth is ≤ restingDepth, and one body, say a, belongs to an object part that is *placed*
/// in the segment's `from`, `to` or containing state while a contact polygon of that part
/// rests (as for stable releases, with placementTolerance) on a contact polygon of b at that
/// sample. "Placed in a state": an Object part with a contact annotation and a floating or
/// planar root, none of whose handles is held in the state's assignment, and not the object lifted
/// in a preplace waypoint (grasp-while-placed and pregrasp states have it placed). So the box
/// touching the table during the approach and at the start of the lift is accepted, the box
/// touching the table in the middle of a transfer loop is not. With tolerateGripperContacts (on
/// by default), a colliding pair (any depth) between a held object's part and its gripper's link
/// or one of the gripper's disabledCollisionLinks (HPP's <disable_collision link=...>, the
/// fingers) is accepted on a segment where that grasp holds in the from, to or containing state
/// — the rule planners apply through CollisionFilters (collision_filter.hpp): fingers may close
/// on the object.
///
/// The report lists each violation kind once per segment (the first sample where it occurs,
/// with the number of samples where it does), so a long bad segment gives one line per kind.
///
/// Thread safety: reentrant (own scratch per call). Complexity: one collision query, one
/// constraint evaluation and one forward kinematics per sample.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "afford/planning/planner.hpp"

namespace afford {

enum class ViolationKind {
  InvalidPath,      ///< the path is of another model, or a sample cannot be evaluated
  WrongStart,       ///< the path does not start at Problem::initial
  GoalNotReached,   ///< the path does not end at a goal
  Unlabelled,       ///< a segment has no transition, or an index out of the graph
  StartNotInState,  ///< a segment's start is not in its transition's from / containing state
  EndNotInState,    ///< a segment's end is not in its transition's to state
  StateSequence,    ///< the next segment's transition does not leave the state this one reached
  Discontinuity,    ///< a segment does not start where the previous one ends
  Jump,             ///< two consecutive samples farther apart than maxSampleDistance
  NotFinite,        ///< a NaN or infinite coordinate, or a non-unit rotation
  OutOfBounds,      ///< a coordinate outside its joint bounds
  Collision,        ///< an active pair collides (and is not a tolerated contact)
  PathConstraint,   ///< a sample violates its segment's path constraints (leaf of the start)
  GraspDrift,       ///< a held object moves relative to its gripper
  ObjectMoved,      ///< an object that is not held moves
  UnstableRelease,  ///< an object placed at a segment's end does not rest on a support
};
const char* toString(ViolationKind kind);

struct Violation {
  ViolationKind kind = ViolationKind::InvalidPath;
  /// Index of the segment (of the flattened path), -1 for the whole path.
  int segment = -1;
  /// Parameter of the first offending sample, relative to the segment's start.
  double parameter = 0.0;
  /// Samples of the segment where it occurs (1 for per-segment checks).
  std::size_t occurrences = 1;
  /// What, naming the transition, bodies, joints and the measured error.
  std::string details;
};

/// The state, constraint and rigid tolerances are raised to the graph's membershipTolerance
/// (afford/graph/membership.hpp) when they are below it: a path is checked to the precision its
/// problem states.
struct SolutionCheckOptions {
  double step = 0.005;  ///< sample spacing in path parameter (> 0)
  /// Start, goal and joins between segments: Lie-group distance (weights: Problem's).
  double configurationTolerance = 1e-6;
  double stateTolerance = 1e-6;       ///< Graph::contains
  double constraintTolerance = 1e-6;  ///< error norm of the path constraints
  double rigidTolerance = 1e-6;       ///< metres / radians: grasp drift and still objects
  double boundTolerance = 1e-9;
  double restingDepth = 1e-5;          ///< penetration accepted between an object and its support
  double placementTolerance = 1e-6;    ///< plane distance and inside margin of a resting polygon
  double normalAngleTolerance = 1e-6;  ///< radians between a contact normal and −(support's)
  /// Largest Lie-group distance between consecutive samples of a segment.
  double maxSampleDistance = 0.1;
  bool tolerateGripperContacts = true;
  bool checkGoal = true;
};

struct SolutionReport {
  std::vector<Violation> violations;
  std::size_t segments = 0, samples = 0;
  bool valid() const { return violations.empty(); }
  /// Number of violations of this kind.
  std::size_t count(ViolationKind kind) const;
  /// One line per violation ("kind, segment k at t = …: details"), or "valid (…)".
  std::string toString() const;
};

/// Checks `path` (flattened first) against `problem`. Throws std::invalid_argument when the
/// problem has no model, collision model or graph, or for a non-positive step; everything
/// else is reported.
SolutionReport checkSolution(const Problem& problem, const PathVector& path,
                             const SolutionCheckOptions& options = SolutionCheckOptions());

}  // namespace afford
