/// @file configuration.hpp
/// Lie-group operations on a Model's configuration space: a product of R^n, SO(2) and SE(3)
/// (planar joints: SE(2)). All functions are pure and thread-safe; sizes are checked and a
/// mismatch throws std::invalid_argument naming the sizes.
#pragma once

#include <random>
#include <vector>

#include "afford/model/model.hpp"

namespace afford {

/// q ⊕ v: moves q along the tangent vector v (size nv) for unit time.
Vector integrate(const Model& model, const Vector& q, const Vector& v);
/// q1 ⊖ q0: the tangent vector v such that integrate(q0, v) == q1.
Vector difference(const Model& model, const Vector& q0, const Vector& q1);
/// Geodesic interpolation: q0 at t = 0, q1 at t = 1.
Vector interpolate(const Model& model, const Vector& q0, const Vector& q1, double t);
/// Norm of the weighted difference, sqrt(sum_k (w_k d_k)^2); weights of size nv or empty (= 1).
double distance(const Model& model, const Vector& q0, const Vector& q1,
                const Vector& weights = Vector());
/// Projects quaternions and (cos, sin) pairs back to unit norm.
void normalize(const Model& model, Vector& q);
bool isNormalized(const Model& model, const Vector& q, double tolerance = 1e-9);

/// Uniform within position bounds (uniform on SO(3) and SO(2)); throws std::invalid_argument
/// naming the joint when a translation bound needed for sampling is infinite.
Vector randomConfiguration(const Model& model, std::mt19937_64& rng);

/// Throws std::invalid_argument when q has the wrong size, a NaN or infinite value (naming the
/// joint and coordinate), or a non-unit quaternion/complex number.
void checkConfiguration(const Model& model, const Vector& q);
/// Whether every bounded coordinate lies in [lower - tol, upper + tol].
bool withinBounds(const Model& model, const Vector& q, double tolerance = 0.0);
/// Clamps bounded coordinates into their limits (rotation coordinates untouched).
void clampToBounds(const Model& model, Vector& q);

/// The pose stored in the 7 coordinates of a floating joint starting at q[i] (x y z qx qy qz qw).
SE3 floatingPose(const Vector& q, int i);
/// Writes a pose into the 7 coordinates at q[i], with qw >= 0 so a rotation has one
/// representation.
void setFloatingPose(Vector& q, int i, const SE3& M);

/// Writes `values` for one joint into q, in the layout of CellDescription::initialJointValues:
/// a position or angle for 1-DoF joints, x y theta for planar joints, x y z qx qy qz qw for
/// floating joints. Throws std::invalid_argument naming the joint when the count is wrong, a
/// value is not finite, or the joint mimics another.
void setJointConfiguration(const Model& model, JointIndex joint, const std::vector<double>& values,
                           Vector& q);

/// The value of a 1-DoF joint (revolute, prismatic, continuous angle; mimic joints resolved).
double jointValue(const Model& model, JointIndex joint, const Vector& q);

}  // namespace afford
