#include "afford/constraints/balance.hpp"

#include <stdexcept>

namespace afford {

RelativeCenterOfMass::RelativeCenterOfMass(std::string name,
                                           std::shared_ptr<const MassSelection> selection,
                                           AttachedFrame frame, const Vector3& reference)
    : DifferentiableFunction(std::move(name), OutputSpace::Rn(3)),
      selection_(std::move(selection)),
      frame_(frame),
      reference_(reference) {
  if (!selection_)
    throw std::invalid_argument("RelativeCenterOfMass '" + this->name() + "': no mass selection");
}

void RelativeCenterOfMass::doValue(const Model& model, Data& data, const Vector& q,
                                   Vector& out) const {
  (void)q;
  const SE3 oMf = data.oMi[frame_.joint] * frame_.placement;
  out = oMf.actInv(centerOfMass(model, data, *selection_)) - reference_;
}

void RelativeCenterOfMass::doJacobian(const Model& model, Data& data, const Vector& q,
                                      Matrix& J) const {
  (void)q;
  const Vector3 com = centerOfMassJacobian(model, data, *selection_, data.Jcom);
  const SE3 oMf = data.oMi[frame_.joint] * frame_.placement;
  if (frame_.joint == 0) {
    J = oMf.R.transpose() * data.Jcom;
    return;
  }
  // c = Rᵀ (x − p): dc = Rᵀ (dx − dp + (x − p) × ω), ω and dp from the frame's Jacobian.
  computeJointPointJacobian(model, data, frame_.joint, frame_.placement,
                            ReferenceFrame::LocalWorldAligned, data.Jworld);
  J = oMf.R.transpose() *
      (data.Jcom - data.Jworld.topRows<3>() + skew(com - oMf.t) * data.Jworld.bottomRows<3>());
}

AttachedFrame frameByJointOrLink(const Model& model, const std::string& name) {
  if (const auto j = model.findJoint(name)) return AttachedFrame{*j, SE3()};
  if (const auto f = model.findFrame(name)) return AttachedFrame::of(model, *f);
  throw std::invalid_argument("'" + name + "' is neither a joint nor a link of the model");
}

ConstraintSet staticStability(const Model& model, const Vector& reference,
                              const StaticStabilityRequest& request) {
  if (!request.centerOfMass) throw std::invalid_argument("balance: no centre-of-mass selection");
  if (!request.comMask[0] && !request.comMask[1] && !request.comMask[2])
    throw std::invalid_argument("balance: the centre-of-mass mask keeps no component");
  if (request.leftFoot.joint == 0 || request.rightFoot.joint == 0)
    throw std::invalid_argument(
        "balance: a foot is fixed to the world; name the ankle joints (or foot links) of a "
        "robot with a free-flying root");
  Data data(model);
  forwardKinematics(model, data, reference);
  const SE3 left = data.oMi[request.leftFoot.joint] * request.leftFoot.placement;
  const SE3 right = data.oMi[request.rightFoot.joint] * request.rightFoot.placement;
  const Vector3 comInLeft = left.actInv(centerOfMass(model, data, *request.centerOfMass));

  ConstraintSet set;
  std::vector<int> rows;
  for (int k = 0; k < 3; ++k)
    if (request.comMask[k]) rows.push_back(k);
  set.add(std::make_shared<const ImplicitConstraint>(
      std::make_shared<const RelativeCenterOfMass>(
          request.prefix + "relative-com", request.centerOfMass, request.leftFoot, comInLeft),
      rows, std::vector<Comparison>{Comparison::EqualToZero}));
  const auto footPose = [&](const char* name, const AttachedFrame& foot, const SE3& pose) {
    set.add(std::make_shared<const ImplicitConstraint>(
        std::make_shared<const RelativeTransformation>(request.prefix + name,
                                                       AttachedFrame{0, pose}, foot),
        Comparison::EqualToZero));
  };
  footPose("pose-left-foot", request.leftFoot, left);
  footPose("pose-right-foot", request.rightFoot, right);
  return set;
}

ConstraintSet balanceConstraints(const Model& model, const BalanceConstraint& balance,
                                 const Vector& reference) {
  const std::string what = "balance of '" + balance.robot + "'";
  int part = -1;
  for (int p = 0; p < static_cast<int>(model.parts.size()); ++p)
    if (model.parts[p].prefix == balance.robot) part = p;
  if (part < 0) throw std::invalid_argument(what + ": no part named '" + balance.robot + "'");
  if (model.parts[part].kind != PartKind::Robot)
    throw std::invalid_argument(what + ": '" + balance.robot + "' is an " +
                                toString(model.parts[part].kind) + ", not a robot");
  StaticStabilityRequest request;
  request.prefix = balance.robot + "/balance/";
  request.comMask = balance.comMask;
  const auto foot = [&](const std::string& name, const char* side) {
    AttachedFrame f;
    try {
      f = frameByJointOrLink(model, name);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(what + ": " + side + " foot " + e.what());
    }
    if (model.joints[f.joint].part != part)
      throw std::invalid_argument(what + ": " + side + " foot '" + name +
                                  "' is not moved by a joint of '" + balance.robot + "'");
    return f;
  };
  request.leftFoot = foot(balance.leftFoot, "left");
  request.rightFoot = foot(balance.rightFoot, "right");
  try {
    if (balance.comOf.empty()) {
      request.centerOfMass =
          std::make_shared<const MassSelection>(MassSelection::ofPart(model, part));
    } else {
      std::vector<JointIndex> roots;
      for (const std::string& name : balance.comOf) {
        const auto j = model.findJoint(name);
        if (!j) throw std::invalid_argument("centre of mass: no joint '" + name + "'");
        roots.push_back(*j);
      }
      request.centerOfMass =
          std::make_shared<const MassSelection>(MassSelection::ofSubtrees(model, roots));
    }
    return staticStability(model, reference, request);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(what + ": " + e.what());
  }
}

}  // namespace afford
