#include "afford/cell/cell.hpp"

#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "afford/io/input_limits.hpp"
#include "afford/io/srdf.hpp"
#include "afford/io/srdf_writer.hpp"
#include "afford/io/urdf.hpp"
#include "afford/model/builder.hpp"
#include "afford/model/finger_joints.hpp"

namespace afford {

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
      try {
        meshes[m->uri] = readInputFile(m->resolvedPath, "mesh");
      } catch (const ImportError& e) {
        const std::string message =
            "mesh '" + m->uri + "' of " + source.urdfName + ": " + e.message();
        if (collision) throw ImportError(SourceLocation{source.urdfName, 0, ""}, message);
        if (warnings) warnings->push_back(message + "; the visual is dropped");
      }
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
  if (part.kind == PartKind::Robot && !s.grippers.empty()) {
    ImportOptions scan;  // only the kinematic tree is needed
    scan.loadVisualMeshes = false;
    if (!part.source.meshes.empty()) scan.embeddedMeshes = &part.source.meshes;
    completeFingerJoints(
        parseUrdfString(part.source.urdf, part.source.urdfName, part.source.baseDirectory, scan),
        s);
  }
  out.grippers = std::move(s.grippers);
  out.handles = std::move(s.handles);
  out.contacts = std::move(s.contacts);
  return out;
}

std::string writePartSrdf(const CellPart& part) {
  const PartAnnotations annotations = annotationsOf(part);  // also checks the SRDF
  return writeAnnotatedSrdf(part.source.srdf, part.source.srdfName, part.source.urdf,
                            part.source.urdfName, annotations);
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
    if (!part.source.srdf.empty()) {
      semantics = parseSrdfString(part.source.srdf, part.source.srdfName);
      if (part.kind == PartKind::Robot) completeFingerJoints(robot, semantics);
    }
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
  if (!cell.task.jointLimits.empty()) {
    auto limited = std::make_shared<Model>(*out.model);
    applyJointLimits(*limited, cell.task.jointLimits);
    out.model = std::move(limited);
  }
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
