#include <gtest/gtest.h>

#include "constraints_support.hpp"

namespace afford {
namespace {

using test::ur5BoxTableModel;

SE3 boxPose(const Vector& q) {
  return SE3(Quaternion(q[12], q[9], q[10], q[11]), Vector3(q[6], q[7], q[8]));
}

// Pose of the handle relative to the gripper, as the grasp function sees it.
double graspResidual(const Model& model, const Vector& q) {
  Data data(model);
  framesForwardKinematics(model, data, q);
  const SE3 oMg = data.oMf[model.frameIndex("ur5/gripper")];
  const SE3 oMh = data.oMf[model.frameIndex("box/handle")];
  return log6(oMh.inverse() * oMg).norm();
}

TEST(Solver, ExplicitGraspIsExactAndRemovesTheObjectFromNewton) {
  const auto model = ur5BoxTableModel();
  const ConstraintSet set = grasp(*model, "ur5/gripper", "box/handle");
  ASSERT_EQ(set.explicitConstraints.size(), 1u);
  ASSERT_TRUE(set.implicitConstraints.empty());
  const Solver solver(model, set);
  EXPECT_EQ(solver.reducedSize(), 6);  // only the UR5 joints are left to Newton
  EXPECT_EQ(solver.dimension(), 0);
  SolverData data(solver);
  std::mt19937_64 rng(10);
  for (int i = 0; i < 50; ++i) {
    Vector q = randomConfiguration(*model, rng);
    const Vector robot = q.head<6>();
    const SolverResult r = solver.solve(data, q);
    ASSERT_TRUE(r.converged()) << toString(r.status);
    EXPECT_EQ(r.iterations, 0);
    EXPECT_EQ(q.head<6>(), robot);  // the robot does not move
    EXPECT_LT(graspResidual(*model, q), 1e-12);
    EXPECT_LT(solver.errorNorm(data, q), 1e-12);
  }
}

TEST(Solver, ImplicitGraspConvergesAndAgreesWithTheExplicitFormulation) {
  const auto model = ur5BoxTableModel();
  const Solver implicitSolver(model, grasp(*model, "ur5/gripper", "box/handle", true));
  const Solver explicitSolver(model, grasp(*model, "ur5/gripper", "box/handle"));
  ASSERT_EQ(implicitSolver.dimension(), 6);
  ASSERT_EQ(implicitSolver.reducedSize(), 12);
  SolverData di(implicitSolver), de(explicitSolver);
  std::mt19937_64 rng(11);
  int converged = 0;
  for (int i = 0; i < 100; ++i) {
    const Vector q0 = randomConfiguration(*model, rng);
    Vector qi = q0, qe = q0;
    const SolverResult ri = implicitSolver.solve(di, qi);
    ASSERT_TRUE(explicitSolver.solve(de, qe).converged());
    // The explicit solution satisfies the implicit constraint exactly.
    EXPECT_LT(implicitSolver.errorNorm(di, qe), 1e-12);
    if (!ri.converged()) continue;
    ++converged;
    EXPECT_LT(ri.error, 1e-10);
    EXPECT_LT(graspResidual(*model, qi), 1e-9);
    // The implicit solution satisfies the explicit constraint, and is a fixed point of the
    // explicit substitution: both formulations define the same set.
    EXPECT_LT(explicitSolver.errorNorm(de, qi), 1e-9);
    Vector qs = qi;
    explicitSolver.substituteExplicit(de, qs);
    EXPECT_LT(difference(*model, qi, qs).norm(), 1e-9);
  }
  EXPECT_GE(converged, 95);
}

TEST(Solver, ACoarseThresholdDecidesConvergenceButTheResultIsPolished) {
  // HPP's problems give 1e-3: the solve is accepted there, then a few more Newton steps (kept
  // only when they lower the error) leave the grasp precise; from the same start, the result
  // is the one the fine threshold reaches.
  const auto model = ur5BoxTableModel();
  SolverOptions coarse;
  coarse.errorThreshold = 1e-3;
  const ConstraintSet set = grasp(*model, "ur5/gripper", "box/handle", true);
  const Solver coarseSolver(model, set, coarse), fineSolver(model, set);
  SolverData dc(coarseSolver), df(fineSolver);
  std::mt19937_64 rng(13);
  int converged = 0;
  for (int i = 0; i < 40; ++i) {
    Vector qc = randomConfiguration(*model, rng), qf = qc;
    const SolverResult rc = coarseSolver.solve(dc, qc);
    const SolverResult rf = fineSolver.solve(df, qf);
    ASSERT_EQ(rc.converged(), rf.converged()) << "start " << i;
    if (!rc.converged()) continue;
    ++converged;
    EXPECT_LT(rc.error, 1e-10);
    EXPECT_LT(graspResidual(*model, qc), 1e-9);
    EXPECT_LT(difference(*model, qc, qf).norm(), 1e-8);
    EXPECT_LE(rc.iterations, rf.iterations);
  }
  EXPECT_GE(converged, 35);
}

TEST(Solver, SmallestSingularValueMatchesAnSvdAndNeverExceedsIt) {
  const auto model = ur5BoxTableModel();
  // 6 rows on 12 free variables (implicit grasp) and a placement (fewer rows than variables).
  for (const ConstraintSet& set : {grasp(*model, "ur5/gripper", "box/handle", true),
                                   grasp(*model, "ur5/gripper", "box/handle")}) {
    const Solver solver(model, set);
    SolverData data(solver);
    std::mt19937_64 rng(14);
    for (int i = 0; i < 30; ++i) {
      const Vector q = randomConfiguration(*model, rng);
      const double sigma = solver.smallestSingularValue(data, q);
      if (solver.dimension() == 0) {
        EXPECT_TRUE(std::isinf(sigma));
        continue;
      }
      Vector e;
      Matrix J;
      solver.reducedJacobian(data, q, e, J);
      const Eigen::JacobiSVD<Matrix> svd(J);
      const double reference = svd.singularValues().minCoeff();
      EXPECT_LE(sigma, reference + 1e-14);
      EXPECT_NEAR(sigma, reference, 1e-9 * svd.singularValues().maxCoeff());
    }
  }
}

TEST(Solver, LineSearchesConvergeOnTheImplicitGrasp) {
  const auto model = ur5BoxTableModel();
  for (LineSearch ls : {LineSearch::Constant, LineSearch::Backtracking, LineSearch::Adaptive}) {
    SolverOptions o;
    o.lineSearch = ls;
    o.maxIterations = 200;
    const Solver solver(model, grasp(*model, "ur5/gripper", "box/handle", true), o);
    SolverData data(solver);
    std::mt19937_64 rng(12);
    int ok = 0;
    for (int i = 0; i < 30; ++i) {
      Vector q = randomConfiguration(*model, rng);
      if (solver.solve(data, q).converged()) ++ok;
    }
    EXPECT_GE(ok, 27) << static_cast<int>(ls);
  }
}

TEST(Solver, LeafSelectionKeepsTheObjectAtItsPlaceOnTheSurface) {
  const auto model = ur5BoxTableModel();
  Vector q0 = test::ur5Home(*model);
  q0.segment<3>(6) << 0.5, 0.1, 0.04;
  const Quaternion r(Eigen::AngleAxisd(0.3, Vector3::UnitZ()));
  q0.segment<4>(9) << r.x(), r.y(), r.z(), r.w();
  const ConstraintSet place = placement(*model, "box/bottom", {"table/top"}, 0.01);
  const ConstraintSet param = placementComplement(*model, "box/bottom", {"table/top"});
  Solver inLeaf(model, ConstraintSet::merged(place, param));
  inLeaf.setRightHandSideFromConfiguration(q0);
  const Solver anyLeaf(model, place);
  SolverData d1(inLeaf), d2(anyLeaf);
  std::mt19937_64 rng(13);
  std::normal_distribution<double> n(0.0, 0.05);
  double maxSpread = 0.0;
  for (int i = 0; i < 50; ++i) {
    // Random robot configuration, box perturbed around its place.
    Vector q = randomConfiguration(*model, rng);
    Vector6 nu;
    for (int k = 0; k < 6; ++k) nu[k] = n(rng);
    Vector v = Vector::Zero(model->nv);
    v.segment<6>(6) = nu;
    q.segment<7>(6) = q0.segment<7>(6);
    q = integrate(*model, q, v);
    Vector qa = q, qb = q;
    const SolverResult ra = inLeaf.solve(d1, qa);
    ASSERT_TRUE(ra.converged()) << toString(ra.status) << " error " << ra.error;
    EXPECT_TRUE(boxPose(qa).isApprox(boxPose(q0), 1e-9))
        << boxPose(qa).t.transpose() << " vs " << boxPose(q0).t.transpose();
    EXPECT_EQ(qa.head<6>(), q.head<6>());  // nothing constrains the robot
    ASSERT_TRUE(anyLeaf.solve(d2, qb).converged());
    maxSpread = std::max(maxSpread, (boxPose(qb).t - boxPose(q0).t).norm());
    EXPECT_NEAR(boxPose(qb).t.z(), 0.04, 1e-9);  // on the table, but anywhere
  }
  EXPECT_GT(maxSpread, 0.01);  // without the complement the leaf is not selected
}

TEST(Solver, PlacementInequalityPullsTheObjectInsideTheSupport) {
  const auto model = ur5BoxTableModel();
  const Solver solver(model, placement(*model, "box/bottom", {"table/top"}, 0.02));
  SolverData data(solver);
  Vector q = test::ur5Home(*model);
  q.segment<3>(6) << 1.1, 0.0, 0.2;  // beyond the table's edge at x = 1, above it
  const SolverResult r = solver.solve(data, q);
  ASSERT_TRUE(r.converged()) << toString(r.status);
  EXPECT_LE(q[6], 1.0 - 0.02 + 1e-9);
  EXPECT_NEAR(q[8], 0.04, 1e-9);
}

TEST(Solver, GraspComplementSelectsTheGraspParameter) {
  // A handle free about its z-axis: the complement fixes the angle about z.
  ModelBuilder b;
  const SemanticDescription ur5s = test::ur5Semantics();
  SemanticDescription boxs = test::boxSemantics();
  boxs.handles[0].mask = {true, true, true, true, true, false};
  PartOptions box;
  box.kind = PartKind::Object;
  box.rootJoint = JointType::Floating;
  box.rootLower = Vector3::Constant(-1.5);
  box.rootUpper = Vector3::Constant(1.5);
  b.add("ur5", test::ur5Description(), &ur5s);
  b.add("box", test::boxDescription(), &boxs, box);
  const auto model = b.build();
  const ConstraintSet g = grasp(*model, "ur5/gripper", "box/handle");
  ASSERT_EQ(g.implicitConstraints.size(), 1u);  // not a full mask: implicit
  const Solver free(model, g);
  SolverData df(free);
  std::mt19937_64 rng(14);
  Vector q0 = randomConfiguration(*model, rng);
  ASSERT_TRUE(free.solve(df, q0).converged());
  Solver fixed(model,
               ConstraintSet::merged(g, graspComplement(*model, "ur5/gripper", "box/handle")));
  fixed.setRightHandSideFromConfiguration(q0);
  SolverData dx(fixed);
  Data kin(*model);
  auto handleMgripper = [&](const Vector& q) {
    framesForwardKinematics(*model, kin, q);
    return kin.oMf[model->frameIndex("box/handle")].inverse() *
           kin.oMf[model->frameIndex("ur5/gripper")];
  };
  const SE3 ref = handleMgripper(q0);
  EXPECT_GT(std::abs(log3(ref.R)[2]), 1e-3);  // a non-trivial grasp angle
  int ok = 0;
  for (int i = 0; i < 30; ++i) {
    Vector q = randomConfiguration(*model, rng);
    if (!fixed.solve(dx, q).converged()) continue;
    ++ok;
    EXPECT_TRUE(handleMgripper(q).isApprox(ref, 1e-8));
  }
  EXPECT_GE(ok, 25);
}

TEST(Solver, LockedJointsOnEveryGroupTakeTheirRightHandSide) {
  const auto model = test::allJointTypesModel();
  ConstraintSet set;
  for (const char* j : {"arm/root_joint", "arm/joint2", "arm/joint3", "box/root_joint"})
    set.merge(lockedJoint(*model, j));
  Solver solver(model, set);
  SolverData data(solver);
  std::mt19937_64 rng(15);
  for (int i = 0; i < 20; ++i) {
    const Vector ref = randomConfiguration(*model, rng);
    solver.setRightHandSideFromConfiguration(ref);
    Vector q = randomConfiguration(*model, rng);
    const SolverResult r = solver.solve(data, q);
    ASSERT_TRUE(r.converged()) << toString(r.status);
    const Vector d = difference(*model, ref, q);
    for (const char* j : {"arm/root_joint", "arm/joint2", "arm/joint3", "box/root_joint"}) {
      const Joint& jt = model->joints[model->jointIndex(j)];
      EXPECT_LT(d.segment(jt.idxV, jt.nv).norm(), 1e-9) << j;
    }
  }
}

TEST(Solver, OrientationRightHandSideIsComparedOnSO3) {
  const auto model = ur5BoxTableModel();
  auto f = std::make_shared<RelativeTransformation>(
      "gripper orientation", AttachedFrame::of(*model, "world"),
      AttachedFrame::of(*model, "ur5/gripper"), RelativeTransformation::Part::Orientation);
  ConstraintSet set;
  set.add(std::make_shared<ImplicitConstraint>(f, Comparison::Equality));
  Solver solver(model, set);
  SolverData data(solver);
  std::mt19937_64 rng(16);
  Data kin(*model);
  int ok = 0;
  for (int i = 0; i < 30; ++i) {
    const Vector ref = randomConfiguration(*model, rng);
    solver.setRightHandSideFromConfiguration(ref);
    framesForwardKinematics(*model, kin, ref);
    const Matrix3 R0 = kin.oMf[model->frameIndex("ur5/gripper")].R;
    Vector q = randomConfiguration(*model, rng);
    if (!solver.solve(data, q).converged()) continue;
    ++ok;
    framesForwardKinematics(*model, kin, q);
    EXPECT_LT(log3(R0.transpose() * kin.oMf[model->frameIndex("ur5/gripper")].R).norm(), 1e-9);
  }
  EXPECT_GE(ok, 25);
}

TEST(Solver, BoundsAreRespectedAndReported) {
  const auto model = test::twoPrismaticModel();  // x, y in [-2, 2]
  // x = 3 is out of reach: the solver saturates x at 2 and reports it.
  auto f = std::make_shared<JointValue>(*model, model->jointIndex("xy/joint1"));
  ConstraintSet set;
  set.add(std::make_shared<ImplicitConstraint>(f, Comparison::Equality));
  Solver solver(model, set);
  Vector rhs(1);
  rhs << 3.0;
  solver.setRightHandSide("xy/joint1", rhs);
  SolverData data(solver);
  Vector q(2);
  q << 0.0, 0.5;
  const SolverResult r = solver.solve(data, q);
  EXPECT_EQ(r.status, SolverStatus::OutOfBounds);
  EXPECT_DOUBLE_EQ(q[0], 2.0);
  ASSERT_EQ(r.saturated, std::vector<int>{0});
  ASSERT_EQ(r.violated.size(), 1u);
  EXPECT_EQ(r.violated[0].constraint, "xy/joint1");
  EXPECT_NEAR(r.violated[0].error, -1.0, 1e-12);
  // Inside the bounds it converges.
  rhs << 1.5;
  solver.setRightHandSide("xy/joint1", rhs);
  EXPECT_TRUE(solver.solve(data, q).converged());
  EXPECT_NEAR(q[0], 1.5, 1e-12);
}

TEST(Solver, SingularStartIsReported) {
  const auto model = test::twoPrismaticModel();
  ConstraintSet set;
  set.add(std::make_shared<ImplicitConstraint>(std::make_shared<test::SquareMinusOne>(),
                                               Comparison::EqualToZero));
  const Solver solver(model, set);
  SolverData data(solver);
  Vector q = Vector::Zero(2);  // x = 0: J = 0
  EXPECT_EQ(solver.solve(data, q).status, SolverStatus::Singular);
  q << 0.3, 0.0;
  EXPECT_TRUE(solver.solve(data, q).converged());
  EXPECT_NEAR(q[0], 1.0, 1e-12);
}

TEST(Solver, MergedSetsShareConstraintsAndDuplicateExplicitOutputsBecomeImplicit) {
  const auto model = ur5BoxTableModel();
  const ConstraintSet g1 = grasp(*model, "ur5/gripper", "box/handle");
  const ConstraintSet merged = ConstraintSet::merged(g1, g1);
  EXPECT_EQ(merged.explicitConstraints.size(), 1u);
  // Two distinct explicit grasps of the same object: the second is solved implicitly.
  const ConstraintSet twice = ConstraintSet::merged(g1, grasp(*model, "ur5/gripper", "box/handle"));
  const Solver solver(model, twice);
  EXPECT_EQ(solver.explicitConstraints().size(), 1u);
  EXPECT_EQ(solver.implicitConstraints().size(), 1u);
  SolverData data(solver);
  std::mt19937_64 rng(17);
  Vector q = randomConfiguration(*model, rng);
  ASSERT_TRUE(solver.solve(data, q).converged());
  EXPECT_LT(graspResidual(*model, q), 1e-12);
}

TEST(Solver, PregraspIsTheGraspShiftedBackAlongTheApproach) {
  const auto model = ur5BoxTableModel();
  const Solver solver(model, pregrasp(*model, "ur5/gripper", "box/handle"));
  SolverData data(solver);
  std::mt19937_64 rng(18);
  Vector q = randomConfiguration(*model, rng);
  ASSERT_TRUE(solver.solve(data, q).converged());
  Data kin(*model);
  framesForwardKinematics(*model, kin, q);
  const SE3 hMg = kin.oMf[model->frameIndex("box/handle")].inverse() *
                  kin.oMf[model->frameIndex("ur5/gripper")];
  EXPECT_TRUE(hMg.isApprox(SE3::translation(Vector3(-0.1, 0, 0)), 1e-9)) << hMg.t.transpose();
}

}  // namespace
}  // namespace afford
