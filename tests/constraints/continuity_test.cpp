#include <gtest/gtest.h>

#include "constraints_support.hpp"

namespace afford {
namespace {

struct SquareExample {
  std::shared_ptr<const Model> model = test::twoPrismaticModel();
  Solver solver{model, [] {
                  ConstraintSet s;
                  s.add(std::make_shared<ImplicitConstraint>(
                      std::make_shared<test::SquareMinusOne>(), Comparison::EqualToZero));
                  return s;
                }()};
  Vector q0 = (Vector(2) << -1.0, 0.0).finished();
  Vector q1 = (Vector(2) << 1.0, 1.0).finished();
};

TEST(Continuity, AnalyticHessianBoundOfTheSlidesExample) {
  SquareExample ex;
  SolverData data(ex.solver);
  std::mt19937_64 rng(20);
  EXPECT_DOUBLE_EQ(estimateHessianBound(ex.solver, data, rng), 2.0);
  EXPECT_DOUBLE_EQ(ex.solver.smallestSingularValue(data, ex.q0), 2.0);  // |2x| at x = -1
}

TEST(Continuity, PointwiseProjectionJumpsBetweenBranches) {
  SquareExample ex;
  SolverData data(ex.solver);
  ProjectorOptions o;
  o.hessianBound = 2.0;
  o.pointwiseStep = 0.05;
  const ProjectedPath p = projectPointwise(ex.solver, data, ex.q0, ex.q1, o);
  ASSERT_TRUE(p.complete()) << toString(p.status);
  EXPECT_NEAR(p.configurations.front()[0], -1.0, 1e-12);
  EXPECT_NEAR(p.configurations.back()[0], 1.0, 1e-12);
  for (const Vector& q : p.configurations) EXPECT_NEAR(std::abs(q[0]), 1.0, 1e-10);
  EXPECT_GT(p.maxStep, 1.9);  // the jump from x = -1 to x = +1
}

TEST(Continuity, ProgressiveProjectionRefusesToCrossAndReturnsTheContinuousPrefix) {
  SquareExample ex;
  SolverData data(ex.solver);
  ProjectorOptions o;
  o.hessianBound = 2.0;
  o.mode = ProgressiveMode::FollowPath;
  const ProjectedPath p = projectProgressive(ex.solver, data, ex.q0, ex.q1, o);
  EXPECT_EQ(p.status, ProjectionStatus::NotContinuous) << toString(p.status);
  ASSERT_GE(p.configurations.size(), 2u);
  for (const Vector& q : p.configurations) EXPECT_NEAR(q[0], -1.0, 1e-10);
  EXPECT_LT(p.parameters.back(), 0.5);  // stopped before the straight path crosses x = 0
  EXPECT_GT(p.parameters.back(), 0.1);  // but made progress
  // Towards the end: slides along x = -1 as far as it can, then refuses to jump.
  o.mode = ProgressiveMode::TowardsEnd;
  const ProjectedPath t = projectProgressive(ex.solver, data, ex.q0, ex.q1, o);
  EXPECT_EQ(t.status, ProjectionStatus::NotContinuous) << toString(t.status);
  ASSERT_GE(t.configurations.size(), 2u);
  for (const Vector& q : t.configurations) EXPECT_NEAR(q[0], -1.0, 1e-10);
  EXPECT_GT(t.configurations.back()[1], 0.9);  // near the closest point of its branch
  // The dichotomy does not cross either.
  const ProjectedPath d = projectDichotomy(ex.solver, data, ex.q0, ex.q1, o);
  EXPECT_FALSE(d.complete());
  for (const Vector& q : d.configurations) EXPECT_NEAR(q[0], -1.0, 1e-10);
}

TEST(Continuity, ProgressiveProjectionFollowsAPathThatStaysOnOneBranch) {
  SquareExample ex;
  SolverData data(ex.solver);
  ProjectorOptions o;
  o.hessianBound = 2.0;
  const Vector q1 = (Vector(2) << -0.6, 1.5).finished();
  for (ProgressiveMode mode : {ProgressiveMode::FollowPath, ProgressiveMode::TowardsEnd}) {
    o.mode = mode;
    const ProjectedPath p = projectProgressive(ex.solver, data, ex.q0, q1, o);
    ASSERT_TRUE(p.complete()) << toString(p.status);
    EXPECT_NEAR(p.configurations.back()[0], -1.0, 1e-10);
    EXPECT_NEAR(p.configurations.back()[1], 1.5, 1e-10);
  }
}

// A pair of grasp configurations a tangent step of norm `length` apart (both projected).
bool shortPair(const Solver& solver, SolverData& data, std::mt19937_64& rng, double length,
               Vector& q0, Vector& q1) {
  const Model& m = solver.model();
  q0 = randomConfiguration(m, rng);
  if (!solver.solve(data, q0).converged()) return false;
  std::normal_distribution<double> n(0.0, 1.0);
  Vector v(m.nv);
  for (int k = 0; k < m.nv; ++k) v[k] = n(rng);
  q1 = integrate(m, q0, length / v.norm() * v);
  return solver.solve(data, q1).converged();
}

void expectStepsWithinRadii(const Solver& solver, SolverData& data, const ProjectedPath& p,
                            const ProjectorOptions& o) {
  ASSERT_EQ(p.radii.size() + 1, p.configurations.size());
  for (std::size_t k = 0; k + 1 < p.configurations.size(); ++k) {
    const double d = solver.freeDistance(p.configurations[k], p.configurations[k + 1]);
    EXPECT_LE(d, p.radii[k] * (1 + 1e-12)) << "step " << k;
    // The radius is the honest λ σ / M at the sample it starts from.
    const double sigma = solver.smallestSingularValue(data, p.configurations[k]);
    EXPECT_NEAR(p.radii[k], o.radiusFactor * sigma / o.hessianBound, 1e-9 * p.radii[k]);
    EXPECT_TRUE(solver.isSatisfied(data, p.configurations[k + 1], 1e-9));
  }
}

TEST(Continuity, ProgressiveStepsNeverExceedTheContinuityRadius) {
  const auto model = test::ur5BoxTableModel();
  const Solver solver(model, grasp(*model, "ur5/gripper", "box/handle", true));
  SolverData data(solver);
  std::mt19937_64 rng(21);
  HessianBoundOptions ho;
  ho.samples = 50;
  ProjectorOptions o;
  o.hessianBound = estimateHessianBound(solver, data, rng, ho);
  EXPECT_GT(o.hessianBound, 0.1);
  for (ProgressiveMode mode : {ProgressiveMode::FollowPath, ProgressiveMode::TowardsEnd}) {
    o.mode = mode;
    int complete = 0, paths = 0;
    for (int i = 0; i < 20; ++i) {
      Vector q0, q1;
      if (!shortPair(solver, data, rng, 1.0, q0, q1)) continue;
      ++paths;
      const ProjectedPath p = projectProgressive(solver, data, q0, q1, o);
      if (p.complete()) {
        ++complete;
        EXPECT_LT(solver.freeDistance(p.configurations.back(), q1), 1e-6);
      }
      expectStepsWithinRadii(solver, data, p, o);
    }
    EXPECT_GE(paths, 15);
    EXPECT_GE(complete, paths / 2) << static_cast<int>(mode);
    // Long paths between random grasp configurations: cut or complete, steps still bounded.
    for (int i = 0; i < 5; ++i) {
      Vector q0 = randomConfiguration(*model, rng), q1 = randomConfiguration(*model, rng);
      if (!solver.solve(data, q0).converged() || !solver.solve(data, q1).converged()) continue;
      expectStepsWithinRadii(solver, data, projectProgressive(solver, data, q0, q1, o), o);
    }
  }
  // And on the slides' example, where the path is cut.
  SquareExample ex;
  SolverData d2(ex.solver);
  ProjectorOptions o2;
  o2.hessianBound = 2.0;
  expectStepsWithinRadii(ex.solver, d2, projectProgressive(ex.solver, d2, ex.q0, ex.q1, o2), o2);
}

TEST(Continuity, ExplicitGraspProgressiveProjectionIsTriviallyContinuous) {
  const auto model = test::ur5BoxTableModel();
  const Solver solver(model, grasp(*model, "ur5/gripper", "box/handle"));
  SolverData data(solver);
  std::mt19937_64 rng(22);
  Vector q0 = randomConfiguration(*model, rng), q1 = randomConfiguration(*model, rng);
  ASSERT_TRUE(solver.solve(data, q0).converged());
  ASSERT_TRUE(solver.solve(data, q1).converged());
  ProjectorOptions o;
  const ProjectedPath p = projectProgressive(solver, data, q0, q1, o);
  ASSERT_TRUE(p.complete());
  EXPECT_EQ(p.configurations.size(), 2u);  // no implicit rows: σ = ∞, one step
  EXPECT_LT(difference(*model, p.configurations.back(), q1).norm(), 1e-12);
}

TEST(Continuity, DichotomyCompletesOnTheGraspManifold) {
  const auto model = test::ur5BoxTableModel();
  const Solver solver(model, grasp(*model, "ur5/gripper", "box/handle", true));
  SolverData data(solver);
  std::mt19937_64 rng(23);
  ProjectorOptions o;
  HessianBoundOptions ho;
  ho.samples = 30;
  o.hessianBound = estimateHessianBound(solver, data, rng, ho);
  int complete = 0;
  for (int i = 0; i < 10; ++i) {
    Vector q0, q1;
    if (!shortPair(solver, data, rng, 1.0, q0, q1)) continue;
    const ProjectedPath p = projectDichotomy(solver, data, q0, q1, o);
    if (p.complete()) ++complete;
    for (std::size_t k = 0; k + 1 < p.configurations.size(); ++k)
      EXPECT_LE(solver.freeDistance(p.configurations[k], p.configurations[k + 1]), p.radii[k]);
  }
  EXPECT_GE(complete, 5);
}

}  // namespace
}  // namespace afford
