#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "afford/constraints/constraint.hpp"
#include "afford/planning/path.hpp"
#include "test_support.hpp"
#include "ur5_model.hpp"

namespace afford {
namespace {

// Distance on the group, for comparisons of configurations.
double gap(const Model& m, const Vector& a, const Vector& b) {
  return difference(m, a, b).norm();
}

TEST(StraightPath, EndpointsLengthAndMidpointOnTheLieGroup) {
  const auto model = test::allJointTypesModel();
  std::mt19937_64 rng(1);
  for (int i = 0; i < 20; ++i) {
    const Vector q0 = randomConfiguration(*model, rng), q1 = randomConfiguration(*model, rng);
    const auto p = StraightPath::create(model, q0, q1);
    EXPECT_NEAR(p->length(), distance(*model, q0, q1), 1e-12);
    Vector q;
    ASSERT_TRUE(p->eval(0.0, q));
    EXPECT_EQ(q, q0);
    ASSERT_TRUE(p->eval(p->length(), q));
    EXPECT_EQ(q, q1);
    // Midpoint: the geodesic's, half way in distance from both ends.
    ASSERT_TRUE(p->evalNormalized(0.5, q));
    EXPECT_LT(gap(*model, q, interpolate(*model, q0, q1, 0.5)), 1e-12);
    EXPECT_NEAR(distance(*model, q0, q), 0.5 * p->length(), 1e-9);
    EXPECT_NEAR(distance(*model, q, q1), 0.5 * p->length(), 1e-9);
    EXPECT_TRUE(isNormalized(*model, q, 1e-12));
    // Free-flyer midpoint: M0 exp(½ log(M0⁻¹ M1)).
    const Joint& ff = model->joints[model->jointIndex("box/root_joint")];
    ASSERT_EQ(ff.type, JointType::Floating);
    auto pose = [&](const Vector& c) {
      const int k = ff.idxQ;
      return SE3(Quaternion(c[k + 6], c[k + 3], c[k + 4], c[k + 5]),
                 Vector3(c[k], c[k + 1], c[k + 2]));
    };
    const SE3 M0 = pose(q0), M1 = pose(q1);
    const SE3 expected = M0 * exp6(0.5 * log6(M0.inverse() * M1));
    EXPECT_LT(log6(expected.inverse() * pose(q)).norm(), 1e-9);
    // Planar midpoint: SE(2) screw, the rotation angle halves.
    const Joint& pl = model->joints[model->jointIndex("arm/root_joint")];
    ASSERT_EQ(pl.type, JointType::Planar);
    const int k = pl.idxQ;
    const double a0 = std::atan2(q0[k + 3], q0[k + 2]), a1 = std::atan2(q1[k + 3], q1[k + 2]);
    const double am = std::atan2(q[k + 3], q[k + 2]);
    const double half = std::remainder(a1 - a0, 2 * M_PI) / 2;
    EXPECT_NEAR(std::remainder(am - a0 - half, 2 * M_PI), 0.0, 1e-9);
  }
}

TEST(StraightPath, WeightedLengthAndBadInput) {
  const auto model = test::allJointTypesModel();
  std::mt19937_64 rng(2);
  const Vector q0 = randomConfiguration(*model, rng), q1 = randomConfiguration(*model, rng);
  Vector w = Vector::Constant(model->nv, 2.0);
  EXPECT_NEAR(StraightPath::create(model, q0, q1, w)->length(), 2.0 * distance(*model, q0, q1),
              1e-12);
  w[0] = 0.0;
  EXPECT_THROW(StraightPath::create(model, q0, q1, w), std::invalid_argument);
  EXPECT_THROW(StraightPath::create(model, q0, Vector(3)), std::invalid_argument);
  Vector q;
  EXPECT_THROW(StraightPath::create(model, q0, q1)->eval(std::nan(""), q), std::invalid_argument);
}

TEST(StraightPath, ExtractAndReversedExtract) {
  const auto model = test::allJointTypesModel();
  std::mt19937_64 rng(3);
  const Vector q0 = randomConfiguration(*model, rng), q1 = randomConfiguration(*model, rng);
  const auto p = StraightPath::create(model, q0, q1, Vector(), 7);
  const double L = p->length(), t0 = 0.2 * L, t1 = 0.7 * L;
  const PathPtr sub = p->extract(t0, t1);
  const PathPtr rev = p->extract(t1, t0);
  ASSERT_TRUE(sub && rev);
  EXPECT_NEAR(sub->length(), t1 - t0, 1e-9);
  EXPECT_NEAR(rev->length(), t1 - t0, 1e-9);
  EXPECT_EQ(sub->transition(), 7);
  EXPECT_EQ(rev->transition(), 7);
  Vector a, b;
  for (double s : {0.0, 0.1, 0.5, 0.9, 1.0}) {
    const double t = t0 + s * (t1 - t0);
    ASSERT_TRUE(p->eval(t, a));
    ASSERT_TRUE(sub->eval(s * sub->length(), b));
    EXPECT_LT(gap(*model, a, b), 1e-9) << s;
    ASSERT_TRUE(rev->eval((1 - s) * rev->length(), b));
    EXPECT_LT(gap(*model, a, b), 1e-9) << s;
  }
  const PathPtr back = p->reversed();
  EXPECT_EQ(back->initial(), q1);
  EXPECT_EQ(back->end(), q0);
}

PathVector::Ptr threeSegments(const std::shared_ptr<const Model>& model, std::mt19937_64& rng,
                              std::vector<Vector>& corners) {
  corners.clear();
  for (int k = 0; k < 4; ++k) corners.push_back(randomConfiguration(*model, rng));
  std::vector<PathPtr> s;
  for (int k = 0; k < 3; ++k)
    s.push_back(StraightPath::create(model, corners[k], corners[k + 1], Vector(), 10 + k));
  return PathVector::create(s);
}

TEST(PathVector, ConcatenationLengthEvaluationAndLabels) {
  const auto model = test::allJointTypesModel();
  std::mt19937_64 rng(4);
  std::vector<Vector> c;
  const auto v = threeSegments(model, rng, c);
  ASSERT_EQ(v->numSegments(), 3u);
  double L = 0.0;
  for (int k = 0; k < 3; ++k) L += distance(*model, c[k], c[k + 1]);
  EXPECT_NEAR(v->length(), L, 1e-12);
  EXPECT_EQ(v->transition(), -1);
  Vector q;
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(v->segment(k)->transition(), 10 + k);
    ASSERT_TRUE(v->eval(v->segmentStart(k), q));
    EXPECT_LT(gap(*model, q, c[k]), 1e-12);
  }
  ASSERT_TRUE(v->eval(v->length(), q));
  EXPECT_EQ(q, c[3]);
  // Segments must join.
  EXPECT_THROW(PathVector::create({v->segment(0), v->segment(2)}), std::invalid_argument);
  EXPECT_THROW(PathVector::create({}), std::invalid_argument);
  // Nested vectors flatten to the leaves, labels kept.
  const auto nested =
      PathVector::create({v, StraightPath::create(model, c[3], c[0], Vector(), 99)});
  EXPECT_EQ(nested->numSegments(), 2u);
  const auto flat = nested->flatten();
  ASSERT_EQ(flat->numSegments(), 4u);
  EXPECT_EQ(flat->segment(3)->transition(), 99);
  EXPECT_NEAR(flat->length(), nested->length(), 1e-12);
  EXPECT_EQ(v->concatenate(flat->segment(3))->numSegments(), 4u);
}

TEST(PathVector, ExtractOverSegmentBoundariesKeepsLabels) {
  const auto model = test::allJointTypesModel();
  std::mt19937_64 rng(5);
  std::vector<Vector> c;
  const auto v = threeSegments(model, rng, c);
  const double t0 = 0.5 * v->segmentStart(1);                  // inside segment 0
  const double t1 = 0.5 * (v->segmentStart(2) + v->length());  // inside segment 2
  const PathPtr sub = v->extract(t0, t1), rev = v->extract(t1, t0);
  ASSERT_TRUE(sub && rev);
  const auto* sv = dynamic_cast<const PathVector*>(sub.get());
  const auto* rv = dynamic_cast<const PathVector*>(rev.get());
  ASSERT_TRUE(sv && rv);
  ASSERT_EQ(sv->numSegments(), 3u);
  ASSERT_EQ(rv->numSegments(), 3u);
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(sv->segment(k)->transition(), 10 + k);
    EXPECT_EQ(rv->segment(k)->transition(), 12 - k);
  }
  EXPECT_NEAR(sub->length(), t1 - t0, 1e-9);
  EXPECT_NEAR(rev->length(), t1 - t0, 1e-9);
  Vector a, b;
  for (int i = 0; i <= 20; ++i) {
    const double s = i / 20.0, t = t0 + s * (t1 - t0);
    ASSERT_TRUE(v->eval(t, a));
    ASSERT_TRUE(sub->eval(s * sub->length(), b));
    EXPECT_LT(gap(*model, a, b), 1e-8) << s;
    ASSERT_TRUE(rev->eval((1 - s) * rev->length(), b));
    EXPECT_LT(gap(*model, a, b), 1e-8) << s;
  }
  // Exactly on a boundary, and a zero-length extract.
  const PathPtr tail = v->extract(v->segmentStart(1), v->length());
  EXPECT_EQ(dynamic_cast<const PathVector*>(tail.get())->numSegments(), 2u);
  EXPECT_NEAR(v->extract(t0, t0)->length(), 0.0, 1e-15);
}

// UR5 + box with the implicit 6-DoF grasp: projection does real work at every evaluation.
struct GraspFixture {
  std::shared_ptr<const Model> model = test::ur5BoxTableModel();
  Solver solver{model, grasp(*model, "ur5/gripper", "box/handle", true)};
  SolverData data{solver};

  bool pair(std::mt19937_64& rng, double length, Vector& q0, Vector& q1) {
    q0 = randomConfiguration(*model, rng);
    if (!solver.solve(data, q0).converged()) return false;
    std::normal_distribution<double> n(0.0, 1.0);
    Vector v(model->nv);
    for (int k = 0; k < model->nv; ++k) v[k] = n(rng);
    q1 = integrate(*model, q0, length / v.norm() * v);
    return solver.solve(data, q1).converged();
  }
};

TEST(ConstrainedPath, EvaluationSatisfiesTheConstraintsAndKeepsEndpoints) {
  GraspFixture f;
  std::mt19937_64 rng(6);
  PathWorkspace ws;
  int tested = 0;
  for (int i = 0; i < 20 && tested < 8; ++i) {
    Vector q0, q1;
    if (!f.pair(rng, 0.6, q0, q1)) continue;
    const auto p = ConstrainedPath::create(f.solver, q0, q1, 3);
    ASSERT_TRUE(p);
    ++tested;
    EXPECT_EQ(p->transition(), 3);
    EXPECT_FALSE(p->certified());
    EXPECT_LT(gap(*f.model, p->initial(), q0), 1e-9);
    EXPECT_LT(gap(*f.model, p->end(), q1), 1e-9);
    Vector q;
    int converged = 0;
    for (int k = 0; k <= 50; ++k) {
      if (!p->evalNormalized(k / 50.0, q, &ws)) continue;
      ++converged;
      EXPECT_TRUE(f.solver.isSatisfied(f.data, q, 1e-9)) << k;
    }
    EXPECT_GE(converged, 45);
    // Without a workspace: same values.
    Vector a, b;
    ASSERT_EQ(p->evalNormalized(0.37, a), p->evalNormalized(0.37, b, &ws));
    EXPECT_LT(gap(*f.model, a, b), 1e-12);
  }
  EXPECT_GE(tested, 5);
}

TEST(ConstrainedPath, BuiltFromTheProgressiveProjectionIsCertifiedAndContinuous) {
  GraspFixture f;
  std::mt19937_64 rng(7);
  ProjectorOptions o;
  HessianBoundOptions ho;
  ho.samples = 30;
  o.hessianBound = estimateHessianBound(f.solver, f.data, rng, ho);
  PathWorkspace ws;
  int tested = 0;
  for (int i = 0; i < 20 && tested < 5; ++i) {
    Vector q0, q1;
    if (!f.pair(rng, 0.8, q0, q1)) continue;
    const ProjectedPath projected = projectProgressive(f.solver, f.data, q0, q1, o);
    if (projected.configurations.size() < 2) continue;
    const auto p = ConstrainedPath::fromProjection(f.solver, projected, 4);
    ASSERT_TRUE(p);
    ++tested;
    EXPECT_TRUE(p->certified());
    EXPECT_EQ(p->waypoints().size(), projected.configurations.size());
    EXPECT_LT(gap(*f.model, p->initial(), q0), 1e-9);
    EXPECT_LT(gap(*f.model, p->end(), projected.configurations.back()), 1e-9);
    // Fine samples: all on the constraints, no jump (consecutive samples close).
    const int n = 400;
    Vector prev = p->initial(), q;
    double maxJump = 0.0;
    for (int k = 1; k <= n; ++k) {
      ASSERT_TRUE(p->evalNormalized(static_cast<double>(k) / n, q, &ws)) << k;
      EXPECT_TRUE(f.solver.isSatisfied(f.data, q, 1e-9));
      maxJump = std::max(maxJump, gap(*f.model, prev, q));
      prev = q;
    }
    EXPECT_LT(maxJump, 20.0 * p->length() / n + 1e-6);
    // Sub-paths and reversed sub-paths evaluate to the same configurations.
    const double L = p->length();
    const PathPtr sub = p->extract(0.25 * L, 0.8 * L), rev = p->extract(0.8 * L, 0.25 * L);
    ASSERT_TRUE(sub && rev);
    EXPECT_EQ(sub->transition(), 4);
    EXPECT_TRUE(dynamic_cast<const ConstrainedPath&>(*sub).certified());
    Vector a, b;
    for (double s : {0.0, 0.3, 0.6, 1.0}) {
      ASSERT_TRUE(p->eval(0.25 * L + s * 0.55 * L, a, &ws));
      ASSERT_TRUE(sub->evalNormalized(s, b, &ws));
      EXPECT_LT(gap(*f.model, a, b), 1e-6) << s;
      ASSERT_TRUE(rev->evalNormalized(1 - s, b, &ws));
      EXPECT_LT(gap(*f.model, a, b), 1e-6) << s;
    }
  }
  EXPECT_GE(tested, 3);
}

TEST(ConstrainedPath, CertifyRunsTheProgressiveProjectorOnEachPiece) {
  GraspFixture f;
  std::mt19937_64 rng(8);
  ProjectorOptions o;
  o.hessianBound = 3.0;
  int tested = 0;
  for (int i = 0; i < 20 && tested < 4; ++i) {
    Vector q0, q1;
    if (!f.pair(rng, 0.5, q0, q1)) continue;
    const auto p = ConstrainedPath::create(f.solver, q0, q1, 5);
    ASSERT_TRUE(p);
    const CertifyResult c = certify(*p, f.data, o);
    if (!c.path) continue;
    ++tested;
    EXPECT_TRUE(c.path->certified());
    EXPECT_EQ(c.path->transition(), 5);
    EXPECT_LT(gap(*f.model, c.path->initial(), p->initial()), 1e-9);
    if (c.status == ProjectionStatus::Complete) {
      EXPECT_LT(f.solver.freeDistance(c.path->end(), q1), 1e-6);
    }
  }
  EXPECT_GE(tested, 2);
}

}  // namespace
}  // namespace afford
