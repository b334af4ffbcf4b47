/// @file cell.hpp
/// The plain description of a cell: which models are placed where, from which sources, and
/// the initial configuration. It is what the project database persists and the editor edits;
/// `buildCell` turns it into the kinematic Model every algorithm uses.
///
/// Thread safety: plain values; buildCell is reentrant.
#pragma once

#include <array>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "afford/collision/collision.hpp"  // SecurityMargins, MarginOverride, DisabledPair
#include "afford/model/configuration.hpp"  // setJointConfiguration, formerly declared here
#include "afford/model/description.hpp"
#include "afford/model/model.hpp"

namespace afford {

struct ImportOptions;

/// A model's source texts. Meshes are resolved through the import options' package roots and
/// relative to `baseDirectory`.
struct ModelSource {
  std::string urdfName;  ///< file name or identity shown in messages, e.g. "common/arm.urdf"
  std::string urdf;      ///< URDF text
  std::string srdfName;
  std::string srdf;           ///< SRDF text, may be empty
  std::string baseDirectory;  ///< for relative mesh paths; empty when the model has no meshes
  /// Mesh file bytes by URI as written in the URDF. When not empty, buildCell reads every mesh
  /// from here and none from the file system (see ImportOptions::embeddedMeshes); filled by
  /// embedMeshes, persisted by the project database.
  std::map<std::string, std::string> meshes;
};

/// One robot, object or environment model placed in the cell.
struct CellPart {
  std::string prefix;
  PartKind kind = PartKind::Robot;
  JointType rootJoint = JointType::Fixed;
  SE3 basePose;
  /// Translation bounds of a planar/floating root (needed to sample object poses): the one
  /// place a free root's position bounds are kept. The scene file states them as the part's
  /// `bounds` or as the root joint's entry of `joint_limits`, the editor through
  /// set-joint-limits on "<prefix>/root_joint"; TaskModel::jointLimits never holds them.
  Vector3 rootLower = Vector3::Constant(-std::numeric_limits<double>::infinity());
  Vector3 rootUpper = Vector3::Constant(std::numeric_limits<double>::infinity());
  ModelSource source;
  /// When set, these replace the grippers, handles and contacts of the SRDF (whose other
  /// content, groups and disabled collisions, still applies).
  std::optional<PartAnnotations> annotations;
};

/// Allows or forbids grasps of handles by grippers, by regular expressions on their prefixed
/// names (full match, ECMAScript syntax). Rules are tried in order; the first whose two
/// patterns both match decides. Grasps no rule matches are allowed.
struct GraphRule {
  std::string grippers = ".*";
  std::string handles = ".*";
  bool allow = true;
};

/// A rule over whole grasp states (HPP's Rule(grippers, handles, link)): grippers[i] and
/// handles[i] pair up. Each gripper pattern selects the grippers it fully matches, which must
/// then hold a handle fully matching handles[i]; an empty handle pattern means "holds
/// nothing", an empty gripper pattern selects no gripper. Grippers no pattern selects may hold
/// anything. Patterns are regular expressions on prefixed names (ECMAScript; HPP's Python
/// anchors only the start, write "name.*" for that). See TaskModel::stateRules.
struct StateRule {
  std::vector<std::string> grippers;
  std::vector<std::string> handles;
  bool allow = true;
  friend bool operator==(const StateRule&, const StateRule&) = default;
};

/// A gripper holding a handle, by the Model's prefixed names ("pr2/l_gripper", "box/handle").
struct HeldHandle {
  std::string gripper;
  std::string handle;
  friend bool operator==(const HeldHandle&, const HeldHandle&) = default;
};

/// A joint held at a value (HPP's locked joint): fingers, a head, a torso, a mobile base.
struct LockedJoint {
  std::string joint;  ///< prefixed name
  /// The value, in the joint's layout (CellDescription::initialJointValues); it must lie
  /// within the joint's limits.
  std::vector<double> values;
  /// Names of the graph states in which it is locked (and so along every transition inside
  /// them); empty: every state and transition.
  std::vector<std::string> states;
  friend bool operator==(const LockedJoint&, const LockedJoint&) = default;
};

/// A joint's limits as the task states them (HPP's setJointBounds, MoveIt's joint_limits.yaml),
/// in place of the URDF's wherever the model's limits are used: sampling, bound validation,
/// the solution checker, projections, locked-joint and goal checks, time parametrization.
/// Overrides only narrow what the URDF documents (a motion outside the manufacturer's limits
/// cannot be executed); where the URDF gives no limit (every acceleration, a joint without a
/// velocity) any positive finite value holds. A free root's translation bounds are its part's
/// (CellPart::rootLower), so an override of a root joint states velocities and accelerations
/// only.
struct JointLimitOverride {
  std::string joint;  ///< prefixed name of a joint with a configuration (not a mimic)
  /// Position bounds of a revolute or prismatic joint (one value each); both empty: the URDF's.
  std::vector<double> lower, upper;
  /// Per velocity coordinate of the joint (nv values), or one value for all of them; empty:
  /// the URDF's. Units of the coordinate per second (per second squared).
  std::vector<double> velocity, acceleration;
  friend bool operator==(const JointLimitOverride&, const JointLimitOverride&) = default;
};

/// Quasi-static balance of a legged robot in every state (HPP's createStaticStabilityConstraint
/// after addPartialCom): both feet fixed in the world and the centre of mass fixed in the left
/// foot's frame, each where the reference configuration puts it. The reference is the initial
/// configuration (with the locked joints at their values), before its projection onto the
/// initial state.
struct BalanceConstraint {
  std::string robot;      ///< the robot part's prefix, e.g. "romeo"
  std::string leftFoot;   ///< prefixed joint (HPP names the ankle joint) or link name
  std::string rightFoot;  ///< the same
  /// Prefixed joints whose subtrees make the centre of mass (HPP's addPartialCom); empty:
  /// every link of the robot.
  std::vector<std::string> comOf;
  /// Components of the centre of mass (x, y, z in the left foot frame) that are kept; HPP's
  /// maskCom. (true, true, false) lets the robot crouch.
  std::array<bool, 3> comMask{true, true, true};
  friend bool operator==(const BalanceConstraint&, const BalanceConstraint&) = default;
};

/// The height of the preplacement waypoint (HPP's factory.setPreplacementDistance): how far
/// above its support an object is before it is put down or after it is lifted, measured along
/// the support normal. Stated per object, or per contact of an object (the most specific wins;
/// GraphOptions::preplacementDistance for objects not named).
struct PreplacementDistance {
  std::string object;      ///< the object part's prefix, e.g. "box"
  std::string contact;     ///< a prefixed contact of the object ("box/bottom"); empty: all of them
  double distance = 0.05;  ///< metres, finite and >= 0 (0: no preplacement waypoint)
  friend bool operator==(const PreplacementDistance&, const PreplacementDistance&) = default;
};

/// What the task states beyond joint values: the graph states of the initial and goal
/// configurations, a complete goal configuration, locked joints and the projection settings.
/// Defaults state today's task (start and goal in the grasp-free state, nothing locked).
struct TaskModel {
  /// The grasps holding in the initial configuration; empty: the grasp-free state. When not
  /// empty, the initial configuration is projected onto that state's constraints (a held
  /// object whose pose is not given is put in its gripper).
  std::vector<HeldHandle> initialGrasps;
  /// The grasps holding at the goal; empty: the grasp-free state.
  std::vector<HeldHandle> goalGrasps;
  /// A complete goal configuration (layout as initialJointValues; joints not listed keep
  /// their initial values), used as given: projected onto the goal state's constraints, and
  /// refused when the projection moves it more than projectionTolerance.
  std::map<std::string, std::vector<double>> goalConfiguration;
  std::vector<LockedJoint> lockedJoints;
  /// Rules over whole grasp states, applied with HPP's semantics to every complete grasp
  /// assignment (after the pair rules, CellDescription::graphRules): the first rule that
  /// applies decides, and a state no rule applies to is left out. Empty: every state the
  /// pair rules allow.
  std::vector<StateRule> stateRules;
  /// Legged robots balanced in every state (at most one per robot).
  std::vector<BalanceConstraint> balance;
  /// Security margins by pair type (CollisionOptions::margins), and per part, link or pair
  /// of them (CollisionOptions::marginOverrides; the most specific statement wins).
  SecurityMargins pairTypeMargins;
  std::vector<MarginOverride> marginOverrides;
  /// Body pairs never checked for collision, beyond those the parts' SRDFs disable: pairs
  /// across parts (a finger against an object's handle, a base against the floor).
  std::vector<DisabledPair> disabledPairs;
  /// Preplacement distances per object or contact (at most one statement per object and
  /// contact); objects not named use the graph option's default.
  std::vector<PreplacementDistance> preplacementDistances;
  /// Largest distance (Lie-group, over the joints the user gave) by which projecting the
  /// initial or the complete goal configuration onto its state may move it.
  double projectionTolerance = 1e-3;
  /// Newton projection settings of the problem (HPP's setErrorThreshold and
  /// setMaxIterProjection); nullopt: the solver's defaults.
  std::optional<double> errorThreshold;
  std::optional<int> maxProjectionIterations;
  /// Joint limit overrides, at most one per joint (JointLimitOverride).
  std::vector<JointLimitOverride> jointLimits;
  /// Fractions of the velocity and acceleration limits the time parametrization uses, in
  /// (0, 1] (MoveIt's velocity and acceleration scaling factors): 0.5 runs the trajectory
  /// within half of every limit.
  double velocityScaling = 1.0;
  double accelerationScaling = 1.0;
  friend bool operator==(const TaskModel&, const TaskModel&) = default;
};

struct CellDescription {
  std::string name;
  std::string summary;
  std::vector<CellPart> parts;
  /// Initial values by prefixed joint name, in that joint's configuration layout (1 value for
  /// revolute/prismatic, angle for continuous, x y theta for planar, x y z qx qy qz qw for
  /// floating). Joints not listed start at the neutral configuration.
  std::map<std::string, std::vector<double>> initialJointValues;
  /// The goal, in the same layout: object root joints give target poses, joints of
  /// articulated objects (a drawer) target values. Robot joints are usually left free; a
  /// robot joint listed here is part of the goal too.
  std::map<std::string, std::vector<double>> goalJointValues;
  /// Which gripper/handle pairs the constraint graph may use.
  std::vector<GraphRule> graphRules;
  /// Weights of graph transitions or chains by name (GraphOptions::weights): how often a
  /// planner picks them. Names the graph does not have are refused by buildGraph.
  std::map<std::string, double> graphWeights;
  TaskModel task;
};

struct Cell {
  std::shared_ptr<const Model> model;
  Vector initialConfiguration;
};

/// Parses every part's sources and assembles them, with the task's joint limit overrides
/// applied (applyJointLimits). Throws ImportError or std::invalid_argument (naming the part,
/// file, joint and value) for bad input.
Cell buildCell(const CellDescription& cell, const ImportOptions& options);

/// Reads the bytes of every mesh file the part's URDF refers to (resolved as buildCell would,
/// through `options`' package roots and source.baseDirectory) into source.meshes, so that the
/// part no longer needs the file system. Throws ImportError naming the file when a collision
/// mesh cannot be read; visual meshes that are missing are skipped and named in `warnings`.
void embedMeshes(ModelSource& source, const ImportOptions& options,
                 std::vector<std::string>* warnings = nullptr);

/// The part's annotations: `annotations` when set, else those of its SRDF (empty without one),
/// a robot's grippers with the finger joints completeFingerJoints derives, as buildCell uses
/// them. Throws ImportError for a malformed SRDF or URDF.
PartAnnotations annotationsOf(const CellPart& part);

/// The part's SRDF with its grippers, handles and contacts replaced by annotationsOf(part)
/// (writeAnnotatedSrdf, io/srdf_writer.hpp): the integrator's document is kept as written but
/// for those elements. Throws ImportError for a malformed SRDF or URDF text.
std::string writePartSrdf(const CellPart& part);

/// Writes `overrides` into `model`'s position, velocity and acceleration limits. Throws
/// std::invalid_argument naming the joint, the coordinate and the values for an unknown joint
/// (with the closest name), a joint given twice, a mimic joint, position bounds on a joint
/// other than revolute or prismatic (a free root's are its part's), a wrong count of values, a
/// value that is not finite, lower > upper, a velocity or acceleration <= 0, and a limit wider
/// than the URDF's. `model` is unchanged when it throws.
void applyJointLimits(Model& model, const std::vector<JointLimitOverride>& overrides);

/// Throws std::invalid_argument starting with `what` when `values` (layout as above) put a
/// coordinate of the joint outside its position limits, or as setJointConfiguration throws.
void checkWithinLimits(const Model& model, JointIndex joint, const std::vector<double>& values,
                       const std::string& what);

}  // namespace afford
