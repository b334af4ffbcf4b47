#include "afford/cell/cell.hpp"

#include <cmath>
#include <stdexcept>

#include "afford/io/srdf.hpp"
#include "afford/io/urdf.hpp"
#include "afford/model/builder.hpp"

namespace afford {

void setJointConfiguration(const Model& model, JointIndex joint, const std::vector<double>& values,
                           Vector& q) {
  const Joint& j = model.joints.at(joint);
  auto expect = [&](std::size_t n, const char* layout) {
    if (values.size() != n)
      throw std::invalid_argument("joint '" + j.name + "' takes " + std::to_string(n) +
                                  " value(s) (" + layout + "), got " +
                                  std::to_string(values.size()));
  };
  for (double v : values)
    if (!std::isfinite(v))
      throw std::invalid_argument("joint '" + j.name + "': value " + std::to_string(v) +
                                  " is not a finite number");
  if (j.mimicMaster >= 0)
    throw std::invalid_argument("joint '" + j.name + "' mimics '" +
                                model.joints[j.mimicMaster].name + "'; set that joint instead");
  const int i = j.idxQ;
  switch (j.type) {
    case JointType::Revolute:
    case JointType::Prismatic:
      expect(1, "position");
      q[i] = values[0];
      break;
    case JointType::Continuous:
      expect(1, "angle");
      q[i] = std::cos(values[0]);
      q[i + 1] = std::sin(values[0]);
      break;
    case JointType::Planar:
      expect(3, "x y theta");
      q[i] = values[0];
      q[i + 1] = values[1];
      q[i + 2] = std::cos(values[2]);
      q[i + 3] = std::sin(values[2]);
      break;
    case JointType::Floating: {
      expect(7, "x y z qx qy qz qw");
      Eigen::Vector4d quat(values[3], values[4], values[5], values[6]);
      if (quat.norm() < 1e-9)
        throw std::invalid_argument("joint '" + j.name + "': the quaternion is zero");
      quat.normalize();
      for (int k = 0; k < 3; ++k) q[i + k] = values[k];
      for (int k = 0; k < 4; ++k) q[i + 3 + k] = quat[k];
      break;
    }
    case JointType::Fixed:
      throw std::invalid_argument("joint '" + j.name + "' is fixed and takes no value");
  }
}

Cell buildCell(const CellDescription& cell, const ImportOptions& options) {
  ModelBuilder builder;
  for (const CellPart& part : cell.parts) {
    const RobotDescription robot =
        parseUrdfString(part.source.urdf, part.source.urdfName, part.source.baseDirectory, options);
    SemanticDescription semantics;
    const bool hasSrdf = !part.source.srdf.empty();
    if (hasSrdf) semantics = parseSrdfString(part.source.srdf, part.source.srdfName);
    PartOptions po;
    po.kind = part.kind;
    po.rootJoint = part.rootJoint;
    po.basePose = part.basePose;
    po.rootLower = part.rootLower;
    po.rootUpper = part.rootUpper;
    builder.add(part.prefix, robot, hasSrdf ? &semantics : nullptr, po);
  }
  Cell out;
  out.model = builder.build();
  out.initialConfiguration = out.model->neutralConfiguration();
  for (const auto& [name, values] : cell.initialJointValues) {
    const auto joint = out.model->findJoint(name);
    if (!joint)
      throw std::invalid_argument("cell '" + cell.name + "': initial value for unknown joint '" +
                                  name + "'");
    setJointConfiguration(*out.model, *joint, values, out.initialConfiguration);
  }
  return out;
}

}  // namespace afford
