#include <gtest/gtest.h>

#include "constraints_support.hpp"

namespace afford {
namespace {

using test::finiteDifferenceJacobian;

void expectJacobianMatches(const Model& model, const DifferentiableFunction& f, const Vector& q,
                           double tol = 1e-6) {
  Data data(model);
  forwardKinematics(model, data, q);
  Matrix J;
  f.jacobian(model, data, q, J);
  ASSERT_EQ(J.rows(), f.outputSpace().nv()) << f.name();
  ASSERT_EQ(J.cols(), model.nv) << f.name();
  const Matrix fd = finiteDifferenceJacobian(model, f, q);
  EXPECT_LT((J - fd).norm(), tol) << f.name() << "\nanalytic\n"
                                  << J << "\nfinite differences\n"
                                  << fd;
}

// The error rows e = log(rhs⁻¹ f(q))[rows] and their Jacobian (through Jlog) against central
// differences of e, with a random rhs on the output group.
void expectErrorJacobianMatches(const Model& model, const ImplicitConstraint& c, const Vector& q,
                                const Vector& rhs, double tol = 1e-6) {
  Data data(model);
  Vector e, ep, em;
  Matrix J;
  forwardKinematics(model, data, q);
  c.errorAndJacobian(model, data, q, rhs, e, J);
  const double h = 1e-6;
  Matrix fd(c.dimension(), model.nv);
  for (int k = 0; k < model.nv; ++k) {
    Vector v = Vector::Zero(model.nv);
    v[k] = h;
    const Vector qp = integrate(model, q, v), qm = integrate(model, q, -v);
    forwardKinematics(model, data, qp);
    c.error(model, data, qp, rhs, ep);
    forwardKinematics(model, data, qm);
    c.error(model, data, qm, rhs, em);
    fd.col(k) = (ep - em) / (2 * h);
  }
  EXPECT_LT((J - fd).norm(), tol) << c.name() << "\nanalytic\n" << J << "\nfd\n" << fd;
}

Vector randomElement(const OutputSpace& space, std::mt19937_64& rng, double scale = 0.5) {
  std::normal_distribution<double> n(0.0, scale);
  Vector v(space.nv());
  for (int k = 0; k < v.size(); ++k) v[k] = n(rng);
  return space.integrate(space.neutral(), v);
}

TEST(ConstraintFunctions, RelativeTransformationJacobiansOnEveryJointType) {
  const auto model = test::allJointTypesModel();  // planar base, revolute, continuous,
                                                  // prismatic, mimic, free-flyer
  std::mt19937_64 rng(1);
  using Part = RelativeTransformation::Part;
  const AttachedFrame tool = AttachedFrame::of(*model, "arm/tool");
  const AttachedFrame box =
      AttachedFrame::of(*model, "box/base_link", SE3::fromRpy({0.01, 0.02, 0.03}, {0.3, 0, 1}));
  const AttachedFrame link3 = AttachedFrame::of(*model, "arm/link3");
  const AttachedFrame world = AttachedFrame::of(*model, "world");
  std::vector<std::shared_ptr<RelativeTransformation>> fs;
  for (Part p : {Part::Full, Part::Position, Part::Orientation}) {
    fs.push_back(std::make_shared<RelativeTransformation>("tool/box", tool, box, p));
    fs.push_back(std::make_shared<RelativeTransformation>("box/tool", box, tool, p));
    fs.push_back(std::make_shared<RelativeTransformation>("world/tool", world, tool, p));
    fs.push_back(std::make_shared<RelativeTransformation>("link3/tool", link3, tool, p));
  }
  for (int i = 0; i < 20; ++i) {
    const Vector q = randomConfiguration(*model, rng);
    for (const auto& f : fs) expectJacobianMatches(*model, *f, q);
  }
}

TEST(ConstraintFunctions, JointValueJacobiansOnEachGroup) {
  const auto model = test::allJointTypesModel();
  std::mt19937_64 rng(2);
  for (JointIndex j = 1; j < static_cast<JointIndex>(model->joints.size()); ++j) {
    if (model->joints[j].nv == 0) continue;  // mimic
    const JointValue f(*model, j);
    const ImplicitConstraint c(std::make_shared<JointValue>(*model, j), Comparison::Equality);
    for (int i = 0; i < 10; ++i) {
      const Vector q = randomConfiguration(*model, rng);
      expectJacobianMatches(*model, f, q);
      expectErrorJacobianMatches(*model, c, q, randomElement(f.outputSpace(), rng));
    }
  }
}

TEST(ConstraintFunctions, MaskedErrorJacobiansWithRhsOnTheGroup) {
  const auto model = test::allJointTypesModel();
  std::mt19937_64 rng(3);
  auto f =
      std::make_shared<RelativeTransformation>("tool/box", AttachedFrame::of(*model, "arm/tool"),
                                               AttachedFrame::of(*model, "box/base_link"));
  const std::vector<DofMask> masks{{true, true, true, true, true, true},
                                   {true, true, true, false, false, false},
                                   {false, false, false, true, true, true},
                                   {true, false, true, true, true, false},
                                   {false, false, false, false, false, true}};
  for (const DofMask& mask : masks) {
    const ImplicitConstraint c(f, maskRows(mask), {Comparison::Equality});
    for (int i = 0; i < 10; ++i) {
      const Vector q = randomConfiguration(*model, rng);
      expectErrorJacobianMatches(*model, c, q, randomElement(f->outputSpace(), rng));
    }
  }
}

TEST(ConstraintFunctions, GraspPregraspAndPlacementJacobiansOnUr5WithFreeBox) {
  const auto model = test::ur5BoxTableModel();
  std::mt19937_64 rng(4);
  const auto grasp = graspFunction(*model, "ur5/gripper", "box/handle");
  const auto pre = graspFunction(*model, "ur5/gripper", "box/handle", 0.1);
  const ContactPlacement place("placement", *model, model->contacts[0], {model->contacts[1]}, 0.01,
                               0.0);
  const ContactPlacement preplace("preplacement", *model, model->contacts[0], {model->contacts[1]},
                                  0.0, 0.1);
  ASSERT_EQ(model->contacts[0].name, "box/bottom");
  ASSERT_EQ(model->contacts[1].name, "table/top");
  for (int i = 0; i < 30; ++i) {
    const Vector q = randomConfiguration(*model, rng);
    expectJacobianMatches(*model, *grasp, q);
    expectJacobianMatches(*model, *pre, q);
    expectJacobianMatches(*model, place, q);
    expectJacobianMatches(*model, preplace, q);
  }
  const ConstraintSet sets[] = {afford::grasp(*model, "ur5/gripper", "box/handle", true),
                                graspComplement(*model, "ur5/gripper", "box/handle"),
                                pregrasp(*model, "ur5/gripper", "box/handle"),
                                placement(*model, "box/bottom", {"table/top"}, 0.01),
                                placementComplement(*model, "box/bottom", {"table/top"})};
  for (const auto& set : sets)
    for (const auto& c : set.implicitConstraints)
      for (int i = 0; i < 10; ++i) {
        const Vector q = randomConfiguration(*model, rng);
        expectErrorJacobianMatches(*model, *c, q,
                                   randomElement(c->function()->outputSpace(), rng, 0.2));
      }
}

TEST(ConstraintFunctions, PlacementValueOfABoxRestingOnTheTable) {
  const auto model = test::ur5BoxTableModel();
  Data data(*model);
  const ContactPlacement f("placement", *model, model->contacts[0], {model->contacts[1]}, 0.01);
  Vector q = model->neutralConfiguration();
  // Box resting at (0.5, 0.1) rotated by 0.3 about z: bottom face at z = 0.
  q.segment<3>(6) << 0.5, 0.1, 0.04;
  const Quaternion r(Eigen::AngleAxisd(0.3, Vector3::UnitZ()));
  q.segment<4>(9) << r.x(), r.y(), r.z(), r.w();
  forwardKinematics(*model, data, q);
  Vector v;
  f.value(*model, data, q, v);
  const Vector e = f.outputSpace().difference(f.outputSpace().neutral(), v);
  EXPECT_NEAR(e[ContactPlacement::kTz], 0.0, 1e-12);
  EXPECT_NEAR(e[ContactPlacement::kRx], 0.0, 1e-12);
  EXPECT_NEAR(e[ContactPlacement::kRy], 0.0, 1e-12);
  // Centroid 0.3 from the polygon's left edge (x = 0.2) and 0.4 from y = 0.5: inside by 0.3.
  EXPECT_NEAR(e[ContactPlacement::kInside], -0.3 + 0.01, 1e-12);
  // Parameter frame: the table link's origin (the world's) projected on the top, x along the
  // link's x-axis; so (x, y) is the centroid's position on the table, whichever polygon.
  EXPECT_NEAR(e[ContactPlacement::kTx], 0.5, 1e-12);
  EXPECT_NEAR(e[ContactPlacement::kTy], 0.1, 1e-12);
  // The object polygon's x-axis (first edge) is the box's +y: θ = 0.3 + π/2.
  EXPECT_NEAR(e[ContactPlacement::kRz], 0.3 + M_PI / 2, 1e-12);
}

TEST(ConstraintFunctions, OutputSpaceDifferenceIsOnTheGroup) {
  OutputSpace s;
  s.append(OutputFactor::Rn, 2).append(OutputFactor::SO3).append(OutputFactor::SE3);
  std::mt19937_64 rng(5);
  for (int i = 0; i < 20; ++i) {
    const Vector a = randomElement(s, rng, 1.0), b = randomElement(s, rng, 1.0);
    const Vector d = s.difference(a, b);
    const Vector b2 = s.integrate(a, d);
    EXPECT_LT(s.difference(b, b2).norm(), 1e-10);
  }
  // A quaternion and its negative are the same rotation: zero difference.
  OutputSpace so3;
  so3.append(OutputFactor::SO3);
  Vector q1(4), q2(4);
  q1 << 0.1, 0.2, 0.3, std::sqrt(1 - 0.14);
  q2 = -q1;
  EXPECT_LT(so3.difference(q1, q2).norm(), 1e-12);
}

}  // namespace
}  // namespace afford
