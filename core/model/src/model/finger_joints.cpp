#include "afford/model/finger_joints.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>

namespace afford {

namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

bool isFingerType(const JointDescription& j) {
  return (j.type == JointType::Revolute || j.type == JointType::Prismatic) && !j.mimic;
}

std::string lowered(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

/// The links and joint names of a group with its chains and subgroups (MoveIt's rules: a link
/// brings its parent joint, a joint its child link, a chain every link and joint on it).
struct GroupContent {
  std::set<std::string> links, joints;
};

class GroupResolver {
 public:
  GroupResolver(const RobotDescription& robot, const SemanticDescription& semantics)
      : robot_(robot), semantics_(semantics) {
    for (const JointDescription& j : robot.joints) parentJointOf_[j.childLink] = &j;
  }

  GroupContent resolve(const std::string& name) const {
    GroupContent out;
    std::set<std::string> visiting;
    add(name, out, visiting);
    return out;
  }

 private:
  void add(const std::string& name, GroupContent& out, std::set<std::string>& visiting) const {
    if (!visiting.insert(name).second) return;  // a group that includes itself
    for (const GroupDescription& g : semantics_.groups) {
      if (g.name != name) continue;
      for (const std::string& l : g.links) {
        out.links.insert(l);
        if (const auto it = parentJointOf_.find(l); it != parentJointOf_.end())
          out.joints.insert(it->second->name);
      }
      for (const std::string& j : g.joints) {
        out.joints.insert(j);
        if (const JointDescription* d = robot_.findJoint(j)) out.links.insert(d->childLink);
      }
      for (const auto& [base, tip] : g.chains)
        for (std::string l = tip; !l.empty() && l != base;) {
          out.links.insert(l);
          const auto it = parentJointOf_.find(l);
          if (it == parentJointOf_.end()) break;
          out.joints.insert(it->second->name);
          l = it->second->parentLink;
        }
      for (const std::string& sub : g.subgroups) add(sub, out, visiting);
    }
  }

  const RobotDescription& robot_;
  const SemanticDescription& semantics_;
  std::map<std::string, const JointDescription*> parentJointOf_;
};

}  // namespace

std::vector<FingerJoint> fingerJointsOf(const RobotDescription& robot,
                                        const SemanticDescription& semantics,
                                        const std::string& link) {
  if (!robot.findLink(link) || link == robot.rootLink) return {};
  std::map<std::string, const JointDescription*> parentJointOf;
  std::multimap<std::string, const JointDescription*> childJoints;
  for (const JointDescription& j : robot.joints) {
    parentJointOf[j.childLink] = &j;
    childJoints.emplace(j.parentLink, &j);
  }
  std::string body = link;
  std::set<std::string> rigid{link};  // the links fixed to `link`, up to the hand body
  for (auto it = parentJointOf.find(body);
       it != parentJointOf.end() && it->second->type == JointType::Fixed;
       it = parentJointOf.find(body)) {
    body = it->second->parentLink;
    rigid.insert(body);
  }
  if (body == robot.rootLink && link != body) body = link;  // a frame fixed to the base

  std::vector<const JointDescription*> candidates;  // in URDF order, for stable output
  std::set<std::string> below;
  std::function<void(const std::string&)> walk = [&](const std::string& l) {
    const auto [b, e] = childJoints.equal_range(l);
    for (auto it = b; it != e; ++it) {
      below.insert(it->second->name);
      walk(it->second->childLink);
    }
  };
  walk(body);
  for (const JointDescription& j : robot.joints)
    if (below.count(j.name) && isFingerType(j)) candidates.push_back(&j);

  const GroupResolver groups(robot, semantics);
  for (const EndEffectorDescription& ee : semantics.endEffectors) {
    const GroupContent g = groups.resolve(ee.group);
    if (!g.links.count(link) && !rigid.count(ee.parentLink)) continue;
    std::vector<const JointDescription*> shared;
    for (const JointDescription* j : candidates)
      if (g.joints.count(j->name)) shared.push_back(j);
    if (!shared.empty()) {
      candidates = std::move(shared);
      break;
    }
  }

  std::vector<FingerJoint> out;
  for (const JointDescription* j : candidates) {
    FingerJoint f;
    f.joint = j->name;
    const double lower = j->limits.lower.empty() ? 0.0 : j->limits.lower[0];
    const double upper = j->limits.upper.empty() ? 0.0 : j->limits.upper[0];
    const bool lowerCloses = std::abs(lower) <= std::abs(upper);
    f.closed = std::isfinite(lowerCloses ? lower : upper) ? (lowerCloses ? lower : upper) : 0.0;
    f.open = std::isfinite(lowerCloses ? upper : lower) ? (lowerCloses ? upper : lower) : 0.0;
    for (const GroupStateDescription& s : semantics.groupStates) {
      const std::string name = lowered(s.name);
      const bool opens = name.find("open") != std::string::npos;
      const bool closes = name.find("clos") != std::string::npos;
      if (opens == closes) continue;
      for (const auto& [joint, values] : s.jointValues)
        if (joint == j->name && values.size() == 1) (opens ? f.open : f.closed) = values[0];
    }
    out.push_back(f);
  }
  return out;
}

void checkFingerJoint(const RobotDescription& robot, const FingerJoint& finger,
                      const std::string& who) {
  const JointDescription* j = robot.findJoint(finger.joint);
  if (!j || !isFingerType(*j)) {
    std::string names;
    for (const JointDescription& d : robot.joints)
      if (isFingerType(d)) names += (names.empty() ? "" : ", ") + d.name;
    throw std::invalid_argument(
        who + ": finger joint '" + finger.joint + "' is not " +
        (j ? "a revolute or prismatic joint that mimics none" : "a joint of '" + robot.name + "'") +
        " (joints that can be fingers: " + (names.empty() ? std::string("none") : names) + ")");
  }
  const double lower = j->limits.lower.empty() ? -kInfinity : j->limits.lower[0];
  const double upper = j->limits.upper.empty() ? kInfinity : j->limits.upper[0];
  using Value = std::pair<const char*, double>;
  for (const auto& [what, value] : {Value{"open", finger.open}, Value{"closed", finger.closed}})
    if (!(value >= lower && value <= upper)) {
      std::ostringstream m;
      m << who << ": finger joint '" << finger.joint << "' " << what << " value " << value
        << " is outside its limits [" << lower << ", " << upper << "]; give a value within them";
      throw std::invalid_argument(m.str());
    }
}

void completeFingerJoints(const RobotDescription& robot, SemanticDescription& semantics) {
  for (GripperAnnotation& g : semantics.grippers)
    if (g.fingers.empty()) g.fingers = fingerJointsOf(robot, semantics, g.link);
}

}  // namespace afford
