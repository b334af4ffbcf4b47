// Helpers shared by the constraint test files.
#pragma once

#include "afford/constraints/continuity.hpp"
#include "test_support.hpp"
#include "ur5_model.hpp"

namespace afford::test {

/// Central finite differences of f on its output group: column k is
/// (log(f(q)⁻¹ f(q ⊕ h e_k)) − log(f(q)⁻¹ f(q ⊖ h e_k))) / 2h.
inline Matrix finiteDifferenceJacobian(const Model& model, const DifferentiableFunction& f,
                                       const Vector& q, double h = 1e-6) {
  Data data(model);
  const OutputSpace& space = f.outputSpace();
  Vector f0, fp, fm;
  forwardKinematics(model, data, q);
  f.value(model, data, q, f0);
  Matrix J(space.nv(), model.nv);
  for (int k = 0; k < model.nv; ++k) {
    Vector v = Vector::Zero(model.nv);
    v[k] = h;
    const Vector qp = integrate(model, q, v), qm = integrate(model, q, -v);
    forwardKinematics(model, data, qp);
    f.value(model, data, qp, fp);
    forwardKinematics(model, data, qm);
    f.value(model, data, qm, fm);
    J.col(k) = (space.difference(f0, fp) - space.difference(f0, fm)) / (2 * h);
  }
  return J;
}

/// The function x² − 1 of the first coordinate (the slides' example), with its analytic Hessian
/// bound 2.
class SquareMinusOne : public DifferentiableFunction {
 public:
  SquareMinusOne() : DifferentiableFunction("x^2 - 1", OutputSpace::Rn(1)) {}
  std::optional<double> hessianBound() const override { return 2.0; }

 protected:
  void doValue(const Model&, Data&, const Vector& q, Vector& out) const override {
    out.resize(1);
    out[0] = q[0] * q[0] - 1.0;
  }
  void doJacobian(const Model& model, Data&, const Vector& q, Matrix& J) const override {
    J.setZero(1, model.nv);
    J(0, 0) = 2.0 * q[0];
  }
};

/// Two prismatic joints (x, y), each in [-2, 2].
inline std::shared_ptr<const Model> twoPrismaticModel() {
  RobotDescription r = serialChain("xy", {JointType::Prismatic, JointType::Prismatic},
                                   {SE3(), SE3()}, {Vector3::UnitX(), Vector3::UnitY()});
  for (auto& j : r.joints) {
    j.limits.lower = {-2.0};
    j.limits.upper = {2.0};
  }
  ModelBuilder b;
  b.add("xy", r);
  return b.build();
}

/// UR5 configuration near the middle of the table workspace, holding nothing in particular.
inline Vector ur5Home(const Model& model) {
  Vector q = model.neutralConfiguration();
  q.head<6>() << 0.0, -1.2, 1.6, -1.9, -1.57, 0.0;
  return q;
}

}  // namespace afford::test
