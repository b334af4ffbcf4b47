/// @file function.hpp
/// Differentiable functions of a configuration, with values on a Lie group.
///
/// A function f maps a configuration q of a Model to a value in an output space that is a
/// product of R^n, SO(2), SO(3), SE(2) and SE(3) (`OutputSpace`). Its Jacobian J (output nv x
/// model nv) is taken along the configuration Lie group and expressed in the output's right
/// tangent space: f(q ⊕ δ) ≈ f(q) ⊕ J δ, where ⊕ on the output is x exp(·) per factor (the same
/// convention as `integrate` for joints). Constraint errors compare a value to a right-hand side
/// on the group: e = log(rhs⁻¹ f(q)) (see `OutputSpace::difference`), never by subtracting
/// quaternions.
///
/// Functions are immutable after construction and shared between threads
/// (`std::shared_ptr<const DifferentiableFunction>`). Their `value`/`jacobian` read the kinematic
/// Data that the caller filled with `forwardKinematics(model, data, q)` at the same q, so a
/// solver evaluating many functions runs forward kinematics once per iterate.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "afford/model/kinematics.hpp"

namespace afford {

/// One factor of an output space.
enum class OutputFactor { Rn, SO2, SO3, SE2, SE3 };

/// A product of Lie groups. Representation per factor (same as joint configurations):
/// Rn: n values; SO2: (cos, sin); SO3: quaternion (x, y, z, w); SE2: (x, y, cos, sin);
/// SE3: (x, y, z, qx, qy, qz, qw). Tangent per factor: Rn: n; SO2: 1; SO3: 3 (body angular
/// velocity); SE2: 3 (vx, vy, ω in the body frame); SE3: 6 (v, ω in the body frame).
class OutputSpace {
 public:
  OutputSpace() = default;
  static OutputSpace Rn(int n);
  OutputSpace& append(OutputFactor factor, int n = 0);

  int nq() const { return nq_; }
  int nv() const { return nv_; }
  bool isVectorSpace() const;
  struct Segment {
    OutputFactor factor;
    int idxQ, nq, idxV, nv;
  };
  const std::vector<Segment>& segments() const { return segments_; }

  /// The identity element (zeros, identity rotations).
  Vector neutral() const;
  /// log(a⁻¹ b) per factor (b - a on R^n): a tangent vector of size nv.
  Vector difference(const Vector& a, const Vector& b) const;
  /// The matrix D (nv x nv, block diagonal) such that difference(a, b ⊕ δ) ≈ difference(a, b) +
  /// D δ: identity on R^n and SO(2), Jlog3 on SO(3), Jlog6 (restricted to SE(2)) on SE(2)/SE(3).
  void dDifference(const Vector& a, const Vector& b, Matrix& D) const;
  /// a ⊕ v: per factor a exp(v).
  Vector integrate(const Vector& a, const Vector& v) const;
  /// "rotation" names for messages: "tx", "rz", "x[2]" ...
  std::string rowName(int row) const;

 private:
  std::vector<Segment> segments_;
  int nq_ = 0, nv_ = 0;
};

/// A differentiable function of the configuration (see the file comment for conventions).
///
/// Contract: value() and jacobian() are const, reentrant, and require
/// forwardKinematics(model, data, q) at the same q (they may update frame placements they need
/// but never modify data.oMi). jacobian() fills J with outputSpace().nv() rows and model.nv
/// columns.
class DifferentiableFunction {
 public:
  virtual ~DifferentiableFunction() = default;

  const std::string& name() const { return name_; }
  const OutputSpace& outputSpace() const { return output_; }

  void value(const Model& model, Data& data, const Vector& q, Vector& out) const {
    doValue(model, data, q, out);
  }
  void jacobian(const Model& model, Data& data, const Vector& q, Matrix& J) const {
    doJacobian(model, data, q, J);
  }
  /// An analytic bound on the norm of the second derivative (see docs/constraints.md), when the
  /// function knows one; otherwise continuity code estimates it (`estimateHessianBound`).
  virtual std::optional<double> hessianBound() const { return std::nullopt; }
  /// Whether a tangent row is piecewise constant with integer values (which surface a contact
  /// uses): solvers check such a row but do not solve for it. While it equals its rhs it is
  /// inactive (no error, no Jacobian row, left out of the smallest singular value); when it
  /// differs the constraint cannot be met near q and the solve fails naming the row.
  virtual bool isDiscreteRow(int row) const {
    (void)row;
    return false;
  }

 protected:
  DifferentiableFunction(std::string name, OutputSpace output)
      : name_(std::move(name)), output_(std::move(output)) {}
  virtual void doValue(const Model& model, Data& data, const Vector& q, Vector& out) const = 0;
  virtual void doJacobian(const Model& model, Data& data, const Vector& q, Matrix& J) const = 0;

 private:
  std::string name_;
  OutputSpace output_;
};

using FunctionPtr = std::shared_ptr<const DifferentiableFunction>;

}  // namespace afford
