#include "cell_validation.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "afford/io/import_error.hpp"
#include "afford/io/urdf.hpp"

namespace afford::storage::detail {
namespace {

std::string number(double v) {
  std::ostringstream os;
  os.precision(17);
  os << v;
  return os.str();
}

void expectFinite(double v, const std::string& what) {
  if (!std::isfinite(v)) throw std::invalid_argument(what + " is " + number(v) + ", not finite");
}

void expectFinite(const Vector3& v, const std::string& what) {
  for (int k = 0; k < 3; ++k) expectFinite(v[k], what + " component " + std::to_string(k));
}

// The tolerance of a stored rotation: poses are stored as their 12 doubles, so a rotation
// written by Afford is orthonormal to rounding.
constexpr double kRotationTolerance = 1e-6;

void expectPose(const SE3& pose, const std::string& what) {
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) expectFinite(pose.R(r, c), what + " rotation entry");
  expectFinite(pose.t, what + " translation");
  const double error = (pose.R.transpose() * pose.R - Eigen::Matrix3d::Identity()).norm();
  if (error > kRotationTolerance || pose.R.determinant() < 0.0)
    throw std::invalid_argument(what + " has a rotation that is not one (|RᵀR − I| = " +
                                number(error) + ", det " + number(pose.R.determinant()) + ")");
}

void expectClearance(double clearance, const std::string& what) {
  expectFinite(clearance, what + " clearance");
  if (clearance < 0.0)
    throw std::invalid_argument(what + " has the negative clearance " + number(clearance));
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
  const std::string who = "part '" + part.prefix + "'";
  expectPose(part.basePose, who + " base pose");
  expectEmbeddedMeshes(part, who);
  for (int k = 0; k < 3; ++k) {
    if (std::isnan(part.rootLower[k]) || std::isnan(part.rootUpper[k]))
      throw std::invalid_argument(who + " has a NaN root bound");
    if (part.rootLower[k] > part.rootUpper[k])
      throw std::invalid_argument(who + " root bounds cross on axis " + std::to_string(k) + " (" +
                                  number(part.rootLower[k]) + " > " + number(part.rootUpper[k]) +
                                  ")");
  }
  if (!part.annotations) return;
  for (const GripperAnnotation& g : part.annotations->grippers) {
    const std::string what = who + " gripper '" + g.name + "'";
    expectPose(g.position, what);
    expectClearance(g.clearance, what);
    for (const FingerJoint& f : g.fingers)
      if (!std::isfinite(f.open) || !std::isfinite(f.closed))
        throw std::invalid_argument(what + " finger joint '" + f.joint +
                                    "' has a value that is not finite");
  }
  for (const HandleAnnotation& h : part.annotations->handles) {
    const std::string what = who + " handle '" + h.name + "'";
    expectPose(h.position, what);
    expectClearance(h.clearance, what);
    expectFinite(h.approachingDirection, what + " approaching direction");
    if (h.approachingDirection.norm() == 0.0)
      throw std::invalid_argument(what + " has a zero approaching direction");
  }
  for (const ContactAnnotation& c : part.annotations->contacts) {
    const std::string what = who + " contact '" + c.name + "'";
    for (const Vector3& p : c.points) expectFinite(p, what + " point");
    for (std::size_t k = 0; k < c.polygons.size(); ++k) {
      const auto& polygon = c.polygons[k];
      if (polygon.size() < 3)
        throw std::invalid_argument(what + " polygon " + std::to_string(k) + " has " +
                                    std::to_string(polygon.size()) + " vertices, not at least 3");
      for (int v : polygon)
        if (v < 0 || std::size_t(v) >= c.points.size())
          throw std::invalid_argument(what + " polygon " + std::to_string(k) + " refers to point " +
                                      std::to_string(v) + " of " + std::to_string(c.points.size()));
    }
  }
}

}  // namespace

void validateStoredCell(const CellDescription& cell) {
  for (const CellPart& part : cell.parts) validatePart(part);
  for (const auto& [role, values] :
       {std::pair{"initial", &cell.initialJointValues}, std::pair{"goal", &cell.goalJointValues}})
    for (const auto& [joint, v] : *values)
      for (double x : v) expectFinite(x, std::string(role) + " value of joint '" + joint + "'");
  for (const auto& [name, weight] : cell.graphWeights) {
    expectFinite(weight, "weight of '" + name + "'");
    if (weight < 0.0)
      throw std::invalid_argument("weight of '" + name + "' is negative (" + number(weight) + ")");
  }
}

}  // namespace afford::storage::detail
