/// @file task_solvers.hpp
/// The computations behind the place and grasp commands, usable on their own (previews):
/// both project with core's Newton solver onto the constraints the graph factory builds
/// (placement, grasp), every other joint locked, and check collisions with the bodies that
/// moved.
///
/// Thread safety: reentrant (each call builds its own model and data).
#pragma once

#include "afford/editor/commands.hpp"

namespace afford::editor {

struct PlacementResult {
  std::string rootJoint;            ///< the object's root joint, e.g. "box/root_joint"
  std::vector<double> jointValues;  ///< its values (x y z qx qy qz qw)
  SE3 worldPose;                    ///< world_M_root
};

/// Throws std::invalid_argument naming the object, contact or support when unknown, when the
/// projection does not converge, or when the placed object collides (the support excepted).
PlacementResult solvePlacement(const CellDescription& cell, const PlaceRequest& request);

struct GraspResult {
  /// Values of the robot joints that carry the gripper, by prefixed joint name.
  std::map<std::string, std::vector<double>> jointValues;
  int attempt = 0;  ///< which start succeeded (0: from the current configuration)
};

/// The initial configuration (with the cell's initial values) with the gripper's chain
/// solved so that the gripper frame is on the handle on the handle's mask, within joint
/// bounds and free of collisions except between the held object and the gripper's link and
/// its disabledCollisionLinks. Throws std::invalid_argument naming gripper and handle when
/// unknown or when no start out of 1 + attempts succeeded.
GraspResult solveGrasp(const CellDescription& cell, const GraspRequest& request);

}  // namespace afford::editor
