#include "afford/model/center_of_mass.hpp"

#include <cassert>
#include <stdexcept>

namespace afford {

MassSelection::MassSelection(const Model& model, const std::vector<char>& selectedBodies,
                             std::string description)
    : mass_(model.joints.size(), 0.0),
      moment_(model.joints.size(), Vector3::Zero()),
      description_(std::move(description)) {
  for (const LinkInertial& in : model.inertials) {
    if (!selectedBodies[static_cast<std::size_t>(in.body)]) continue;
    const Frame& body = model.frames[in.body];
    mass_[body.parentJoint] += in.mass;
    moment_[body.parentJoint] += in.mass * (body.placement.act(in.centerOfMass));
    totalMass_ += in.mass;
  }
  for (JointIndex j = 0; j < static_cast<JointIndex>(mass_.size()); ++j)
    if (mass_[j] > 0.0) joints_.push_back(j);
}

MassSelection MassSelection::ofPart(const Model& model, int part) {
  if (part < 0 || part >= static_cast<int>(model.parts.size()))
    throw std::invalid_argument("centre of mass: no part " + std::to_string(part));
  std::vector<char> selected(model.frames.size(), 0);
  for (FrameIndex b : model.parts[part].bodies) selected[b] = 1;
  const std::string& prefix = model.parts[part].prefix;
  MassSelection s(model, selected, "the links of '" + prefix + "'");
  if (!(s.totalMass_ > 0.0))
    throw std::invalid_argument("'" + prefix + "' (" + model.parts[part].sourcePath +
                                ") has no link with a mass: its centre of mass is undefined; add "
                                "<inertial> elements with <mass> and <origin> to its URDF links");
  return s;
}

MassSelection MassSelection::ofSubtrees(const Model& model, const std::vector<JointIndex>& roots) {
  if (roots.empty()) throw std::invalid_argument("centre of mass: no joint given");
  std::string names;
  for (JointIndex r : roots) {
    if (r <= 0 || r >= static_cast<JointIndex>(model.joints.size()))
      throw std::invalid_argument("centre of mass: joint index " + std::to_string(r) +
                                  " is not a movable joint of the model");
    names += (names.empty() ? "'" : ", '") + model.joints[r].name + "'";
  }
  std::vector<char> selected(model.frames.size(), 0);
  for (FrameIndex f = 0; f < static_cast<FrameIndex>(model.frames.size()); ++f) {
    if (model.frames[f].type != FrameType::Body) continue;
    for (JointIndex r : roots)
      if (model.supports(r, model.frames[f].parentJoint)) selected[f] = 1;
  }
  MassSelection s(model, selected, "the subtree of " + names);
  if (!(s.totalMass_ > 0.0))
    throw std::invalid_argument("centre of mass of the subtree of " + names +
                                ": no link there has a mass; add <inertial> elements with <mass> "
                                "to the URDF links it moves");
  return s;
}

Vector3 centerOfMass(const Model& model, const Data& data, const MassSelection& selection) {
  assert(selection.jointMass().size() == model.joints.size());
  (void)model;
  Vector3 moment = Vector3::Zero();
  for (JointIndex j : selection.joints()) {
    const SE3& M = data.oMi[j];
    moment += M.R * selection.jointMoment()[j] + selection.jointMass()[j] * M.t;
  }
  return moment / selection.totalMass();
}

Vector3 centerOfMassJacobian(const Model& model, Data& data, const MassSelection& selection,
                             Matrix3X& J) {
  const auto n = static_cast<JointIndex>(model.joints.size());
  assert(static_cast<JointIndex>(selection.jointMass().size()) == n);
  J.setZero(3, model.nv);
  // Subtree sums, children before parents (a parent's index is below its children's).
  for (JointIndex j = 0; j < n; ++j) {
    const SE3& M = data.oMi[j];
    data.subtreeMass[j] = selection.jointMass()[j];
    data.subtreeMoment[j] = M.R * selection.jointMoment()[j] + selection.jointMass()[j] * M.t;
  }
  for (JointIndex j = n - 1; j > 0; --j) {
    const JointIndex parent = model.joints[j].parent;
    data.subtreeMass[parent] += data.subtreeMass[j];
    data.subtreeMoment[parent] += data.subtreeMoment[j];
  }
  const double inverseMass = 1.0 / selection.totalMass();
  for (JointIndex j = 1; j < n; ++j) {
    const double m = data.subtreeMass[j];
    if (m == 0.0) continue;
    const Joint& jt = model.joints[j];
    const SE3& M = data.oMi[j];
    int col = jt.idxV;
    double scale = inverseMass;
    if (jt.mimicMaster >= 0) {
      col = model.joints[jt.mimicMaster].idxV;
      scale *= jt.mimicMultiplier;
    }
    // The subtree's first moment about the joint origin, divided by the total mass: each
    // rotation about the joint moves the centre of mass by w x lever.
    const Vector3 lever = scale * (data.subtreeMoment[j] - m * M.t);
    switch (jt.type) {
      case JointType::Revolute:
      case JointType::Continuous:
        J.col(col) += (M.R * jt.axis).cross(lever);
        break;
      case JointType::Prismatic:
        J.col(col) += scale * m * (M.R * jt.axis);
        break;
      case JointType::Planar:
        J.col(col) += scale * m * M.R.col(0);
        J.col(col + 1) += scale * m * M.R.col(1);
        J.col(col + 2) += M.R.col(2).cross(lever);
        break;
      case JointType::Floating:
        J.block<3, 3>(0, col) += scale * m * M.R;
        J.block<3, 3>(0, col + 3) -= skew(lever) * M.R;
        break;
      case JointType::Fixed:
        break;
    }
  }
  return data.subtreeMoment[0] * inverseMass;
}

}  // namespace afford
