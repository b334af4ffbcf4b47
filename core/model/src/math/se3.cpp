#include "afford/math/se3.hpp"

#include <algorithm>
#include <cmath>

namespace afford {

Matrix3 skew(const Vector3& a) {
  Matrix3 S;
  S << 0, -a.z(), a.y(), a.z(), 0, -a.x(), -a.y(), a.x(), 0;
  return S;
}

SE3 SE3::fromRpy(const Vector3& xyz, const Vector3& rpy) {
  const Matrix3 R =
      (Eigen::AngleAxisd(rpy.z(), Vector3::UnitZ()) * Eigen::AngleAxisd(rpy.y(), Vector3::UnitY()) *
       Eigen::AngleAxisd(rpy.x(), Vector3::UnitX()))
          .toRotationMatrix();
  return SE3(R, xyz);
}

Eigen::Matrix4d SE3::matrix() const {
  Eigen::Matrix4d M = Eigen::Matrix4d::Identity();
  M.topLeftCorner<3, 3>() = R;
  M.topRightCorner<3, 1>() = t;
  return M;
}

Matrix6 SE3::adjoint() const {
  Matrix6 A;
  A.topLeftCorner<3, 3>() = R;
  A.topRightCorner<3, 3>() = skew(t) * R;
  A.bottomLeftCorner<3, 3>().setZero();
  A.bottomRightCorner<3, 3>() = R;
  return A;
}

Matrix3 exp3(const Vector3& w) {
  const double theta2 = w.squaredNorm();
  const Matrix3 W = skew(w);
  double a, b;
  if (theta2 < 1e-8) {
    a = 1.0 - theta2 / 6.0;
    b = 0.5 - theta2 / 24.0;
  } else {
    const double theta = std::sqrt(theta2);
    a = std::sin(theta) / theta;
    b = (1.0 - std::cos(theta)) / theta2;
  }
  return Matrix3::Identity() + a * W + b * W * W;
}

Vector3 log3(const Matrix3& R) {
  const Vector3 axial(R(2, 1) - R(1, 2), R(0, 2) - R(2, 0), R(1, 0) - R(0, 1));
  // atan2 keeps full precision near 0 and pi, where acos of the trace does not.
  const double s = 0.5 * axial.norm();
  const double c = 0.5 * (R.trace() - 1.0);
  const double theta = std::atan2(s, c);
  if (theta < 1e-6) {
    // theta / sin(theta) ~ 1 + theta^2 / 6.
    return 0.5 * (1.0 + theta * theta / 6.0) * axial;
  }
  if (theta > M_PI - 1e-3) {
    // Near pi the antisymmetric part vanishes: recover the axis from the symmetric part,
    // (R + R^T) / 2 = cos(theta) I + (1 - cos(theta)) n n^T.
    const Matrix3 B = (0.5 * (R + R.transpose()) - c * Matrix3::Identity()) / (1.0 - c);
    int k;
    B.diagonal().maxCoeff(&k);
    Vector3 n = B.col(k) / std::sqrt(std::max(B(k, k), 1e-300));
    n.normalize();
    // Pick the sign consistent with the (small) antisymmetric part, 2 sin(theta) n.
    if (n.dot(axial) < 0) n = -n;
    return theta * n;
  }
  return theta / (2.0 * s) * axial;
}

Matrix3 Jlog3(const Vector3& w) {
  const double theta2 = w.squaredNorm();
  const Matrix3 W = skew(w);
  double c;
  if (theta2 < 1e-6) {
    c = 1.0 / 12.0 + theta2 / 720.0;
  } else {
    const double theta = std::sqrt(theta2);
    c = 1.0 / theta2 - (1.0 + std::cos(theta)) / (2.0 * theta * std::sin(theta));
  }
  return Matrix3::Identity() + 0.5 * W + c * W * W;
}

namespace {
// V(w) such that the translation of exp6((v, w)) is V(w) v (left Jacobian of SO(3)).
Matrix3 leftJacobian3(const Vector3& w) {
  const double theta2 = w.squaredNorm();
  const Matrix3 W = skew(w);
  double b, c;
  if (theta2 < 1e-8) {
    b = 0.5 - theta2 / 24.0;
    c = 1.0 / 6.0 - theta2 / 120.0;
  } else {
    const double theta = std::sqrt(theta2);
    b = (1.0 - std::cos(theta)) / theta2;
    c = (theta - std::sin(theta)) / (theta2 * theta);
  }
  return Matrix3::Identity() + b * W + c * W * W;
}

// Q block of the SE(3) left Jacobian (Barfoot, "State Estimation for Robotics", eq. 7.86).
Matrix3 barfootQ(const Vector3& rho, const Vector3& phi) {
  const double theta2 = phi.squaredNorm();
  const Matrix3 P = skew(phi), Rh = skew(rho);
  double a, b, c;
  if (theta2 < 1e-6) {
    a = 1.0 / 6.0 - theta2 / 120.0;
    b = 1.0 / 24.0 - theta2 / 720.0;
    c = 1.0 / 120.0 - theta2 / 2520.0;
  } else {
    const double theta = std::sqrt(theta2);
    const double st = std::sin(theta), ct = std::cos(theta);
    a = (theta - st) / (theta2 * theta);
    b = (theta2 + 2.0 * ct - 2.0) / (2.0 * theta2 * theta2);
    c = (2.0 * theta - 3.0 * st + theta * ct) / (2.0 * theta2 * theta2 * theta);
  }
  return 0.5 * Rh + a * (P * Rh + Rh * P + P * Rh * P) +
         b * (P * P * Rh + Rh * P * P - 3.0 * P * Rh * P) + c * (P * Rh * P * P + P * P * Rh * P);
}
}  // namespace

SE3 exp6(const Vector6& nu) {
  const Vector3 v = nu.head<3>(), w = nu.tail<3>();
  return SE3(exp3(w), leftJacobian3(w) * v);
}

Vector6 log6(const SE3& M) {
  const Vector3 w = log3(M.R);
  Vector6 nu;
  nu.tail<3>() = w;
  nu.head<3>() = leftJacobian3(w).inverse() * M.t;
  return nu;
}

Matrix6 Jlog6(const SE3& M) {
  // Jlog6 is the inverse of the right Jacobian Jr(xi) = Jl(-xi) of exp6 at xi = log6(M).
  const Vector6 xi = log6(M);
  const Vector3 rho = -xi.head<3>(), phi = -xi.tail<3>();
  const Matrix3 JlInv = Jlog3(xi.tail<3>());  // inverse right Jacobian of SO(3) at phi.
  const Matrix3 Q = barfootQ(rho, phi);
  Matrix6 J;
  J.topLeftCorner<3, 3>() = JlInv;
  J.topRightCorner<3, 3>() = -JlInv * Q * JlInv;
  J.bottomLeftCorner<3, 3>().setZero();
  J.bottomRightCorner<3, 3>() = JlInv;
  return J;
}

Quaternion uniformQuaternion(double u1, double u2, double u3) {
  const double s1 = std::sqrt(1.0 - u1), s2 = std::sqrt(u1);
  const double a = 2.0 * M_PI * u2, b = 2.0 * M_PI * u3;
  // Eigen's constructor order is (w, x, y, z).
  return Quaternion(s2 * std::cos(b), s1 * std::sin(a), s1 * std::cos(a), s2 * std::sin(b));
}

}  // namespace afford
