/// @file description.hpp
/// Plain descriptions of robots and objects as read from URDF/SRDF files, before they are
/// assembled into a kinematic Model. These are values: copyable, comparable, no behaviour.
///
/// Thread safety: plain data; const access from many threads is safe.
#pragma once

#include <array>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "afford/math/se3.hpp"

namespace afford {

enum class JointType { Fixed, Revolute, Continuous, Prismatic, Planar, Floating };

/// "revolute", "continuous", ... (URDF spelling).
const char* toString(JointType type);

/// The material colour of a run of a mesh's triangles: the diffuse colour (and opacity) of the
/// file's material for one of its sub-meshes (COLLADA, OBJ with its MTL, glTF, PLY ...).
struct MeshColour {
  int firstTriangle = 0;
  int triangleCount = 0;
  Eigen::Vector4d rgba = Eigen::Vector4d::Ones();  ///< each in [0, 1]
  friend bool operator==(const MeshColour&, const MeshColour&) = default;
};

/// A triangle mesh in metres, in the frame of the file it was read from (after unit and
/// up-axis conversion and the URDF `scale`).
struct Mesh {
  std::vector<Vector3> vertices;
  std::vector<Eigen::Vector3i> triangles;
  /// The file's material colours, in triangle order without overlap; empty when the file
  /// states none (STL, a mesh without materials): the URDF's colour applies then.
  std::vector<MeshColour> colours;
  /// Absolute path (or other identity) of the file it came from.
  std::string source;
};

struct Box {
  Vector3 size = Vector3::Ones();  ///< full side lengths
};
struct Cylinder {
  double radius = 1.0;
  double length = 1.0;  ///< along z, centred on the origin
};
struct Sphere {
  double radius = 1.0;
};
struct MeshShape {
  std::string uri;                   ///< as written in the file
  std::string resolvedPath;          ///< absolute path after package:// resolution
  Vector3 scale = Vector3::Ones();   ///< URDF scale (already applied to `mesh`)
  std::shared_ptr<const Mesh> mesh;  ///< null when the file is absent (visual only)
};
using Shape = std::variant<Box, Cylinder, Sphere, MeshShape>;

struct GeometryDescription {
  std::string name;
  SE3 origin;  ///< link_M_geometry
  Shape shape;
  std::optional<Eigen::Vector4d> rgba;
};

struct LinkDescription {
  std::string name;
  std::vector<GeometryDescription> visuals;
  std::vector<GeometryDescription> collisions;
  double mass = 0.0;                       ///< URDF <inertial><mass>; 0 without an inertial
  Vector3 centerOfMass = Vector3::Zero();  ///< URDF <inertial><origin xyz>, in the link frame
};

/// Joint limits. For revolute/prismatic, lower/upper are one value; for planar and floating
/// joints they bound the translation part (x, y[, z]) and default to infinite.
struct JointLimitsDescription {
  std::vector<double> lower;
  std::vector<double> upper;
  double velocity = std::numeric_limits<double>::infinity();
  double effort = std::numeric_limits<double>::infinity();
  /// URDF has no acceleration limit; set from other sources (joint_limits.yaml, the editor).
  double acceleration = std::numeric_limits<double>::infinity();
};

struct MimicDescription {
  std::string joint;  ///< the joint mimicked
  double multiplier = 1.0;
  double offset = 0.0;
};

struct JointDescription {
  std::string name;
  JointType type = JointType::Fixed;
  std::string parentLink;
  std::string childLink;
  SE3 origin;                       ///< parentLink_M_childLink at q = 0
  Vector3 axis = Vector3::UnitX();  ///< unit, in the child link frame
  JointLimitsDescription limits;
  std::optional<MimicDescription> mimic;
};

struct RobotDescription {
  std::string name;
  std::string rootLink;
  std::vector<LinkDescription> links;
  std::vector<JointDescription> joints;
  /// Where it was read from (for messages); empty for models built in code.
  std::string sourcePath;
  /// Non-fatal import findings (e.g. a missing visual mesh).
  std::vector<std::string> warnings;

  const LinkDescription* findLink(const std::string& name) const;
  const JointDescription* findJoint(const std::string& name) const;
};

// ---------------------------------------------------------------------------------------------
// SRDF semantics, with HPP's manipulation annotations.

/// A finger joint of a gripper with the values it takes open and closed (rad or m). While
/// planning it is locked at `open`; the time parametrization drives it to `closed` during the
/// dwell of each grasp and back at each release (docs/post-processing.md).
struct FingerJoint {
  std::string joint;  ///< one-coordinate (revolute or prismatic), not a mimic joint
  double open = 0.0;
  double closed = 0.0;
  friend bool operator==(const FingerJoint&, const FingerJoint&) = default;
};

/// A frame on a robot (or object) that can hold a handle; its x-axis is the approach direction.
struct GripperAnnotation {
  std::string name;
  std::string link;
  SE3 position;  ///< link_M_gripper
  double clearance = 0.0;
  /// Links allowed to touch the grasped object (HPP `<disable_collision link=...>`).
  std::vector<std::string> disabledCollisionLinks;
  /// The joints that open and close it (Afford's `<finger>` SRDF child; else derived from the
  /// SRDF `end_effector` and the kinematic tree, see fingerJointsOf).
  std::vector<FingerJoint> fingers;
};

/// DoF order: translations x y z, rotations x y z. true = constrained.
using DofMask = std::array<bool, 6>;

struct HandleAnnotation {
  std::string name;
  std::string link;
  SE3 position;  ///< link_M_handle
  double clearance = 0.0;
  DofMask mask{true, true, true, true, true, true};
  /// Defaults to the negation of `mask` when absent.
  std::optional<DofMask> maskComplement;
  /// In the handle frame; the approach is along -x of the gripper by convention.
  Vector3 approachingDirection = Vector3::UnitX();
  DofMask complement() const;
};

/// Planar convex polygons on a link, normal out of the body (counter-clockwise seen from out).
struct ContactAnnotation {
  std::string name;
  std::string link;
  std::vector<Vector3> points;             ///< in the link frame
  std::vector<std::vector<int>> polygons;  ///< indices into `points`
};

struct DisabledCollision {
  std::string link1;
  std::string link2;
  std::string reason;
};

struct GroupDescription {
  std::string name;
  std::vector<std::string> links;
  std::vector<std::string> joints;
  std::vector<std::pair<std::string, std::string>> chains;  ///< (base_link, tip_link)
  std::vector<std::string> subgroups;
};

struct GroupStateDescription {
  std::string name;
  std::string group;
  std::vector<std::pair<std::string, std::vector<double>>> jointValues;
};

/// An SRDF `<end_effector>`: the group of links and joints that make a hand, attached to
/// `parentLink`.
struct EndEffectorDescription {
  std::string name;
  std::string parentLink;
  std::string group;
  std::string parentGroup;  ///< empty when not given
};

struct SemanticDescription {
  std::string robotName;
  std::string sourcePath;
  std::vector<GroupDescription> groups;
  std::vector<GroupStateDescription> groupStates;
  std::vector<EndEffectorDescription> endEffectors;
  std::vector<DisabledCollision> disabledCollisions;
  std::vector<GripperAnnotation> grippers;
  std::vector<HandleAnnotation> handles;
  std::vector<ContactAnnotation> contacts;
  std::vector<std::string> warnings;
};

/// The manipulation annotations of one part, as the editor edits and the project stores them
/// (CellPart::annotations) and as an SRDF states them.
struct PartAnnotations {
  std::vector<GripperAnnotation> grippers;
  std::vector<HandleAnnotation> handles;
  std::vector<ContactAnnotation> contacts;
};

}  // namespace afford
