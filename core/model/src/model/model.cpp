#include "afford/model/model.hpp"

#include <sstream>
#include <stdexcept>

namespace afford {

const char* toString(JointType type) {
  switch (type) {
    case JointType::Fixed:
      return "fixed";
    case JointType::Revolute:
      return "revolute";
    case JointType::Continuous:
      return "continuous";
    case JointType::Prismatic:
      return "prismatic";
    case JointType::Planar:
      return "planar";
    case JointType::Floating:
      return "floating";
  }
  return "?";
}

const char* toString(PartKind kind) {
  switch (kind) {
    case PartKind::Robot:
      return "robot";
    case PartKind::Object:
      return "object";
    case PartKind::Environment:
      return "environment";
  }
  return "?";
}

const LinkDescription* RobotDescription::findLink(const std::string& n) const {
  for (const auto& l : links)
    if (l.name == n) return &l;
  return nullptr;
}

const JointDescription* RobotDescription::findJoint(const std::string& n) const {
  for (const auto& j : joints)
    if (j.name == n) return &j;
  return nullptr;
}

DofMask HandleAnnotation::complement() const {
  if (maskComplement) return *maskComplement;
  DofMask c;
  for (int i = 0; i < 6; ++i) c[i] = !mask[i];
  return c;
}

JointIndex Model::jointIndex(const std::string& name) const {
  auto it = jointByName.find(name);
  if (it == jointByName.end()) throw std::out_of_range("no joint named '" + name + "'");
  return it->second;
}

FrameIndex Model::frameIndex(const std::string& name) const {
  auto it = frameByName.find(name);
  if (it == frameByName.end()) throw std::out_of_range("no frame named '" + name + "'");
  return it->second;
}

std::optional<JointIndex> Model::findJoint(const std::string& name) const {
  auto it = jointByName.find(name);
  if (it == jointByName.end()) return std::nullopt;
  return it->second;
}

std::optional<FrameIndex> Model::findFrame(const std::string& name) const {
  auto it = frameByName.find(name);
  if (it == frameByName.end()) return std::nullopt;
  return it->second;
}

bool Model::supports(JointIndex ancestor, JointIndex joint) const {
  for (JointIndex j = joint; j >= 0; j = joints[j].parent)
    if (j == ancestor) return true;
  return false;
}

Vector Model::neutralConfiguration() const {
  Vector q = Vector::Zero(nq);
  for (const Joint& j : joints) {
    if (j.nq == 0) continue;
    if (j.type == JointType::Continuous) q[j.idxQ] = 1.0;
    if (j.type == JointType::Planar) q[j.idxQ + 2] = 1.0;
    if (j.type == JointType::Floating) q[j.idxQ + 6] = 1.0;
    // Bounded 1-DoF joints whose range excludes zero start at the nearest bound.
    if (j.type == JointType::Revolute || j.type == JointType::Prismatic) {
      q[j.idxQ] = std::clamp(0.0, lowerPositionLimit[j.idxQ], upperPositionLimit[j.idxQ]);
    }
  }
  return q;
}

std::string Model::describeQIndex(int i) const {
  if (i < 0 || i >= nq) return "out of range";
  const Joint& j = joints[jointOfQ[i]];
  const int k = i - j.idxQ;
  static const char* floating[] = {"x", "y", "z", "qx", "qy", "qz", "qw"};
  static const char* planar[] = {"x", "y", "cos", "sin"};
  static const char* continuous[] = {"cos", "sin"};
  std::ostringstream os;
  os << "joint '" << j.name << "'";
  if (j.type == JointType::Floating) os << " " << floating[k];
  if (j.type == JointType::Planar) os << " " << planar[k];
  if (j.type == JointType::Continuous) os << " " << continuous[k];
  return os.str();
}

Data::Data(const Model& model)
    : oMi(model.joints.size()),
      oMf(model.frames.size()),
      Jworld(6, model.nv),
      subtreeMass(model.joints.size(), 0.0),
      subtreeMoment(model.joints.size(), Vector3::Zero()),
      Jcom(3, model.nv) {}

}  // namespace afford
