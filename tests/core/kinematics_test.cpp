#include <gtest/gtest.h>

#include <thread>

#include "test_support.hpp"

namespace afford {
namespace {

std::shared_ptr<const Model> planar2R(double l1, double l2) {
  const auto r = test::serialChain("arm", {JointType::Revolute, JointType::Revolute},
                                   {SE3(), SE3::translation(Vector3(l1, 0, 0))},
                                   {Vector3::UnitZ(), Vector3::UnitZ()});
  ModelBuilder b;
  b.add("arm", r);
  b.addOperationalFrame("arm/tip", "arm/link2", SE3::translation(Vector3(l2, 0, 0)));
  return b.build();
}

TEST(Kinematics, Planar2RMatchesHandDerivedForwardKinematics) {
  const double l1 = 0.7, l2 = 0.4;
  const auto model = planar2R(l1, l2);
  Data data(*model);
  const FrameIndex tip = model->frameIndex("arm/tip");
  for (double a : {-2.0, -0.3, 0.0, 0.9, 2.5}) {
    for (double b : {-1.1, 0.0, 0.4, 2.9}) {
      Vector q(2);
      q << a, b;
      framesForwardKinematics(*model, data, q);
      const SE3& M = data.oMf[tip];
      EXPECT_NEAR(M.t.x(), l1 * std::cos(a) + l2 * std::cos(a + b), 1e-14);
      EXPECT_NEAR(M.t.y(), l1 * std::sin(a) + l2 * std::sin(a + b), 1e-14);
      EXPECT_NEAR(M.t.z(), 0.0, 1e-14);
      EXPECT_NEAR(std::atan2(M.R(1, 0), M.R(0, 0)), std::remainder(a + b, 2 * M_PI), 1e-12);

      Matrix6X J;
      computeFrameJacobian(*model, data, tip, ReferenceFrame::LocalWorldAligned, J);
      Eigen::Matrix<double, 6, 2> expected = Eigen::Matrix<double, 6, 2>::Zero();
      expected(0, 0) = -l1 * std::sin(a) - l2 * std::sin(a + b);
      expected(0, 1) = -l2 * std::sin(a + b);
      expected(1, 0) = l1 * std::cos(a) + l2 * std::cos(a + b);
      expected(1, 1) = l2 * std::cos(a + b);
      expected(5, 0) = expected(5, 1) = 1.0;
      EXPECT_LT((J - expected).norm(), 1e-13);
    }
  }
}

TEST(Kinematics, FrameJacobiansMatchFiniteDifferencesForEveryJointType) {
  const auto model = test::allJointTypesModel();
  Data data(*model);
  std::mt19937_64 rng(21);
  for (int i = 0; i < 30; ++i) {
    const Vector q = randomConfiguration(*model, rng);
    forwardKinematics(*model, data, q);
    for (FrameIndex f = 0; f < static_cast<FrameIndex>(model->frames.size()); ++f) {
      Matrix6X J;
      computeFrameJacobian(*model, data, f, ReferenceFrame::Local, J);
      const Matrix6X fd = test::finiteDifferenceLocalJacobian(*model, f, q);
      EXPECT_LT((J - fd).norm(), 1e-6) << "frame " << model->frames[f].name << "\n"
                                       << J << "\n--\n"
                                       << fd;
    }
  }
}

TEST(Kinematics, ReferenceFramesAreConsistent) {
  const auto model = test::allJointTypesModel();
  Data data(*model);
  std::mt19937_64 rng(22);
  const FrameIndex f = model->frameIndex("arm/tool");
  for (int i = 0; i < 10; ++i) {
    const Vector q = randomConfiguration(*model, rng);
    framesForwardKinematics(*model, data, q);
    Matrix6X Jw, Jlwa, Jl;
    computeFrameJacobian(*model, data, f, ReferenceFrame::World, Jw);
    computeFrameJacobian(*model, data, f, ReferenceFrame::LocalWorldAligned, Jlwa);
    computeFrameJacobian(*model, data, f, ReferenceFrame::Local, Jl);
    const SE3& M = data.oMf[f];
    // World twist = Ad(M) local twist.
    EXPECT_LT((Jw - M.adjoint() * Jl).norm(), 1e-12);
    EXPECT_LT((Jlwa.bottomRows<3>() - M.R * Jl.bottomRows<3>()).norm(), 1e-12);
    EXPECT_LT((Jlwa.topRows<3>() - M.R * Jl.topRows<3>()).norm(), 1e-12);
  }
}

TEST(Kinematics, MimicJointFollowsItsMaster) {
  const auto model = test::allJointTypesModel();
  const JointIndex mimic = model->jointIndex("arm/joint6");
  const JointIndex master = model->jointIndex("arm/joint4");
  EXPECT_EQ(model->joints[mimic].nq, 0);
  EXPECT_EQ(model->joints[mimic].mimicMaster, master);
  std::mt19937_64 rng(23);
  const Vector q = randomConfiguration(*model, rng);
  EXPECT_NEAR(jointValue(*model, mimic, q), -0.7 * q[model->joints[master].idxQ] + 0.1, 1e-15);
}

TEST(Kinematics, FixedJointsAreMergedIntoFrames) {
  const auto model = test::allJointTypesModel();
  // joint5 is fixed: link5 is a frame on joint4, not a joint of the tree.
  EXPECT_FALSE(model->findJoint("arm/joint5").has_value());
  const FrameIndex link5 = model->frameIndex("arm/link5");
  EXPECT_EQ(model->frames[link5].parentJoint, model->jointIndex("arm/joint4"));
}

TEST(Kinematics, ConcurrentQueriesOnOneModelAgree) {
  const auto model = test::allJointTypesModel();
  std::mt19937_64 rng(24);
  std::vector<Vector> qs;
  for (int i = 0; i < 200; ++i) qs.push_back(randomConfiguration(*model, rng));
  const FrameIndex f = model->frameIndex("arm/tool");
  auto run = [&](std::vector<Vector3>& out) {
    Data data(*model);
    for (const Vector& q : qs) {
      forwardKinematics(*model, data, q);
      out.push_back(framePlacement(*model, data, f).t);
    }
  };
  std::vector<Vector3> a, b;
  std::thread t1(run, std::ref(a)), t2(run, std::ref(b));
  t1.join();
  t2.join();
  ASSERT_EQ(a.size(), qs.size());
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i], b[i]);
}

TEST(Builder, RejectsStructuralErrorsWithTheSourceName) {
  auto r = test::serialChain("arm", {JointType::Revolute}, {SE3()}, {Vector3::UnitZ()});
  r.sourcePath = "/tmp/arm.urdf";
  auto expectError = [](const RobotDescription& d, const std::string& needle) {
    ModelBuilder b;
    try {
      b.add("arm", d);
      FAIL() << "accepted; expected an error containing " << needle;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("/tmp/arm.urdf"), std::string::npos) << e.what();
    }
  };
  auto dupLink = r;
  dupLink.links.push_back(dupLink.links[0]);
  expectError(dupLink, "link 'link0' is defined twice");
  auto badParent = r;
  badParent.joints[0].parentLink = "nowhere";
  expectError(badParent, "unknown parent link 'nowhere'");
  auto nanOrigin = r;
  nanOrigin.joints[0].origin.t.x() = std::numeric_limits<double>::quiet_NaN();
  expectError(nanOrigin, "origin of joint 'joint1'");
  auto badMimic = r;
  badMimic.joints[0].mimic = MimicDescription{"ghost", 1.0, 0.0};
  expectError(badMimic, "mimics unknown joint 'ghost'");
  auto swapped = r;
  swapped.joints[0].limits.lower = {1.0};
  swapped.joints[0].limits.upper = {-1.0};
  expectError(swapped, "lower limit");

  ModelBuilder b;
  b.add("arm", r);
  EXPECT_THROW(b.add("arm", r), std::invalid_argument);
}

TEST(Builder, NamesArePrefixedAndPartsRecorded) {
  const auto model = test::allJointTypesModel();
  ASSERT_EQ(model->parts.size(), 2u);
  EXPECT_EQ(model->parts[1].kind, PartKind::Object);
  EXPECT_TRUE(model->findFrame("box/base_link").has_value());
  EXPECT_TRUE(model->findJoint("arm/root_joint").has_value());
  EXPECT_EQ(model->collisionGeometries.size(), 8u);
}

}  // namespace
}  // namespace afford

namespace afford {
namespace {

TEST(Builder, EnvironmentJointsAreFrozenAtTheirNeutralValueWithAWarning) {
  // A cabinet whose drawer slides along x in [0.1, 0.4]: frozen at the bound nearest to 0.
  auto cabinet = test::serialChain("cabinet", {JointType::Prismatic},
                                   {SE3::translation(Vector3(0, 0, 0.5))}, {Vector3::UnitX()});
  cabinet.joints[0].limits.lower = {0.1};
  cabinet.joints[0].limits.upper = {0.4};
  PartOptions env;
  env.kind = PartKind::Environment;
  env.basePose = SE3::translation(Vector3(1, 0, 0));
  ModelBuilder b;
  b.add("cabinet", cabinet, nullptr, env);
  const auto model = b.build();
  EXPECT_EQ(model->nq, 0);
  EXPECT_FALSE(model->findJoint("cabinet/joint1").has_value());
  Data data(*model);
  framesForwardKinematics(*model, data, Vector());
  const SE3& drawer = data.oMf[model->frameIndex("cabinet/link1")];
  EXPECT_LT((drawer.t - Vector3(1.1, 0, 0.5)).norm(), 1e-15);
  ASSERT_EQ(model->warnings.size(), 1u);
  EXPECT_NE(model->warnings[0].find("joint1"), std::string::npos) << model->warnings[0];
  EXPECT_NE(model->warnings[0].find("frozen"), std::string::npos) << model->warnings[0];
}

}  // namespace
}  // namespace afford
