/// @file model.hpp
/// The kinematic model of a whole cell (the composite robot of Mirabel 2017): one tree of joints
/// that joins every robot, every movable object and the fixed environment, with named frames
/// and bodies. Model (immutable after building, shared by threads as shared_ptr<const Model>)
/// is separate from Data (per-thread scratch), as in Pinocchio.
///
/// Configuration layout: `q` (size nq) concatenates the joints' configurations; velocities and
/// tangent vectors (size nv) concatenate their velocities. Per joint type:
///  - fixed: never a joint of the tree (merged into frames);
///  - revolute, prismatic: nq = nv = 1;
///  - continuous: nq = 2 (cos, sin), nv = 1 (SO(2));
///  - planar: nq = 4 (x, y, cos, sin), nv = 3 (vx, vy, wz in the joint frame; SE(2));
///  - floating: nq = 7 (x, y, z, qx, qy, qz, qw), nv = 6 (v, w in the joint frame; SE(3)).
/// Mimic joints take no configuration: their value is multiplier * q[master] + offset.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "afford/math/se3.hpp"
#include "afford/model/description.hpp"

namespace afford {

using Vector = Eigen::VectorXd;
using Matrix = Eigen::MatrixXd;
using Matrix6X = Eigen::Matrix<double, 6, Eigen::Dynamic>;
using Matrix3X = Eigen::Matrix<double, 3, Eigen::Dynamic>;

using JointIndex = int;
using FrameIndex = int;

/// What a model part is, for collision pair types, messages and the GUI.
enum class PartKind { Robot, Object, Environment };
const char* toString(PartKind kind);

struct Joint {
  std::string name;
  JointType type = JointType::Revolute;  ///< never Fixed (universe excepted)
  JointIndex parent = -1;                ///< -1 for the universe (joint 0)
  SE3 placement;                         ///< parentJoint_M_joint at q = 0
  Vector3 axis = Vector3::UnitZ();       ///< revolute/continuous/prismatic, in the joint frame
  int idxQ = 0, nq = 0;                  ///< slice of q
  int idxV = 0, nv = 0;                  ///< slice of v
  /// Mimic: nq = nv = 0, value = multiplier * q[master.idxQ] + offset.
  JointIndex mimicMaster = -1;
  double mimicMultiplier = 1.0;
  double mimicOffset = 0.0;
  int part = -1;  ///< index into Model::parts
};

enum class FrameType { Body, Joint, Fixed, Operational };

struct Frame {
  std::string name;
  FrameType type = FrameType::Body;
  JointIndex parentJoint = 0;
  SE3 placement;  ///< parentJoint_M_frame
  int part = -1;
};

/// A robot, an object or an environment model added to the cell.
struct Part {
  std::string prefix;  ///< "ur5": names are "ur5/<name in file>"
  PartKind kind = PartKind::Robot;
  JointType rootJoint = JointType::Fixed;
  SE3 basePose;  ///< world_M_root at q = 0 (the root joint is placed here)
  std::vector<JointIndex> joints;
  std::vector<FrameIndex> bodies;
  std::string sourcePath;
};

/// Geometry of a body, placed relative to its parent joint.
struct GeometryObject {
  std::string name;      ///< "<link>/collision_<k>" with the part prefix
  FrameIndex body = -1;  ///< the link frame it belongs to
  JointIndex parentJoint = 0;
  SE3 placement;  ///< parentJoint_M_geometry
  Shape shape;
  std::optional<Eigen::Vector4d> rgba;
};

/// The mass of a link with a URDF <inertial> (links without one, or with mass 0, have none).
struct LinkInertial {
  FrameIndex body = -1;  ///< the link's Body frame
  double mass = 0.0;
  Vector3 centerOfMass = Vector3::Zero();  ///< in the link frame
};

struct Model {
  std::vector<Joint> joints;  ///< joints[0] is the universe
  std::vector<Frame> frames;
  /// Links with a positive mass, in frame order (see center_of_mass.hpp).
  std::vector<LinkInertial> inertials;
  std::vector<Part> parts;
  std::vector<GeometryObject> collisionGeometries;
  std::vector<GeometryObject> visualGeometries;
  int nq = 0, nv = 0;
  /// Bounds per configuration coordinate (+-inf where none; quaternion and (cos, sin)
  /// coordinates are bounded by +-1).
  Vector lowerPositionLimit, upperPositionLimit;
  /// Per velocity coordinate, +inf where none.
  Vector velocityLimit, accelerationLimit, effortLimit;
  /// Index in `joints` owning velocity coordinate k (for messages).
  std::vector<JointIndex> jointOfV;
  std::vector<JointIndex> jointOfQ;
  /// Semantic annotations with link names already prefixed.
  std::vector<GripperAnnotation> grippers;
  std::vector<HandleAnnotation> handles;
  std::vector<ContactAnnotation> contacts;
  std::vector<DisabledCollision> disabledCollisions;
  std::vector<GroupStateDescription> groupStates;
  std::vector<std::string> warnings;

  /// Throws std::out_of_range naming `name` when absent.
  JointIndex jointIndex(const std::string& name) const;
  FrameIndex frameIndex(const std::string& name) const;
  std::optional<JointIndex> findJoint(const std::string& name) const;
  std::optional<FrameIndex> findFrame(const std::string& name) const;
  /// True when `ancestor` is on the path from `joint` to the universe (inclusive).
  bool supports(JointIndex ancestor, JointIndex joint) const;
  /// The configuration at which every joint is at zero (identity rotations).
  Vector neutralConfiguration() const;
  /// Name of the joint owning configuration coordinate i, with the coordinate's role.
  std::string describeQIndex(int i) const;

  // Lookup tables, filled by ModelBuilder.
  std::unordered_map<std::string, JointIndex> jointByName;
  std::unordered_map<std::string, FrameIndex> frameByName;
};

/// Per-thread buffers for kinematic queries on one Model.
struct Data {
  explicit Data(const Model& model);
  std::vector<SE3> oMi;  ///< world_M_joint, after forwardKinematics
  std::vector<SE3> oMf;  ///< world_M_frame, after updateFramePlacements
  Matrix6X Jworld;       ///< scratch
  /// Per joint, the mass and first moment (world) of the selected links of its subtree: scratch
  /// of centerOfMassJacobian.
  std::vector<double> subtreeMass;
  std::vector<Vector3> subtreeMoment;
  Matrix3X Jcom;  ///< scratch of centre-of-mass functions
};

}  // namespace afford
