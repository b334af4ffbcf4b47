// Quasi-static balance: the relative centre-of-mass function against finite differences, the
// three constraints of staticStability at and away from their reference, refusals, and on
// Romeo: projections of moved arms and trunk keep both feet and the centre of mass in place.
#include <gtest/gtest.h>

#include "afford/constraints/balance.hpp"
#include "afford/constraints/solver.hpp"
#include "constraints_support.hpp"

namespace afford {
namespace {

TEST(Balance, RelativeCenterOfMassJacobianMatchesFiniteDifferences) {
  const auto model = test::allJointTypesModel();
  const auto arm = std::make_shared<const MassSelection>(MassSelection::ofPart(*model, 0));
  std::mt19937_64 rng(8);
  for (const char* frame : {"arm/link3", "arm/tool", "box/base_link"}) {
    const RelativeCenterOfMass f("com", arm, AttachedFrame::of(*model, frame),
                                 Vector3(0.1, -0.2, 0.3));
    for (int i = 0; i < 10; ++i) {
      const Vector q = randomConfiguration(*model, rng);
      Data data(*model);
      forwardKinematics(*model, data, q);
      Matrix J;
      f.jacobian(*model, data, q, J);
      const Matrix fd = test::finiteDifferenceJacobian(*model, f, q);
      EXPECT_LT((J - fd).norm(), 1e-7) << frame << "\n" << J << "\n--\n" << fd;
      // The value: the centre of mass in the frame, minus the reference.
      Vector value;
      f.value(*model, data, q, value);
      const SE3 M = data.oMi[f.frame().joint] * f.frame().placement;
      EXPECT_LT((value - (M.actInv(centerOfMass(*model, data, *arm)) - f.reference())).norm(),
                1e-14);
    }
  }
  // On the universe: the centre of mass in the world.
  const RelativeCenterOfMass world("com", arm, AttachedFrame{0, SE3()});
  const Vector q = randomConfiguration(*model, rng);
  Data data(*model);
  forwardKinematics(*model, data, q);
  Matrix J;
  world.jacobian(*model, data, q, J);
  EXPECT_LT((J - test::finiteDifferenceJacobian(*model, world, q)).norm(), 1e-7);
}

TEST(Balance, StaticStabilityHoldsAtItsReferenceOnly) {
  const auto model = test::allJointTypesModel();
  StaticStabilityRequest request;
  request.centerOfMass = std::make_shared<const MassSelection>(MassSelection::ofPart(*model, 0));
  request.leftFoot = AttachedFrame::of(*model, "arm/link2");
  request.rightFoot = AttachedFrame::of(*model, "arm/link4");
  request.comMask = {true, true, false};
  std::mt19937_64 rng(2);
  const Vector reference = randomConfiguration(*model, rng);
  const ConstraintSet set = staticStability(*model, reference, request);
  ASSERT_EQ(set.implicitConstraints.size(), 3u);
  EXPECT_EQ(set.implicitConstraints[0]->name(), "balance/relative-com");
  EXPECT_EQ(set.implicitConstraints[0]->dimension(), 2);  // z left free by the mask
  EXPECT_EQ(set.implicitConstraints[1]->name(), "balance/pose-left-foot");
  EXPECT_EQ(set.implicitConstraints[2]->name(), "balance/pose-right-foot");
  for (const ImplicitPtr& c : set.implicitConstraints) EXPECT_FALSE(c->hasParameter());
  Data data(*model);
  const auto errorAt = [&](const Vector& q) {
    forwardKinematics(*model, data, q);
    double sum = 0.0;
    for (const ImplicitPtr& c : set.implicitConstraints) {
      Vector e;
      c->error(*model, data, q, c->neutralRightHandSide(), e);
      sum += e.squaredNorm();
    }
    return std::sqrt(sum);
  };
  EXPECT_LT(errorAt(reference), 1e-12);
  Vector moved = reference;
  moved[model->joints[model->jointIndex("arm/joint3")].idxQ] += 0.1;
  EXPECT_GT(errorAt(moved), 1e-3);
  // The box is not part of the arm: moving it leaves the balance as it is.
  moved = reference;
  moved[model->joints[model->jointIndex("box/root_joint")].idxQ] += 0.1;
  EXPECT_LT(errorAt(moved), 1e-12);
}

TEST(Balance, RefusesWhatCannotBeBalanced) {
  const auto model = test::allJointTypesModel();
  const Vector q = model->neutralConfiguration();
  StaticStabilityRequest request;
  request.leftFoot = AttachedFrame::of(*model, "arm/link2");
  request.rightFoot = AttachedFrame::of(*model, "arm/link4");
  EXPECT_THROW(staticStability(*model, q, request), std::invalid_argument);  // no selection
  request.centerOfMass = std::make_shared<const MassSelection>(MassSelection::ofPart(*model, 0));
  request.comMask = {false, false, false};
  EXPECT_THROW(staticStability(*model, q, request), std::invalid_argument);
  request.comMask = {true, true, true};
  request.rightFoot = AttachedFrame{0, SE3()};
  EXPECT_THROW(staticStability(*model, q, request), std::invalid_argument);
  EXPECT_THROW(frameByJointOrLink(*model, "arm/no_such_link"), std::invalid_argument);
  EXPECT_EQ(frameByJointOrLink(*model, "arm/joint3").joint, model->jointIndex("arm/joint3"));
}

TEST(Balance, RomeoKeepsItsFeetAndCentreOfMassWhenItsArmsAndTrunkMove) {
  AFFORD_REQUIRE_SHARED_DATA(data);
  const std::shared_ptr<const Model> model = test::romeoModel(data);
  // Standing: knees bent, the pelvis at the height that puts the feet near the ground.
  Vector reference = model->neutralConfiguration();
  const auto set = [&](const std::string& joint, double v, Vector& q) {
    q[model->joints[model->jointIndex("romeo/" + joint)].idxQ] = v;
  };
  for (const char* side : {"L", "R"}) {
    set(std::string(side) + "HipPitch", -0.4, reference);
    set(std::string(side) + "KneePitch", 0.8, reference);
    set(std::string(side) + "AnklePitch", -0.4, reference);
  }
  reference[2] = 0.8;
  StaticStabilityRequest request;
  request.centerOfMass = std::make_shared<const MassSelection>(
      MassSelection::ofSubtrees(*model, {model->jointIndex("romeo/root_joint")}));
  request.leftFoot = frameByJointOrLink(*model, "romeo/LAnkleRoll");
  request.rightFoot = frameByJointOrLink(*model, "romeo/RAnkleRoll");
  const ConstraintSet balance = staticStability(*model, reference, request);
  SolverOptions so;
  so.errorThreshold = 1e-9;
  so.maxIterations = 80;
  const Solver solver(model, balance, so);
  SolverData sd(solver);
  Data kin(*model);
  forwardKinematics(*model, kin, reference);
  const SE3 left0 = kin.oMi[request.leftFoot.joint], right0 = kin.oMi[request.rightFoot.joint];
  const Vector3 com0 = left0.actInv(centerOfMass(*model, kin, *request.centerOfMass));
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> u(-0.3, 0.3);
  int converged = 0;
  for (int i = 0; i < 10; ++i) {
    Vector q = reference;
    for (const char* j : {"TrunkYaw", "LShoulderPitch", "LShoulderYaw", "LElbowRoll",
                          "RShoulderPitch", "RShoulderYaw", "RElbowRoll", "NeckYaw"})
      set(j, q[model->joints[model->jointIndex(std::string("romeo/") + j)].idxQ] + u(rng), q);
    const Vector moved = q;
    const SolverResult r = solver.solve(sd, q);
    if (!r.converged()) continue;
    ++converged;
    forwardKinematics(*model, kin, q);
    EXPECT_LT((kin.oMi[request.leftFoot.joint].t - left0.t).norm(), 1e-8);
    EXPECT_LT((kin.oMi[request.rightFoot.joint].t - right0.t).norm(), 1e-8);
    EXPECT_LT((kin.oMi[request.rightFoot.joint].R - right0.R).norm(), 1e-8);
    const Vector3 com =
        kin.oMi[request.leftFoot.joint].actInv(centerOfMass(*model, kin, *request.centerOfMass));
    EXPECT_LT((com - com0).norm(), 1e-8);
    // The legs moved to compensate the arms: the projection is not the identity on them.
    EXPECT_GT(difference(*model, moved, q).norm(), 1e-4);
  }
  EXPECT_GE(converged, 8);
}

}  // namespace
}  // namespace afford
