/// @file builder.hpp
/// Assembles robots, objects and environment bodies into one composite Model.
///
/// Names from each file are prefixed with the part's prefix and '/', e.g. "ur5/wrist_3_link".
/// Fixed URDF joints are merged into frames of their parent joint (the tree holds only joints
/// that move). Thread safety: a builder is used by one thread; the Model it returns is
/// immutable.
#pragma once

#include <memory>

#include "afford/model/model.hpp"

namespace afford {

struct PartOptions {
  PartKind kind = PartKind::Robot;
  /// Joint that attaches the root link to the world: Fixed, Planar or Floating.
  JointType rootJoint = JointType::Fixed;
  SE3 basePose;  ///< world_M_root at q = 0
  /// Translation bounds of a planar/floating root (x y [z] lower, then upper); required to
  /// sample configurations of free objects.
  Vector3 rootLower = Vector3::Constant(-std::numeric_limits<double>::infinity());
  Vector3 rootUpper = Vector3::Constant(std::numeric_limits<double>::infinity());
};

class ModelBuilder {
 public:
  /// Adds a URDF-described part with its optional SRDF semantics. Environment parts never
  /// move: their movable joints are frozen at the neutral value (0 clamped into the limits)
  /// and a warning names them. Throws std::invalid_argument
  /// for a duplicate prefix, a link or joint name used twice, an SRDF naming an unknown link,
  /// a mimic joint whose master is not a 1-DoF joint of the same part, or a cycle.
  /// The message names the part's source file.
  ModelBuilder& add(const std::string& prefix, const RobotDescription& robot,
                    const SemanticDescription* semantics = nullptr,
                    const PartOptions& options = PartOptions());

  /// An operational frame rigidly attached to an existing frame (e.g. a gripper).
  ModelBuilder& addOperationalFrame(const std::string& name, const std::string& parentFrame,
                                    const SE3& parentMframe);

  /// Finalizes limits and lookup tables. The builder is left empty.
  std::shared_ptr<const Model> build();

 private:
  void ensureStarted();
  std::unique_ptr<Model> model_;
};

}  // namespace afford
