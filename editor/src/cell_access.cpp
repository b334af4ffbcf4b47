#include "cell_access.hpp"

#include <cmath>
#include <stdexcept>

namespace afford::editor {

Slice capture(const ProjectState& state) {
  Slice s;
  s.name = state.cell.name;
  s.summary = state.cell.summary;
  s.headers.reserve(state.cell.parts.size());
  for (const CellPart& p : state.cell.parts) {
    CellPart h;
    h.prefix = p.prefix;
    h.kind = p.kind;
    h.rootJoint = p.rootJoint;
    h.basePose = p.basePose;
    h.rootLower = p.rootLower;
    h.rootUpper = p.rootUpper;
    h.annotations = p.annotations;
    s.headers.push_back(std::move(h));
  }
  s.initialJointValues = state.cell.initialJointValues;
  s.goalJointValues = state.cell.goalJointValues;
  s.graphRules = state.cell.graphRules;
  s.graphWeights = state.cell.graphWeights;
  s.task = state.cell.task;
  s.settings = state.settings;
  return s;
}

void restore(ProjectState& state, const Slice& s) {
  if (s.headers.size() != state.cell.parts.size())
    throw std::logic_error("editor: restoring a slice of " + std::to_string(s.headers.size()) +
                           " parts onto " + std::to_string(state.cell.parts.size()));
  CellDescription& c = state.cell;
  c.name = s.name;
  c.summary = s.summary;
  for (std::size_t k = 0; k < s.headers.size(); ++k) {
    CellPart& p = c.parts[k];
    const CellPart& h = s.headers[k];
    p.prefix = h.prefix;
    p.kind = h.kind;
    p.rootJoint = h.rootJoint;
    p.basePose = h.basePose;
    p.rootLower = h.rootLower;
    p.rootUpper = h.rootUpper;
    p.annotations = h.annotations;
  }
  c.initialJointValues = s.initialJointValues;
  c.goalJointValues = s.goalJointValues;
  c.graphRules = s.graphRules;
  c.graphWeights = s.graphWeights;
  c.task = s.task;
  state.settings = s.settings;
}

const ImportOptions& importOptions() {
  static const ImportOptions options = [] {
    ImportOptions o;
    o.useRosPackagePath = false;
    return o;
  }();
  return options;
}

std::size_t partIndex(const CellDescription& cell, const std::string& prefix) {
  for (std::size_t k = 0; k < cell.parts.size(); ++k)
    if (cell.parts[k].prefix == prefix) return k;
  throw std::invalid_argument("the cell has no part '" + prefix + "'");
}

PartAnnotations editableAnnotations(const CellPart& part) {
  return annotationsOf(part);
}

RobotDescription robotOf(const CellPart& part) {
  ImportOptions o = importOptions();
  o.loadVisualMeshes = false;
  if (!part.source.meshes.empty()) o.embeddedMeshes = &part.source.meshes;
  return parseUrdfString(part.source.urdf, part.source.urdfName, part.source.baseDirectory, o);
}

std::string linkNames(const RobotDescription& robot) {
  std::string names;
  for (const LinkDescription& l : robot.links) names += (names.empty() ? "" : ", ") + l.name;
  return names.empty() ? "none" : names;
}

void checkLink(const RobotDescription& robot, const std::string& link, const std::string& who) {
  if (!robot.findLink(link))
    throw std::invalid_argument(who + ": link '" + link + "' is not a link of '" + robot.name +
                                "' (its links: " + linkNames(robot) + ")");
}

namespace {
bool prefixCharacter(char c) {
  return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.';
}
}  // namespace

std::string renamePrefixIn(const std::string& text, const std::string& from,
                           const std::string& to) {
  const std::string needle = from + "/";
  std::string out;
  std::size_t k = 0;
  while (k < text.size()) {
    if (text.compare(k, needle.size(), needle) == 0 && (k == 0 || !prefixCharacter(text[k - 1]))) {
      out += to + "/";
      k += needle.size();
    } else {
      out += text[k++];
    }
  }
  return out;
}

bool mentionsPrefix(const std::string& text, const std::string& prefix) {
  return renamePrefixIn(text, prefix, prefix + "\x01") != text;
}

void renamePrefixInTask(TaskModel& task, const std::string& from, const std::string& to) {
  for (auto* grasps : {&task.initialGrasps, &task.goalGrasps})
    for (HeldHandle& g : *grasps) {
      g.gripper = renamePrefixIn(g.gripper, from, to);
      g.handle = renamePrefixIn(g.handle, from, to);
    }
  std::map<std::string, std::vector<double>> goal;
  for (auto& [joint, v] : task.goalConfiguration) goal[renamePrefixIn(joint, from, to)] = v;
  task.goalConfiguration = std::move(goal);
  for (StateRule& r : task.stateRules)
    for (auto* patterns : {&r.grippers, &r.handles})
      for (std::string& p : *patterns) p = renamePrefixIn(p, from, to);
  for (LockedJoint& l : task.lockedJoints) {
    l.joint = renamePrefixIn(l.joint, from, to);
    for (std::string& state : l.states) state = renamePrefixIn(state, from, to);
  }
  for (JointLimitOverride& l : task.jointLimits) l.joint = renamePrefixIn(l.joint, from, to);
  // Margin statements name a part by its bare prefix, or a link.
  const auto rename = [&](std::string& name) {
    name = name == from ? to : renamePrefixIn(name, from, to);
  };
  for (MarginOverride& m : task.marginOverrides) {
    rename(m.first);
    if (!m.second.empty()) rename(m.second);
  }
  for (DisabledPair& d : task.disabledPairs) {
    rename(d.link1);
    rename(d.link2);
  }
  for (PreplacementDistance& p : task.preplacementDistances) {
    rename(p.object);
    if (!p.contact.empty()) rename(p.contact);
  }
  for (BalanceConstraint& b : task.balance) {
    if (b.robot == from) b.robot = to;
    for (std::string* name : {&b.leftFoot, &b.rightFoot}) *name = renamePrefixIn(*name, from, to);
    for (std::string& joint : b.comOf) joint = renamePrefixIn(joint, from, to);
  }
}

void removePrefixFromTask(TaskModel& task, const std::string& prefix) {
  for (auto* grasps : {&task.initialGrasps, &task.goalGrasps})
    std::erase_if(*grasps, [&](const HeldHandle& g) {
      return mentionsPrefix(g.gripper, prefix) || mentionsPrefix(g.handle, prefix);
    });
  std::erase_if(task.goalConfiguration,
                [&](const auto& e) { return mentionsPrefix(e.first, prefix); });
  std::erase_if(task.lockedJoints,
                [&](const LockedJoint& l) { return mentionsPrefix(l.joint, prefix); });
  std::erase_if(task.balance, [&](const BalanceConstraint& b) { return b.robot == prefix; });
  std::erase_if(task.jointLimits,
                [&](const JointLimitOverride& l) { return mentionsPrefix(l.joint, prefix); });
  const auto names = [&](const std::string& n) { return n == prefix || mentionsPrefix(n, prefix); };
  std::erase_if(task.marginOverrides,
                [&](const MarginOverride& m) { return names(m.first) || names(m.second); });
  std::erase_if(task.disabledPairs,
                [&](const DisabledPair& d) { return names(d.link1) || names(d.link2); });
  std::erase_if(task.preplacementDistances,
                [&](const PreplacementDistance& p) { return names(p.object); });
}

std::vector<double> rootJointValues(const CellPart& part, const SE3& worldPose) {
  // The root joint is placed at basePose: its value is basePose⁻¹ world_M_root.
  const SE3 local = part.basePose.inverse() * worldPose;
  if (part.rootJoint == JointType::Floating) {
    Quaternion q = local.quaternion().normalized();
    if (q.w() < 0) q.coeffs() = -q.coeffs();  // one sign, so equal poses log equal values
    return {local.t.x(), local.t.y(), local.t.z(), q.x(), q.y(), q.z(), q.w()};
  }
  if (part.rootJoint == JointType::Planar)
    return {local.t.x(), local.t.y(), std::atan2(local.R(1, 0), local.R(0, 0))};
  throw std::invalid_argument("part '" + part.prefix + "' has a " + toString(part.rootJoint) +
                              " root joint: only floating and planar roots take a pose (use "
                              "set-pose to move the part itself)");
}

}  // namespace afford::editor
