/// @file commands.hpp
/// The editor's commands, made by these factory functions (the classes are private). Each
/// returns a command not yet applied; run it through Project::execute. Names of annotations
/// in a part (gripper, handle, contact, link) are the part's own, unprefixed; names in the
/// task (joints, grasps, supports) are the Model's prefixed ones ("arm/gripper").
///
/// Log types (Command::type) and what they change are listed in docs/editing.md.
/// Thread safety: the factories are reentrant.
#pragma once

#include <optional>

#include "afford/editor/command.hpp"
#include "afford/editor/serialization.hpp"

namespace afford::editor {

/// Which joint values a task command edits.
enum class JointRole { Initial, Goal };
const char* toString(JointRole role);
/// "initial" or "goal"; throws std::invalid_argument naming the text otherwise.
JointRole jointRoleFromString(const std::string& text);

// --- models ----------------------------------------------------------------------------------

/// Adds `part` at the end of the cell (type "import-robot", "import-object" or
/// "import-environment" by part.kind). Its meshes must be embedded (see import.hpp). Applying
/// refuses an empty prefix, one with '/', one already used, and sources buildCell refuses.
CommandPtr importPart(CellPart part);
/// Removes the part and the initial/goal values and graph weights naming it ("remove").
CommandPtr removePart(std::string prefix);
/// Renames a part's prefix, rewriting the joint values, graph rules and weights that name
/// "from/..." to "to/..." ("rename").
CommandPtr renamePart(std::string from, std::string to);
/// Sets the part's base pose in the world ("set-pose"); merges with the next set-pose of the
/// same part.
CommandPtr setBasePose(std::string prefix, SE3 pose);
/// Sets the cell's name and summary ("set-info").
CommandPtr setCellInfo(std::string name, std::string summary);

// --- annotations (in CellPart::annotations; the SRDF's are copied there first) ---------------

/// Applying refuses an unknown link, a name already used in the part, a negative clearance,
/// and (contacts) polygons with fewer than three points or indices out of range.
CommandPtr addGripper(std::string prefix, GripperAnnotation gripper);  ///< "add-gripper"
CommandPtr addHandle(std::string prefix, HandleAnnotation handle);     ///< "add-handle"
CommandPtr addContact(std::string prefix, ContactAnnotation contact);  ///< "add-contact"
/// Replace the annotation named `name` (the new one may have another name); merge with the
/// next edit of the same annotation (dragging a handle frame).
CommandPtr editGripper(std::string prefix, std::string name, GripperAnnotation gripper);
CommandPtr editHandle(std::string prefix, std::string name, HandleAnnotation handle);
CommandPtr editContact(std::string prefix, std::string name, ContactAnnotation contact);
CommandPtr removeGripper(std::string prefix, std::string name);
CommandPtr removeHandle(std::string prefix, std::string name);
CommandPtr removeContact(std::string prefix, std::string name);

/// The annotations that have a frame of their own (a position on their link).
enum class FrameAnnotation { Gripper, Handle };
const char* toString(FrameAnnotation kind);
/// "gripper" or "handle"; throws std::invalid_argument naming the text otherwise.
FrameAnnotation frameAnnotationFromString(const std::string& text);
/// Puts the frame of gripper or handle `name` of part `prefix` at `worldPose` in the world
/// ("set-world-pose"): its link-local position becomes world_M_link⁻¹ · worldPose, with
/// world_M_link the link's pose at the cell's initial configuration (what the studio's view
/// shows), so it maps back to `worldPose` there within round-off. Merges with the next
/// set-world-pose of the same annotation (a gizmo drag). Applying refuses an unknown part or
/// annotation, a link the built cell lacks and a non-finite or non-rotation pose.
CommandPtr setAnnotationWorldPose(std::string prefix, FrameAnnotation kind, std::string name,
                                  SE3 worldPose);

// --- task -------------------------------------------------------------------------------------

/// Sets one joint's initial or goal values (layout of CellDescription::initialJointValues);
/// empty `values` removes the entry ("set-joint"). Merges with the next set-joint of the same
/// joint and role. Applying refuses an unknown joint or a wrong count.
CommandPtr setJointValues(JointRole role, std::string joint, std::vector<double> values);
/// Sets an object's root pose (world_M_root) as initial or goal values of its floating or
/// planar root joint ("set-object-pose"; the goal form is what `afford edit set-goal` makes).
/// Merges like set-joint.
CommandPtr setObjectPose(JointRole role, std::string prefix, SE3 worldPose);

/// Where to put an object down.
struct PlaceRequest {
  std::string object;         ///< part prefix of a free-flying object
  std::string objectContact;  ///< prefixed contact of the object; empty: its first contact
  std::string support;        ///< prefixed contact of the support ("table/top")
  /// Where the object's contact centroid lands, world x and y (projected onto the support
  /// plane along its normal), and the turn about the support normal.
  double x = 0.0, y = 0.0, yaw = 0.0;
  JointRole role = JointRole::Initial;
};
/// Puts the object on the support ("place"): the pose is built so that the contact polygons
/// face each other at (x, y, yaw), then projected with the Newton solver onto the placement
/// constraint the graph uses (contact in the support plane, normals opposed, centroid inside),
/// every other joint locked; refused when the projection fails or the object then collides
/// with anything but its support. See task_solvers.hpp.
CommandPtr placeObject(PlaceRequest request);

/// A robot's gripper on an object's handle, for an initial configuration holding the object.
struct GraspRequest {
  std::string gripper;  ///< prefixed, e.g. "arm/gripper"
  std::string handle;   ///< prefixed, e.g. "box/top"
  std::uint64_t seed = 1;
  int attempts = 100;  ///< random restarts after the start from the current configuration
};
/// Solves the grasp constraint for the robot joints that carry the gripper and writes them as
/// initial values ("grasp"). Deterministic for a given seed. See task_solvers.hpp.
CommandPtr graspHandle(GraspRequest request);

/// Replaces the graph rules ("set-rules"). Applying refuses an invalid regular expression.
CommandPtr setGraphRules(std::vector<GraphRule> rules);
/// Sets (or with nullopt removes) the weight of a transition or chain ("set-weight").
/// Applying refuses a negative or non-finite weight and a name the graph does not have.
CommandPtr setGraphWeight(std::string name, std::optional<double> weight);
/// Replaces the solve settings: planner choice and parameters ("set-planner"). Applying
/// refuses settings validate() refuses.
CommandPtr setSolveSettings(SolveSettings settings);

// --- task model (CellDescription::task) -------------------------------------------------------

/// Sets the grasps holding in the initial or the goal state ("set-grasps"); empty: the
/// grasp-free state. Applying refuses an unknown gripper or handle, a gripper or handle given
/// twice, and a state the graph's rules exclude (the message lists the states they leave).
CommandPtr setTaskGrasps(JointRole role, std::vector<HeldHandle> grasps);
/// Replaces the complete goal configuration ("set-goal-configuration"; empty removes it).
/// Applying refuses an unknown joint or a wrong count of values.
CommandPtr setGoalConfiguration(std::map<std::string, std::vector<double>> values);
/// Locks a joint at a value in every state or in the listed states, replacing an existing
/// lock of that joint ("lock-joint"). Applying refuses an unknown joint, a value outside the
/// joint's limits and a state name the graph does not have.
CommandPtr lockJoint(LockedJoint lock);
/// Where a named configuration goes: the initial values, the goal values, or both (home: the
/// robot starts there and comes back to it).
enum class NamedStateRole { Initial, Goal, Home };
const char* toString(NamedStateRole role);
/// "initial", "goal" or "home"; throws std::invalid_argument naming the text otherwise.
NamedStateRole namedStateRoleFromString(const std::string& text);
/// Sets the joints of an SRDF `group_state` of part `prefix` as initial values, goal values or
/// both ("set-state"): the values are read from the part's SRDF when applied. Applying refuses
/// an unknown part, a state the SRDF does not have (the message lists the part's states), a
/// joint of the state the cell does not move and a value outside its joint's limits.
CommandPtr setNamedState(std::string prefix, std::string state, NamedStateRole role);
/// Removes the lock of a joint ("unlock-joint"); refused when the joint is not locked.
CommandPtr unlockJoint(std::string joint);
/// Replaces the rules over whole states ("set-state-rules", TaskModel::stateRules). Applying
/// refuses invalid patterns, unequal list lengths, rules that leave no state, and rules that
/// exclude the task's initial or goal state.
CommandPtr setStateRules(std::vector<StateRule> rules);
/// Balances a legged robot in every state, replacing its balance if it has one
/// ("set-balance", TaskModel::balance). Applying refuses an unknown robot, foot or
/// centre-of-mass joint, a foot not on the robot, and a robot (or subtree) without inertials.
CommandPtr setBalance(BalanceConstraint balance);
/// Stops balancing a robot ("remove-balance"); refused when it is not balanced.
CommandPtr removeBalance(std::string robot);
/// Sets the projection tolerance, error threshold and iteration cap ("set-projection").
/// Applying refuses a negative tolerance, a threshold <= 0 and a cap < 1.
CommandPtr setProjectionSettings(double tolerance, std::optional<double> errorThreshold,
                                 std::optional<int> maxIterations);

/// Overrides a joint's limits, replacing its earlier override ("set-joint-limits",
/// TaskModel::jointLimits). For a planar or floating root ("<prefix>/root_joint") `lower` and
/// `upper` (x y, or x y z) become the part's translation bounds (CellPart::rootLower) and only
/// the velocity and acceleration are kept as an override. Applying refuses an override that
/// sets nothing, and everything applyJointLimits refuses (an unknown joint with the closest
/// name, lower > upper naming the joint, coordinate and values, a value that is not finite, a
/// limit wider than the URDF's), and limits that put the joint's initial, goal, complete-goal
/// or locked value outside them.
CommandPtr setJointLimits(JointLimitOverride limits);
/// Removes a joint's override ("clear-joint-limits"); refused when it has none. A free root's
/// bounds are its part's and stay (set-joint-limits changes them).
CommandPtr clearJointLimits(std::string joint);
/// Sets the velocity and acceleration scaling of the time parametrization
/// ("set-speed-scaling", TaskModel::velocityScaling); refused outside (0, 1].
CommandPtr setSpeedScaling(double velocityScaling, double accelerationScaling);

// --- collision in the task (TaskModel margins, disabled pairs) and preplacement -------------

/// Sets the security margin of one pair type ("set-type-margin"). Applying refuses a negative
/// or non-finite margin.
CommandPtr setPairTypeMargin(PairType type, double margin);
/// States a margin for the pairs of a part or link, or of two of them, replacing a statement
/// naming the same bodies ("set-margin", MarginOverride). Applying refuses an unknown part or
/// link (the message gives the closest name) and a negative or non-finite margin.
CommandPtr setMarginOverride(MarginOverride statement);
/// Removes the statement naming `first` and `second` (either order; empty `second`: the
/// statement of `first` alone) ("remove-margin"); refused when there is none.
CommandPtr removeMarginOverride(std::string first, std::string second);
/// Disables the collision pair of two links ("disable-collision"), across parts too. Applying
/// refuses an unknown link (closest name given), the same link twice and a pair already
/// disabled by the task.
CommandPtr disableCollisionPair(DisabledPair pair);
/// Checks the pair again ("enable-collision"); refused when the task does not disable it
/// (pairs an SRDF disables are edited in the part's SRDF).
CommandPtr enableCollisionPair(DisabledPair pair);
/// Sets the preplacement distance of an object or of one of its contacts, replacing the
/// statement of the same object and contact ("set-preplacement"). Applying refuses an unknown
/// object, a contact not of that object and a negative or non-finite distance.
CommandPtr setPreplacementDistance(PreplacementDistance statement);
/// Removes the statement of the object and contact (empty: the object's own)
/// ("remove-preplacement"); refused when there is none.
CommandPtr removePreplacementDistance(std::string object, std::string contact);

// --- log --------------------------------------------------------------------------------------

/// Recreates a command from its log form {"command": type, "parameters": {...}}; meshes given
/// by hash are looked up in `meshes` (serialization.hpp). Throws std::invalid_argument naming
/// the type or the parameter that is missing or malformed.
CommandPtr commandFromJson(const nlohmann::json& entry, const MeshStore* meshes = nullptr);

}  // namespace afford::editor
