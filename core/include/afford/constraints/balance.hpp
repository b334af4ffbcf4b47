/// @file balance.hpp
/// Quasi-static balance of a legged robot (HPP's createStaticStabilityConstraint): both feet
/// fixed in the world where a reference configuration puts them, and the centre of mass fixed
/// relative to the left foot where it is at the reference. Added to every state of the graph
/// (GraphOptions::commonConstraints), the robot may move its arms, trunk and head only as far
/// as its legs can compensate with the centre of mass staying above the same point of its feet.
///
/// Thread safety: the functions are immutable after construction; see DifferentiableFunction.
#pragma once

#include <array>
#include <memory>

#include "afford/cell/cell.hpp"
#include "afford/constraints/constraint.hpp"
#include "afford/model/center_of_mass.hpp"

namespace afford {

/// c(q) = frame(q)⁻¹ · com(q) − reference: the centre of mass of `selection` in the frame's
/// axes, from its origin (HPP's RelativeCom), minus a constant point. Output R^3 (x, y, z);
/// a frame on the universe gives the centre of mass in the world.
class RelativeCenterOfMass : public DifferentiableFunction {
 public:
  /// Precondition: `selection` was built for the model the function is evaluated on.
  RelativeCenterOfMass(std::string name, std::shared_ptr<const MassSelection> selection,
                       AttachedFrame frame, const Vector3& reference = Vector3::Zero());
  const MassSelection& selection() const { return *selection_; }
  const AttachedFrame& frame() const { return frame_; }
  const Vector3& reference() const { return reference_; }

 protected:
  void doValue(const Model& model, Data& data, const Vector& q, Vector& out) const override;
  void doJacobian(const Model& model, Data& data, const Vector& q, Matrix& J) const override;

 private:
  std::shared_ptr<const MassSelection> selection_;
  AttachedFrame frame_;
  Vector3 reference_;
};

/// What the balance constraints are built from.
struct StaticStabilityRequest {
  std::string prefix = "balance/";  ///< constraint names: prefix + "relative-com", ...
  std::shared_ptr<const MassSelection> centerOfMass;
  AttachedFrame leftFoot, rightFoot;
  /// Components of the centre of mass (in the left foot frame) that are kept: x, y, z.
  std::array<bool, 3> comMask{true, true, true};
};

/// The three constraints of HPP's createStaticStabilityConstraint, each EqualToZero (their
/// target is built in, so no solver takes it from another configuration): prefix
/// "relative-com" (the masked components of the centre of mass in the left foot frame at their
/// reference values), "pose-left-foot" and "pose-right-foot" (each foot's six DoF at its
/// reference pose in the world). Throws std::invalid_argument for a null selection, an
/// all-false mask, or feet on the universe (they cannot move, there is nothing to balance).
/// Precondition: reference.size() == model.nq.
ConstraintSet staticStability(const Model& model, const Vector& reference,
                              const StaticStabilityRequest& request);

/// A foot (or any frame) by name: a joint's frame when `name` is a joint (HPP names ankles by
/// their joint), else the frame (a link) of that name. Throws std::invalid_argument naming it.
AttachedFrame frameByJointOrLink(const Model& model, const std::string& name);

/// The constraints of `balance` (staticStability) on `model`, their targets from `reference`.
/// Throws std::invalid_argument naming the robot, foot or joint that is not in the model, a
/// foot that is not on the robot, and a robot (or centre-of-mass subtree) without inertials
/// (saying what to add to its URDF).
ConstraintSet balanceConstraints(const Model& model, const BalanceConstraint& balance,
                                 const Vector& reference);

}  // namespace afford
