#include "afford/cell/cell.hpp"

#include <cmath>
#include <fstream>
#include <sstream>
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

void checkWithinLimits(const Model& model, JointIndex joint, const std::vector<double>& values,
                       const std::string& what) {
  Vector q = model.neutralConfiguration();
  setJointConfiguration(model, joint, values, q);
  const Joint& j = model.joints[joint];
  for (int k = j.idxQ; k < j.idxQ + j.nq; ++k)
    if (q[k] < model.lowerPositionLimit[k] - 1e-12 || q[k] > model.upperPositionLimit[k] + 1e-12) {
      std::ostringstream m;
      m << what << ": coordinate " << k - j.idxQ << " = " << q[k] << " of joint '" << j.name
        << "' is outside its limits [" << model.lowerPositionLimit[k] << ", "
        << model.upperPositionLimit[k] << "]; give a value within them";
      throw std::invalid_argument(m.str());
    }
}

void embedMeshes(ModelSource& source, const ImportOptions& options,
                 std::vector<std::string>* warnings) {
  ImportOptions scan = options;
  scan.embeddedMeshes = nullptr;
  scan.loadVisualMeshes = false;  // only the paths are needed here
  const RobotDescription robot =
      parseUrdfString(source.urdf, source.urdfName, source.baseDirectory, scan);
  std::map<std::string, std::string> meshes;
  auto take = [&](const std::vector<GeometryDescription>& geometries, bool collision) {
    for (const GeometryDescription& g : geometries) {
      const auto* m = std::get_if<MeshShape>(&g.shape);
      if (!m || meshes.count(m->uri)) continue;
      std::ifstream in(m->resolvedPath, std::ios::binary);
      if (!in) {
        const std::string message = "mesh '" + m->uri + "' of " + source.urdfName + " (" +
                                    m->resolvedPath + ") cannot be read";
        if (collision) throw ImportError(SourceLocation{source.urdfName, 0, ""}, message);
        if (warnings) warnings->push_back(message + "; the visual is dropped");
        continue;
      }
      std::ostringstream bytes;
      bytes << in.rdbuf();
      meshes[m->uri] = bytes.str();
    }
  };
  for (const LinkDescription& link : robot.links) {
    take(link.collisions, true);
    take(link.visuals, false);
  }
  source.meshes = std::move(meshes);
}

PartAnnotations annotationsOf(const CellPart& part) {
  if (part.annotations) return *part.annotations;
  PartAnnotations out;
  if (part.source.srdf.empty()) return out;
  SemanticDescription s = parseSrdfString(part.source.srdf, part.source.srdfName);
  out.grippers = std::move(s.grippers);
  out.handles = std::move(s.handles);
  out.contacts = std::move(s.contacts);
  return out;
}

Cell buildCell(const CellDescription& cell, const ImportOptions& options) {
  ModelBuilder builder;
  for (const CellPart& part : cell.parts) {
    ImportOptions partOptions = options;
    if (!part.source.meshes.empty()) partOptions.embeddedMeshes = &part.source.meshes;
    const RobotDescription robot = parseUrdfString(part.source.urdf, part.source.urdfName,
                                                   part.source.baseDirectory, partOptions);
    SemanticDescription semantics;
    const bool hasSrdf = !part.source.srdf.empty() || part.annotations.has_value();
    if (!part.source.srdf.empty())
      semantics = parseSrdfString(part.source.srdf, part.source.srdfName);
    if (part.annotations) {
      semantics.grippers = part.annotations->grippers;
      semantics.handles = part.annotations->handles;
      semantics.contacts = part.annotations->contacts;
      if (semantics.robotName.empty()) semantics.robotName = robot.name;
    }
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
