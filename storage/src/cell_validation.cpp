#include "cell_validation.hpp"

#include <cmath>
#include <stdexcept>

#include "afford/io/import_error.hpp"
#include "afford/io/urdf.hpp"
#include "afford/io/value_check.hpp"

namespace afford::storage::detail {
namespace {

// Each check is the one an import applies (afford/io/value_check.hpp), its message prefixed
// with where the value sits in the project.
void expect(const std::optional<std::string>& problem, const std::string& what) {
  if (problem) throw std::invalid_argument(what + " " + *problem);
}

void expectName(const std::string& name, const std::string& what) {
  if (const auto problem = io::nameProblem(name))
    throw std::invalid_argument(what + " '" + io::printableName(name) + "' holds " + *problem);
}

// A part whose sources name mesh files but embeds none would have buildCell read them from the
// file system (ModelSource::meshes empty): parse it with an empty embedded set, which reads
// nothing and refuses every mesh reference.
void expectEmbeddedMeshes(const CellPart& part, const std::string& who) {
  if (!part.source.meshes.empty()) return;  // buildCell then reads only from them
  const std::map<std::string, std::string> none;
  ImportOptions options;
  options.useRosPackagePath = false;
  options.loadVisualMeshes = true;
  options.embeddedMeshes = &none;
  RobotDescription robot;
  try {
    robot = parseUrdfString(part.source.urdf, part.source.urdfName, "", options);
  } catch (const ImportError& e) {
    throw std::invalid_argument(who + ": " + e.what() +
                                " (its mesh bytes are not embedded in the project; import the "
                                "model again)");
  }
  for (const std::string& w : robot.warnings)
    if (w.find("not stored with the model") != std::string::npos)
      throw std::invalid_argument(who + ": " + w +
                                  " (its mesh bytes are not embedded in the project; import the "
                                  "model again)");
}

void validatePart(const CellPart& part) {
  expectName(part.prefix, "a part name");
  const std::string who = "part '" + part.prefix + "'";
  expect(io::poseProblem(part.basePose), who + " base pose");
  expectEmbeddedMeshes(part, who);
  expect(io::boundsProblem(part.rootLower, part.rootUpper), who + " root bounds:");
  if (!part.annotations) return;
  for (const GripperAnnotation& g : part.annotations->grippers) {
    expectName(g.name, who + " gripper name");
    const std::string what = who + " gripper '" + g.name + "'";
    expect(io::poseProblem(g.position), what + " pose");
    expect(io::clearanceProblem(g.clearance), what + ":");
    for (const FingerJoint& f : g.fingers)
      if (!std::isfinite(f.open) || !std::isfinite(f.closed))
        throw std::invalid_argument(what + " finger joint '" + f.joint +
                                    "' has a value that is not finite");
  }
  for (const HandleAnnotation& h : part.annotations->handles) {
    expectName(h.name, who + " handle name");
    const std::string what = who + " handle '" + h.name + "'";
    expect(io::poseProblem(h.position), what + " pose");
    expect(io::clearanceProblem(h.clearance), what + ":");
    expect(io::directionProblem(h.approachingDirection, "approaching direction"), what);
  }
  for (const ContactAnnotation& c : part.annotations->contacts) {
    expectName(c.name, who + " contact name");
    const std::string what = who + " contact '" + c.name + "'";
    for (std::size_t k = 0; k < c.points.size(); ++k)
      for (int axis = 0; axis < 3; ++axis)
        expect(io::finiteProblem(c.points[k][axis]), what + " point " + std::to_string(k));
    for (std::size_t k = 0; k < c.polygons.size(); ++k)
      expect(io::polygonProblem(c.polygons[k], c.points.size()),
             what + " polygon " + std::to_string(k) + ":");
  }
}

}  // namespace

void validateStoredCell(const CellDescription& cell) {
  for (const CellPart& part : cell.parts) validatePart(part);
  for (const auto& [role, values] :
       {std::pair{"initial", &cell.initialJointValues}, std::pair{"goal", &cell.goalJointValues}})
    for (const auto& [joint, v] : *values) {
      expectName(joint, std::string("a joint of the ") + role + " values");
      for (double x : v)
        expect(io::finiteProblem(x), std::string(role) + " value of joint '" + joint + "'");
    }
  for (const auto& [name, weight] : cell.graphWeights) {
    expectName(name, "a graph weight's name");
    expect(io::weightProblem(weight), "graph weight of '" + name + "':");
  }
  for (const JointLimitOverride& l : cell.task.jointLimits) {
    expectName(l.joint, "a joint of the joint limits");
    for (const auto* values : {&l.lower, &l.upper, &l.velocity, &l.acceleration})
      for (double x : *values) expect(io::finiteProblem(x), "joint limit of '" + l.joint + "'");
  }
  expect(io::scalingProblem(cell.task.velocityScaling, "the velocity scaling"), "task:");
  expect(io::scalingProblem(cell.task.accelerationScaling, "the acceleration scaling"), "task:");
}

}  // namespace afford::storage::detail
