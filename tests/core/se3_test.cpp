#include <gtest/gtest.h>

#include <random>

#include "afford/math/se3.hpp"

namespace afford {
namespace {

Vector3 randomVector(std::mt19937_64& rng, double scale) {
  std::uniform_real_distribution<double> u(-scale, scale);
  return Vector3(u(rng), u(rng), u(rng));
}

TEST(SE3, ExpLog3RoundTripIncludingNearZeroAndNearPi) {
  std::mt19937_64 rng(1);
  for (int i = 0; i < 200; ++i) {
    Vector3 w = randomVector(rng, 1.0);
    double angle = (i % 4 == 0) ? 1e-9 : (i % 4 == 1) ? M_PI - 1e-7 : 3.0 * (i % 7) / 7.0;
    w = w.normalized() * angle;
    const Matrix3 R = exp3(w);
    EXPECT_NEAR((R.transpose() * R - Matrix3::Identity()).norm(), 0.0, 1e-12);
    EXPECT_NEAR(R.determinant(), 1.0, 1e-12);
    EXPECT_LT((exp3(log3(R)) - R).norm(), 1e-9) << "angle " << angle;
    if (angle < M_PI - 1e-3) {
      EXPECT_LT((log3(R) - w).norm(), 1e-9);
    }
  }
}

TEST(SE3, Exp3MatchesAngleAxis) {
  const Vector3 axis = Vector3(1, 2, 3).normalized();
  const Matrix3 expected = Eigen::AngleAxisd(0.7, axis).toRotationMatrix();
  EXPECT_LT((exp3(0.7 * axis) - expected).norm(), 1e-14);
}

TEST(SE3, Jlog3MatchesFiniteDifferences) {
  std::mt19937_64 rng(2);
  for (int i = 0; i < 50; ++i) {
    const Matrix3 R = exp3(randomVector(rng, 1.5));
    const Vector3 w = log3(R);
    Matrix3 fd;
    const double h = 1e-6;
    for (int k = 0; k < 3; ++k) {
      const Vector3 e = Vector3::Unit(k) * h;
      fd.col(k) = (log3(R * exp3(e)) - log3(R * exp3(-e))) / (2 * h);
    }
    EXPECT_LT((Jlog3(w) - fd).norm(), 1e-6);
  }
}

TEST(SE3, ExpLog6RoundTripAndJlog6MatchesFiniteDifferences) {
  std::mt19937_64 rng(3);
  for (int i = 0; i < 50; ++i) {
    Vector6 nu;
    nu.head<3>() = randomVector(rng, 2.0);
    nu.tail<3>() = randomVector(rng, i % 5 == 0 ? 1e-8 : 1.5);
    const SE3 M = exp6(nu);
    EXPECT_LT((log6(M) - nu).norm(), 1e-9);
    Matrix6 fd;
    const double h = 1e-6;
    for (int k = 0; k < 6; ++k) {
      const Vector6 e = Vector6::Unit(k) * h;
      fd.col(k) = (log6(M * exp6(e)) - log6(M * exp6(-e))) / (2 * h);
    }
    EXPECT_LT((Jlog6(M) - fd).norm(), 1e-5) << "sample " << i;
  }
}

TEST(SE3, CompositionInverseAndAdjoint) {
  std::mt19937_64 rng(4);
  Vector6 a, b;
  a << randomVector(rng, 1), randomVector(rng, 1);
  b << randomVector(rng, 1), randomVector(rng, 1);
  const SE3 A = exp6(a), B = exp6(b);
  EXPECT_TRUE((A * A.inverse()).isApprox(SE3::Identity(), 1e-12));
  const Vector3 p(0.3, -0.2, 0.9);
  EXPECT_LT(((A * B).act(p) - A.act(B.act(p))).norm(), 1e-12);
  EXPECT_LT((A.actInv(A.act(p)) - p).norm(), 1e-12);
  // Ad(A) maps a body twist to the parent frame: A exp(xi) A^-1 == exp(Ad(A) xi).
  const SE3 lhs = A * exp6(b) * A.inverse();
  const SE3 rhs = exp6(A.adjoint() * b);
  EXPECT_TRUE(lhs.isApprox(rhs, 1e-10));
}

TEST(SE3, RpyFollowsUrdfConvention) {
  const SE3 M = SE3::fromRpy(Vector3(1, 2, 3), Vector3(0.1, 0.2, 0.3));
  const Matrix3 expected =
      (Eigen::AngleAxisd(0.3, Vector3::UnitZ()) * Eigen::AngleAxisd(0.2, Vector3::UnitY()) *
       Eigen::AngleAxisd(0.1, Vector3::UnitX()))
          .toRotationMatrix();
  EXPECT_LT((M.R - expected).norm(), 1e-15);
  EXPECT_EQ(M.t, Vector3(1, 2, 3));
}

TEST(SE3, UniformQuaternionIsUnitAndUnbiased) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Matrix3 mean = Matrix3::Zero();
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    const Quaternion q = uniformQuaternion(u(rng), u(rng), u(rng));
    EXPECT_NEAR(q.norm(), 1.0, 1e-12);
    mean += q.toRotationMatrix();
  }
  mean /= n;
  // Haar measure on SO(3): E[R] = 0; each entry has variance 1/3, so the mean of n samples
  // has standard deviation 1/sqrt(3n) ~ 0.004.
  EXPECT_LT(mean.cwiseAbs().maxCoeff(), 0.03);
}

}  // namespace
}  // namespace afford
