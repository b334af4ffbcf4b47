// The task's joint limit overrides written into the model's limits (cell.hpp, applyJointLimits).
#include <cmath>
#include <set>
#include <sstream>
#include <stdexcept>

#include "afford/cell/cell.hpp"
#include "afford/io/yaml_reader.hpp"

namespace afford {
namespace {

std::string number(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

[[noreturn]] void refuse(const std::string& joint, const std::string& message) {
  throw std::invalid_argument("joint limits of '" + joint + "': " + message);
}

JointIndex overriddenJoint(const Model& model, const std::string& name) {
  if (const auto j = model.findJoint(name)) return *j;
  std::vector<std::string> movable;
  for (const Joint& j : model.joints)
    if (j.nq > 0) movable.push_back(j.name);
  const std::string closest = closestName(name, movable, 4);
  refuse(name, "the cell has no such joint" +
                   (closest.empty() ? std::string() : " (did you mean '" + closest + "'?)") +
                   "; joints are named part/joint");
}

void checkFinite(const std::string& joint, const std::vector<double>& values, const char* what) {
  for (std::size_t k = 0; k < values.size(); ++k)
    if (!std::isfinite(values[k]))
      refuse(joint, std::string(what) + "[" + std::to_string(k) + "] = " + number(values[k]) +
                        " is not a finite number");
}

/// The position bounds of a revolute or prismatic joint, narrowed.
void overridePosition(Vector& lowerLimit, Vector& upperLimit, const Joint& j,
                      const JointLimitOverride& o) {
  if (o.lower.empty() && o.upper.empty()) return;
  if (j.type == JointType::Planar || j.type == JointType::Floating)
    refuse(o.joint,
           "a free root's translation bounds are its part's (the scene file's 'bounds', or "
           "'afford edit set-joint-limits' on the root joint), not an override");
  if (j.type != JointType::Revolute && j.type != JointType::Prismatic)
    refuse(o.joint, std::string("a ") + toString(j.type) +
                        " joint has no position bounds to override; only its velocity and "
                        "acceleration limits can be given");
  if (o.lower.size() != 1 || o.upper.size() != 1)
    refuse(o.joint, "give one lower and one upper bound (got " + std::to_string(o.lower.size()) +
                        " and " + std::to_string(o.upper.size()) + ")");
  checkFinite(o.joint, o.lower, "lower");
  checkFinite(o.joint, o.upper, "upper");
  const double lower = o.lower[0], upper = o.upper[0];
  if (lower > upper)
    refuse(o.joint, "coordinate 0: lower " + number(lower) + " is above upper " + number(upper) +
                        "; swap them");
  const int k = j.idxQ;
  if (lower < lowerLimit[k] || upper > upperLimit[k])
    refuse(o.joint, "coordinate 0: [" + number(lower) + ", " + number(upper) +
                        "] is wider than the URDF's limits [" + number(lowerLimit[k]) + ", " +
                        number(upperLimit[k]) + "]; overrides may only narrow them");
  lowerLimit[k] = lower;
  upperLimit[k] = upper;
}

/// Velocity or acceleration limits (one value per velocity coordinate, or one for all).
void overrideRate(Vector& limits, const Joint& j, const std::string& joint,
                  const std::vector<double>& values, const char* what) {
  if (values.empty()) return;
  if (values.size() != 1 && int(values.size()) != j.nv)
    refuse(joint, std::string("give one ") + what +
                      " for the joint or one per velocity "
                      "coordinate (" +
                      std::to_string(j.nv) + "), got " + std::to_string(values.size()));
  checkFinite(joint, values, what);
  for (int c = 0; c < j.nv; ++c) {
    const double v = values.size() == 1 ? values[0] : values[c];
    const double urdf = limits[j.idxV + c];
    if (!(v > 0))
      refuse(joint, std::string(what) + " of velocity coordinate " + std::to_string(c) + " = " +
                        number(v) + " must be > 0");
    // A URDF limit that is not positive or not finite means none was given.
    if (urdf > 0 && std::isfinite(urdf) && v > urdf)
      refuse(joint, std::string(what) + " of velocity coordinate " + std::to_string(c) + " = " +
                        number(v) + " is above the URDF's " + number(urdf) +
                        "; overrides may only narrow it");
    limits[j.idxV + c] = v;
  }
}

}  // namespace

void applyJointLimits(Model& model, const std::vector<JointLimitOverride>& overrides) {
  if (overrides.empty()) return;
  // Written back only when every override is valid.
  Vector lower = model.lowerPositionLimit, upper = model.upperPositionLimit;
  Vector velocity = model.velocityLimit, acceleration = model.accelerationLimit;
  std::set<std::string> seen;
  for (const JointLimitOverride& o : overrides) {
    const Joint& j = model.joints[overriddenJoint(model, o.joint)];
    if (!seen.insert(o.joint).second) refuse(o.joint, "given twice; give one override per joint");
    if (j.nq == 0)
      refuse(o.joint, "a mimic joint follows its master; override the master's limits instead");
    overridePosition(lower, upper, j, o);
    overrideRate(velocity, j, o.joint, o.velocity, "velocity");
    overrideRate(acceleration, j, o.joint, o.acceleration, "acceleration");
  }
  model.lowerPositionLimit = std::move(lower);
  model.upperPositionLimit = std::move(upper);
  model.velocityLimit = std::move(velocity);
  model.accelerationLimit = std::move(acceleration);
}

}  // namespace afford
