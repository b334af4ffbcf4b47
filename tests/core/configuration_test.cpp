#include <gtest/gtest.h>

#include "test_support.hpp"

namespace afford {
namespace {

using test::allJointTypesModel;

TEST(Configuration, SizesDistinguishNqAndNv) {
  const auto model = allJointTypesModel();
  // planar 4/3, revolute 1/1, continuous 2/1, prismatic 1/1, revolute 1/1, mimic 0/0,
  // floating 7/6.
  EXPECT_EQ(model->nq, 4 + 1 + 2 + 1 + 1 + 7);
  EXPECT_EQ(model->nv, 3 + 1 + 1 + 1 + 1 + 6);
}

TEST(Configuration, IntegrateDifferenceIdentity) {
  const auto model = allJointTypesModel();
  std::mt19937_64 rng(11);
  for (int i = 0; i < 100; ++i) {
    const Vector q0 = randomConfiguration(*model, rng);
    const Vector q1 = randomConfiguration(*model, rng);
    const Vector v = difference(*model, q0, q1);
    const Vector q1b = integrate(*model, q0, v);
    // Compare through difference (quaternions are double covers).
    EXPECT_LT(difference(*model, q1, q1b).norm(), 1e-9);
    EXPECT_TRUE(isNormalized(*model, q1b, 1e-12));
    EXPECT_LT(difference(*model, q0, q0).norm(), 1e-12);
  }
}

TEST(Configuration, InterpolationEndpointsAndMidpoint) {
  const auto model = allJointTypesModel();
  std::mt19937_64 rng(12);
  for (int i = 0; i < 50; ++i) {
    const Vector q0 = randomConfiguration(*model, rng);
    const Vector q1 = randomConfiguration(*model, rng);
    EXPECT_LT(difference(*model, q0, interpolate(*model, q0, q1, 0.0)).norm(), 1e-12);
    EXPECT_LT(difference(*model, q1, interpolate(*model, q0, q1, 1.0)).norm(), 1e-9);
    const Vector mid = interpolate(*model, q0, q1, 0.5);
    const double d = distance(*model, q0, q1);
    // On a geodesic the midpoint is half-way in distance.
    EXPECT_NEAR(distance(*model, q0, mid), 0.5 * d, 1e-8 * std::max(1.0, d));
    EXPECT_NEAR(distance(*model, mid, q1), 0.5 * d, 1e-8 * std::max(1.0, d));
  }
}

TEST(Configuration, WeightedDistance) {
  const auto model = allJointTypesModel();
  std::mt19937_64 rng(13);
  const Vector q0 = randomConfiguration(*model, rng);
  const Vector q1 = randomConfiguration(*model, rng);
  Vector w = Vector::Ones(model->nv);
  EXPECT_NEAR(distance(*model, q0, q1, w), distance(*model, q0, q1), 1e-14);
  w *= 2.0;
  EXPECT_NEAR(distance(*model, q0, q1, w), 2.0 * distance(*model, q0, q1), 1e-12);
  EXPECT_THROW(distance(*model, q0, q1, Vector::Ones(3)), std::invalid_argument);
}

TEST(Configuration, NormalizeRestoresUnitQuaternionsAndComplexNumbers) {
  const auto model = allJointTypesModel();
  std::mt19937_64 rng(14);
  Vector q = randomConfiguration(*model, rng);
  q *= 1.7;
  EXPECT_FALSE(isNormalized(*model, q));
  normalize(*model, q);
  EXPECT_TRUE(isNormalized(*model, q, 1e-14));
}

TEST(Configuration, RandomConfigurationsStayWithinBounds) {
  const auto model = allJointTypesModel();
  std::mt19937_64 rng(15);
  for (int i = 0; i < 500; ++i) {
    const Vector q = randomConfiguration(*model, rng);
    EXPECT_TRUE(withinBounds(*model, q));
    EXPECT_TRUE(isNormalized(*model, q, 1e-12));
  }
}

TEST(Configuration, SamplingIsDeterministicForASeed) {
  const auto model = allJointTypesModel();
  std::mt19937_64 a(99), b(99);
  EXPECT_EQ(randomConfiguration(*model, a), randomConfiguration(*model, b));
}

TEST(Configuration, CheckConfigurationNamesTheBadValue) {
  const auto model = allJointTypesModel();
  Vector q = model->neutralConfiguration();
  EXPECT_NO_THROW(checkConfiguration(*model, q));
  const int i = model->joints[model->jointIndex("box/root_joint")].idxQ + 1;
  q[i] = std::numeric_limits<double>::quiet_NaN();
  try {
    checkConfiguration(*model, q);
    FAIL() << "NaN accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("q[" + std::to_string(i) + "]"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("box/root_joint' y"), std::string::npos) << e.what();
  }
  EXPECT_THROW(checkConfiguration(*model, Vector::Zero(3)), std::invalid_argument);
  Vector bad = model->neutralConfiguration();
  bad[model->joints[model->jointIndex("box/root_joint")].idxQ + 6] = 2.0;
  EXPECT_THROW(checkConfiguration(*model, bad), std::invalid_argument);
}

TEST(Configuration, SamplingAnUnboundedFreeFlyerIsRefused) {
  RobotDescription box;
  box.name = "box";
  box.links.push_back(test::boxLink("base_link", Vector3(0.1, 0.1, 0.1)));
  PartOptions o;
  o.kind = PartKind::Object;
  o.rootJoint = JointType::Floating;
  ModelBuilder b;
  b.add("box", box, nullptr, o);
  const auto model = b.build();
  std::mt19937_64 rng(1);
  try {
    randomConfiguration(*model, rng);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("box/root_joint"), std::string::npos);
  }
}

TEST(Configuration, ContinuousJointWrapsAround) {
  const std::vector<JointType> types{JointType::Continuous};
  const auto r = test::serialChain("c", types, {SE3()}, {Vector3::UnitZ()});
  ModelBuilder b;
  b.add("c", r);
  const auto model = b.build();
  Vector q0(2), q1(2);
  q0 << std::cos(3.0), std::sin(3.0);
  q1 << std::cos(-3.0), std::sin(-3.0);
  // The short way round is 2 pi - 6.
  EXPECT_NEAR(difference(*model, q0, q1)[0], 2 * M_PI - 6.0, 1e-12);
  EXPECT_NEAR(jointValue(*model, 1, q1), -3.0, 1e-12);
}

// Values in the cell file's layout round-trip through jointValue and floatingPose.
TEST(Configuration, SetJointConfigurationWritesTheCellLayout) {
  const auto model = allJointTypesModel();
  Vector q = model->neutralConfiguration();
  for (const Joint& j : model->joints) {
    if (j.nq == 0 || j.mimicMaster >= 0) continue;
    if (j.type == JointType::Floating) {
      setJointConfiguration(*model, model->jointIndex(j.name), {0.1, -0.2, 0.3, 0, 0, 2, 0}, q);
      const SE3 M = floatingPose(q, j.idxQ);
      EXPECT_LT((M.t - Vector3(0.1, -0.2, 0.3)).norm(), 1e-15);
      EXPECT_NEAR(Quaternion(M.R).z(), 1.0, 1e-12);  // normalized
      EXPECT_THROW(setJointConfiguration(*model, model->jointIndex(j.name), {0, 0, 0}, q),
                   std::invalid_argument);
    } else if (j.type == JointType::Planar) {
      setJointConfiguration(*model, model->jointIndex(j.name), {0.5, 0.25, 1.0}, q);
      EXPECT_NEAR(q[j.idxQ + 2], std::cos(1.0), 1e-15);
    } else {
      setJointConfiguration(*model, model->jointIndex(j.name), {0.3}, q);
      EXPECT_NEAR(jointValue(*model, model->jointIndex(j.name), q), 0.3, 1e-12) << j.name;
      try {
        setJointConfiguration(*model, model->jointIndex(j.name), {std::nan("")}, q);
        ADD_FAILURE() << j.name;
      } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find(j.name), std::string::npos) << e.what();
      }
    }
  }
  EXPECT_TRUE(isNormalized(*model, q));
}

}  // namespace
}  // namespace afford
