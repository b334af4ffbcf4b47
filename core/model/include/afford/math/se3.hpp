/// @file se3.hpp
/// Rigid transforms and the SO(3)/SE(3) exponential and logarithm maps.
///
/// Notation (see docs/frames.md): `a_M_b` is the pose of frame b expressed in frame a, so that
/// `a_M_c = a_M_b * b_M_c` and a point p_b in b is `a_M_b.act(p_b)` in a. Twists are
/// (linear, angular), 6-vectors, the linear part first (Pinocchio's convention).
///
/// Thread safety: all functions are pure.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace afford {

using Vector3 = Eigen::Vector3d;
using Matrix3 = Eigen::Matrix3d;
using Vector6 = Eigen::Matrix<double, 6, 1>;
using Matrix6 = Eigen::Matrix<double, 6, 6>;
using Quaternion = Eigen::Quaterniond;

/// Skew-symmetric matrix such that skew(a) * b == a.cross(b).
Matrix3 skew(const Vector3& a);

/// A rigid transform (rotation R, translation t): x -> R x + t.
struct SE3 {
  Matrix3 R = Matrix3::Identity();
  Vector3 t = Vector3::Zero();

  SE3() = default;
  SE3(const Matrix3& rotation, const Vector3& translation) : R(rotation), t(translation) {}
  SE3(const Quaternion& q, const Vector3& translation)
      : R(q.normalized().toRotationMatrix()), t(translation) {}

  static SE3 Identity() { return SE3(); }
  /// From roll-pitch-yaw (URDF convention: R = Rz(yaw) Ry(pitch) Rx(roll)).
  static SE3 fromRpy(const Vector3& xyz, const Vector3& rpy);
  static SE3 translation(const Vector3& xyz) { return SE3(Matrix3::Identity(), xyz); }

  SE3 operator*(const SE3& o) const { return SE3(R * o.R, R * o.t + t); }
  SE3 inverse() const { return SE3(R.transpose(), -(R.transpose() * t)); }
  /// Transforms a point.
  Vector3 act(const Vector3& p) const { return R * p + t; }
  /// Transforms a point by the inverse transform.
  Vector3 actInv(const Vector3& p) const { return R.transpose() * (p - t); }
  Quaternion quaternion() const { return Quaternion(R); }
  Eigen::Matrix4d matrix() const;
  /// Adjoint matrix mapping twists expressed in the child frame to the parent frame.
  Matrix6 adjoint() const;
  bool isApprox(const SE3& o, double prec = 1e-12) const {
    return R.isApprox(o.R, prec) && (t - o.t).norm() <= prec * std::max(1.0, t.norm());
  }
};

/// Rotation matrix of angle |w| about w / |w| (Rodrigues).
Matrix3 exp3(const Vector3& w);
/// Inverse of exp3, angle in [0, pi]. Robust near 0 and near pi.
Vector3 log3(const Matrix3& R);
/// Jacobian of log3 at R: d log3(R exp3(dw)) / d dw at dw = 0 (right Jacobian inverse).
Matrix3 Jlog3(const Vector3& w);
/// Exponential of a twist (v, w) on SE(3).
SE3 exp6(const Vector6& nu);
/// Logarithm of a transform, inverse of exp6.
Vector6 log6(const SE3& M);
/// Jacobian of log6 at M: d log6(M exp6(d)) / d d at d = 0.
Matrix6 Jlog6(const SE3& M);

/// Uniformly distributed rotation given three uniform numbers in [0, 1) (Shoemake 1992).
Quaternion uniformQuaternion(double u1, double u2, double u3);

}  // namespace afford
