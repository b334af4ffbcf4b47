// A small damped-least-squares inverse kinematics for tests: puts a gripper frame on a handle
// frame (on the handle's masked DoF) by moving only the robot joints that carry the gripper,
// from random starts, with a caller's acceptance test (e.g. collision-free).
#pragma once

#include <functional>
#include <optional>
#include <random>
#include <vector>

#include "afford/model/kinematics.hpp"
#include "afford/model/model.hpp"

namespace afford::test {

/// world_M_gripper at the configuration of the last forwardKinematics(model, data, q).
SE3 gripperPlacement(const Model& model, const Data& data, const GripperAnnotation& gripper);
/// world_M_handle, likewise.
SE3 handlePlacement(const Model& model, const Data& data, const HandleAnnotation& handle);

/// Velocity indices of the 1-DoF joints on the path from the gripper's link to its part's
/// root (the arm joints; a hand's finger joints are not on that path).
std::vector<int> gripperChainDofs(const Model& model, const GripperAnnotation& gripper);

struct GraspIkOptions {
  int maxStarts = 300;       ///< random starts (the first start is q0 itself)
  int maxIterations = 60;    ///< Newton steps per start
  double tolerance = 1e-10;  ///< on the norm of the masked log6 error
  double damping = 1e-4;     ///< lambda^2 in J^T (J J^T + lambda^2 I)^-1
  double maxStep = 0.5;      ///< largest joint step (radians or metres) per iteration
};

/// Searches q with gripper frame == world_M_target on `mask` (rows of log6(target^-1 M)),
/// changing only gripperChainDofs(gripper) in q0, within joint limits, such that
/// accept(q) holds. The error is e = log6(target^-1 * world_M_gripper), its Jacobian
/// Jlog6(target^-1 M) J_local, the step dq = -J^T (J J^T + lambda^2 I)^-1 e.
/// Returns nullopt when no start converged to an accepted configuration.
std::optional<Vector> solveGraspIk(const Model& model, const GripperAnnotation& gripper,
                                   const SE3& target, const DofMask& mask, const Vector& q0,
                                   std::mt19937_64& rng,
                                   const std::function<bool(const Vector&)>& accept,
                                   const GraspIkOptions& options = GraspIkOptions());

}  // namespace afford::test
