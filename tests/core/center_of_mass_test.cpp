// Centre of mass of a selection of links and its Jacobian: a two-link arm against the values
// derived by hand, every joint type against finite differences, the selections (a part, the
// subtree of a joint) against sums over the links, and Romeo's URDF.
#include <gtest/gtest.h>

#include "afford/model/center_of_mass.hpp"
#include "test_support.hpp"

namespace afford {
namespace {

Matrix3X finiteDifferenceComJacobian(const Model& model, const MassSelection& s, const Vector& q,
                                     double h = 1e-6) {
  Data data(model);
  Matrix3X J(3, model.nv);
  for (int k = 0; k < model.nv; ++k) {
    Vector v = Vector::Zero(model.nv);
    v[k] = h;
    forwardKinematics(model, data, integrate(model, q, v));
    const Vector3 plus = centerOfMass(model, data, s);
    forwardKinematics(model, data, integrate(model, q, -v));
    J.col(k) = (plus - centerOfMass(model, data, s)) / (2 * h);
  }
  return J;
}

TEST(CenterOfMass, TwoLinkArmMatchesHandDerivedValues) {
  // Link k of length l_k about z, its mass m_k at its middle; link0 (the base) has no mass.
  const double l1 = 0.7, l2 = 0.4, m1 = 2.0, m2 = 0.5;
  RobotDescription r = test::serialChain("arm", {JointType::Revolute, JointType::Revolute},
                                         {SE3(), SE3::translation(Vector3(l1, 0, 0))},
                                         {Vector3::UnitZ(), Vector3::UnitZ()});
  r.links[1].mass = m1;
  r.links[1].centerOfMass = Vector3(l1 / 2, 0, 0);
  r.links[2].mass = m2;
  r.links[2].centerOfMass = Vector3(l2 / 2, 0, 0);
  ModelBuilder b;
  b.add("arm", r);
  const auto model = b.build();
  const MassSelection all = MassSelection::ofPart(*model, 0);
  EXPECT_DOUBLE_EQ(all.totalMass(), m1 + m2);
  Data data(*model);
  for (double a : {-2.0, 0.0, 0.9}) {
    for (double c : {-1.1, 0.4, 2.9}) {
      Vector q(2);
      q << a, c;
      forwardKinematics(*model, data, q);
      const double M = m1 + m2;
      const Vector3 expected(
          (m1 * l1 / 2 * std::cos(a) + m2 * (l1 * std::cos(a) + l2 / 2 * std::cos(a + c))) / M,
          (m1 * l1 / 2 * std::sin(a) + m2 * (l1 * std::sin(a) + l2 / 2 * std::sin(a + c))) / M,
          0.0);
      EXPECT_LT((centerOfMass(*model, data, all) - expected).norm(), 1e-14);
      Matrix3X J;
      EXPECT_LT((centerOfMassJacobian(*model, data, all, J) - expected).norm(), 1e-14);
      Eigen::Matrix<double, 3, 2> dJ = Eigen::Matrix<double, 3, 2>::Zero();
      // d/da rotates the whole arm about z: (-y, x); d/dc only the second link's share.
      dJ(0, 0) = -expected.y();
      dJ(1, 0) = expected.x();
      dJ(0, 1) = -m2 * l2 / 2 * std::sin(a + c) / M;
      dJ(1, 1) = m2 * l2 / 2 * std::cos(a + c) / M;
      EXPECT_LT((J - dJ).norm(), 1e-14) << J;
    }
  }
  // The subtree of the second joint: the second link alone, at its middle.
  const MassSelection second = MassSelection::ofSubtrees(*model, {model->jointIndex("arm/joint2")});
  EXPECT_DOUBLE_EQ(second.totalMass(), m2);
  Vector q(2);
  q << 0.3, -0.8;
  forwardKinematics(*model, data, q);
  const Vector3 tip2(l1 * std::cos(0.3) + l2 / 2 * std::cos(-0.5),
                     l1 * std::sin(0.3) + l2 / 2 * std::sin(-0.5), 0.0);
  EXPECT_LT((centerOfMass(*model, data, second) - tip2).norm(), 1e-14);
}

TEST(CenterOfMass, JacobianMatchesFiniteDifferencesForEveryJointType) {
  // A planar root, revolute, continuous, prismatic and mimic joints, and a free-flying box.
  const auto model = test::allJointTypesModel();
  const std::vector<MassSelection> selections = {
      MassSelection::ofPart(*model, 0), MassSelection::ofPart(*model, 1),
      MassSelection::ofSubtrees(*model, {model->jointIndex("arm/joint3")}),
      MassSelection::ofSubtrees(
          *model, {model->jointIndex("arm/joint6"), model->jointIndex("box/root_joint")})};
  Data data(*model);
  std::mt19937_64 rng(5);
  for (int i = 0; i < 20; ++i) {
    const Vector q = randomConfiguration(*model, rng);
    forwardKinematics(*model, data, q);
    for (const MassSelection& s : selections) {
      Matrix3X J;
      const Vector3 c = centerOfMassJacobian(*model, data, s, J);
      EXPECT_LT((c - centerOfMass(*model, data, s)).norm(), 1e-14);
      const Matrix3X fd = finiteDifferenceComJacobian(*model, s, q);
      EXPECT_LT((J - fd).norm(), 1e-7) << s.description() << "\n" << J << "\n--\n" << fd;
    }
  }
}

TEST(CenterOfMass, SelectionsAddTheMassesOfTheirLinks) {
  const auto model = test::allJointTypesModel();
  double armMass = 0.0;
  for (const LinkInertial& in : model->inertials)
    if (model->frames[in.body].part == 0) armMass += in.mass;
  EXPECT_DOUBLE_EQ(MassSelection::ofPart(*model, 0).totalMass(), armMass);
  // The arm's root joint moves every arm link but the base link (merged into the universe).
  const JointIndex root = model->jointIndex("arm/root_joint");
  const MassSelection subtree = MassSelection::ofSubtrees(*model, {root});
  EXPECT_DOUBLE_EQ(subtree.totalMass(), armMass);
  // joint3's subtree: links 3 to 6, whose masses the test model sets to 0.5 + 0.25 k.
  EXPECT_DOUBLE_EQ(MassSelection::ofSubtrees(*model, {model->jointIndex("arm/joint3")}).totalMass(),
                   (0.5 + 0.75) + (0.5 + 1.0) + (0.5 + 1.25) + (0.5 + 1.5));
}

TEST(CenterOfMass, APartWithoutMassIsRefusedWithWhatToAdd) {
  RobotDescription r = test::serialChain("arm", {JointType::Revolute}, {SE3()}, {Vector3::UnitZ()});
  ModelBuilder b;
  b.add("arm", r);
  const auto model = b.build();
  try {
    MassSelection::ofPart(*model, 0);
    FAIL() << "a part without mass was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'arm'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("<inertial>"), std::string::npos) << e.what();
  }
  EXPECT_THROW(MassSelection::ofSubtrees(*model, {}), std::invalid_argument);
  EXPECT_THROW(MassSelection::ofSubtrees(*model, {0}), std::invalid_argument);
}

TEST(CenterOfMass, RomeoFromItsUrdf) {
  AFFORD_REQUIRE_SHARED_DATA(data);
  RobotDescription romeo;
  const auto model = test::romeoModel(data, &romeo);
  double urdfMass = 0.0;
  for (const LinkDescription& l : romeo.links) urdfMass += l.mass;
  const MassSelection all = MassSelection::ofPart(*model, 0);
  EXPECT_NEAR(all.totalMass(), urdfMass, 1e-12);
  EXPECT_GT(all.totalMass(), 30.0);  // a 1.4 m humanoid
  const MassSelection root =
      MassSelection::ofSubtrees(*model, {model->jointIndex("romeo/root_joint")});
  EXPECT_NEAR(root.totalMass(), urdfMass, 1e-12);
  Data d(*model);
  std::mt19937_64 rng(3);
  for (int i = 0; i < 5; ++i) {
    const Vector q = randomConfiguration(*model, rng);
    forwardKinematics(*model, d, q);
    Matrix3X J;
    centerOfMassJacobian(*model, d, all, J);
    EXPECT_LT((J - finiteDifferenceComJacobian(*model, all, q)).norm(), 1e-7);
  }
}

}  // namespace
}  // namespace afford
