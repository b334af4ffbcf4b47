/// @file kinematics.hpp
/// Forward kinematics and frame Jacobians as free functions over (Model, Data) (Pinocchio's
/// style). Thread safety: concurrent calls are safe on distinct Data objects.
#pragma once

#include "afford/model/model.hpp"

namespace afford {

/// Computes data.oMi for every joint. Precondition: q.size() == model.nq (asserted).
void forwardKinematics(const Model& model, Data& data, const Vector& q);
/// Computes data.oMf for every frame from data.oMi. Precondition: forwardKinematics was called.
void updateFramePlacements(const Model& model, Data& data);
/// forwardKinematics + updateFramePlacements.
void framesForwardKinematics(const Model& model, Data& data, const Vector& q);
/// world_M_frame; requires forwardKinematics (not updateFramePlacements).
SE3 framePlacement(const Model& model, const Data& data, FrameIndex frame);

/// How a frame Jacobian's twist is expressed.
enum class ReferenceFrame {
  /// Spatial twist in world axes, linear part = velocity of the point at the world origin.
  World,
  /// World axes, linear part = velocity of the frame origin.
  LocalWorldAligned,
  /// Frame axes, linear part = velocity of the frame origin.
  Local,
};

/// J (6 x nv) such that the twist of `frame` is J v for a tangent vector v at q, i.e.
/// d/dt placement(integrate(q, t v)) at t = 0. Requires forwardKinematics at q.
void computeFrameJacobian(const Model& model, Data& data, FrameIndex frame,
                          ReferenceFrame reference, Matrix6X& J);

/// The same for a point/frame rigidly attached to joint `joint` at joint_M_point.
void computeJointPointJacobian(const Model& model, Data& data, JointIndex joint,
                               const SE3& jointMpoint, ReferenceFrame reference, Matrix6X& J);

}  // namespace afford
