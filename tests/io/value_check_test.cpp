// The value checks every reader of a cell shares (afford/io/value_check.hpp): each accepts the
// boundary of its valid range and refuses just past it, naming the value.
#include "afford/io/value_check.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace afford::io {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
const double kNaN = std::nan("");

TEST(ValueCheck, FiniteNumbers) {
  for (double v : {0.0, -1e308, 1e308, 5e-324}) EXPECT_FALSE(finiteProblem(v)) << v;
  EXPECT_EQ(*finiteProblem(kNaN), "is nan, not a finite number");
  EXPECT_EQ(*finiteProblem(-kInf), "is -inf, not a finite number");
}

TEST(ValueCheck, Clearances) {
  EXPECT_FALSE(clearanceProblem(0.0));
  EXPECT_FALSE(clearanceProblem(0.07));
  EXPECT_EQ(*clearanceProblem(-1.0), "the clearance -1 is negative; give metres >= 0");
  EXPECT_EQ(*clearanceProblem(-5e-324), "the clearance -5e-324 is negative; give metres >= 0");
  EXPECT_EQ(*clearanceProblem(kNaN), "the clearance nan is not a finite number");
}

TEST(ValueCheck, Weights) {
  EXPECT_FALSE(weightProblem(0.0));
  EXPECT_FALSE(weightProblem(3.5));
  EXPECT_EQ(*weightProblem(-2.0), "the weight -2 is negative; give a weight >= 0");
  EXPECT_EQ(*weightProblem(kInf), "the weight inf is not a finite number");
}

TEST(ValueCheck, DirectionsAreNeitherZeroNorInfinite) {
  EXPECT_FALSE(directionProblem(Vector3(0, 0, 1), "d"));
  EXPECT_FALSE(directionProblem(Vector3(1e-11, 0, 0), "d"));
  // Components near the largest double: the norm is computed without overflowing.
  EXPECT_FALSE(directionProblem(Vector3(1e308, 1e308, 1e308), "d"));
  EXPECT_EQ(*directionProblem(Vector3::Zero(), "the approach"),
            "the approach is zero; give a direction");
  EXPECT_TRUE(directionProblem(Vector3(1e-13, 0, 0), "d"));
  EXPECT_EQ(*directionProblem(Vector3(kNaN, 0, 1), "d"),
            "d has a component that is not a finite number");
}

TEST(ValueCheck, PolygonsIndexTheirPoints) {
  EXPECT_FALSE(polygonProblem({0, 1, 2}, 3));
  EXPECT_EQ(*polygonProblem({0, 1}, 3), "a polygon needs at least 3 point indices, got 2");
  EXPECT_EQ(*polygonProblem({0, 1, 3}, 3),
            "point index 3 is out of range (the contact has 3 points, indices 0..2)");
  EXPECT_EQ(*polygonProblem({0, -1, 2}, 3),
            "point index -1 is out of range (the contact has 3 points, indices 0..2)");
  EXPECT_EQ(*polygonProblem({0, 1, 2}, 0),
            "point index 0 is out of range (the contact has 0 points)");
}

TEST(ValueCheck, BoundsMayMeetButNotCross) {
  EXPECT_FALSE(boundsProblem(Vector3(-1, -1, 0), Vector3(1, 1, 0)));
  EXPECT_EQ(*boundsProblem(Vector3(0, 2, 0), Vector3(1, 1.5, 0)),
            "lower y = 2 is above upper y = 1.5; swap them");
  EXPECT_EQ(*boundsProblem(Vector3(0, 0, kNaN), Vector3(1, 1, 1)),
            "the bound on z is not a number");
}

TEST(ValueCheck, RotationsAndPoses) {
  const SE3 turned = SE3::fromRpy(Vector3(1, 2, 3), Vector3(0.3, -1.2, 2.9));
  EXPECT_FALSE(rotationProblem(turned.R));
  EXPECT_FALSE(poseProblem(turned));
  // Just within and just beyond the tolerance of |RᵀR − I|: a scale s gives (s² − 1)·√3.
  const double within = std::sqrt(1.0 + 0.9 * kRotationMatrixTolerance / std::sqrt(3.0));
  const double beyond = std::sqrt(1.0 + 1.1 * kRotationMatrixTolerance / std::sqrt(3.0));
  EXPECT_FALSE(rotationProblem(within * turned.R));
  EXPECT_TRUE(rotationProblem(beyond * turned.R));
  Matrix3 mirror = Matrix3::Identity();
  mirror(2, 2) = -1.0;
  ASSERT_TRUE(rotationProblem(mirror));
  EXPECT_NE(rotationProblem(mirror)->find("det -1"), std::string::npos) << *rotationProblem(mirror);
  SE3 far = turned;
  far.t.x() = kInf;
  EXPECT_EQ(*poseProblem(far), "has a translation component that is inf, not a finite number");
  far = turned;
  far.R(1, 2) = kNaN;
  EXPECT_EQ(*poseProblem(far), "has a rotation entry that is nan, not a finite number");
}

TEST(ValueCheck, QuaternionsNearUnitNorm) {
  EXPECT_FALSE(quaternionProblem(1, 0, 0, 0));
  EXPECT_FALSE(quaternionProblem(1 + 0.9 * kQuaternionNormTolerance, 0, 0, 0));
  EXPECT_TRUE(quaternionProblem(1 + 1.1 * kQuaternionNormTolerance, 0, 0, 0));
  // 5e307 in every component: the norm is 1e308, whose square overflows unless scaled.
  ASSERT_TRUE(quaternionProblem(5e307, 5e307, 5e307, 5e307));
  EXPECT_NE(quaternionProblem(5e307, 5e307, 5e307, 5e307)->find("has norm 1e+308"),
            std::string::npos)
      << *quaternionProblem(5e307, 5e307, 5e307, 5e307);
}

TEST(ValueCheck, NamesAreUtf8WithoutControlCharacters) {
  EXPECT_FALSE(nameProblem("arm/joint_1"));
  EXPECT_FALSE(nameProblem("gr\xc3\xbc\xc3\x9f"));  // "grüß"
  EXPECT_EQ(*nameProblem("a\xff"), "a byte that is not UTF-8 at byte 1");
  EXPECT_EQ(*nameProblem("a\tb"), "a control character at byte 1");
  EXPECT_EQ(*nameProblem("\xc0\xaf"), "a byte that is not UTF-8 at byte 0");  // overlong '/'
  EXPECT_EQ(printableName("a\xff\\"), "a\\xff\\x5c");
}

}  // namespace
}  // namespace afford::io
