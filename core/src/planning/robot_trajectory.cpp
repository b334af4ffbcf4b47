#include "afford/planning/robot_trajectory.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <set>
#include <stdexcept>

#include "afford/model/configuration.hpp"
#include "afford/model/kinematics.hpp"

namespace afford {

namespace {

const Part& robotPart(const Model& model, const std::string& robot) {
  for (const Part& p : model.parts)
    if (p.kind == PartKind::Robot && p.prefix == robot) return p;
  std::string known;
  for (const std::string& r : robotNames(model)) known += (known.empty() ? "" : ", ") + r;
  throw std::invalid_argument("--robot '" + robot + "': no such robot in the cell (robots: " +
                              (known.empty() ? "none" : known) + ")");
}

// The part of the model a prefixed name ("arm/gripper") belongs to: the longest part prefix.
int partOfName(const Model& model, const std::string& name) {
  int best = -1;
  std::size_t bestLength = 0;
  for (std::size_t p = 0; p < model.parts.size(); ++p) {
    const std::string& prefix = model.parts[p].prefix;
    if (name.size() > prefix.size() && name.compare(0, prefix.size(), prefix) == 0 &&
        name[prefix.size()] == '/' && prefix.size() >= bestLength) {
      best = static_cast<int>(p);
      bestLength = prefix.size();
    }
  }
  return best;
}

// The robot's tool frame: its first gripper's link, else its last body.
FrameIndex toolFrameOf(const Model& model, int part) {
  for (const GripperAnnotation& g : model.grippers)
    if (auto f = model.findFrame(g.link); f && model.frames[*f].part == part) return *f;
  const Part& p = model.parts[part];
  if (p.bodies.empty()) return 0;
  return p.bodies.back();
}

double wrapToPi(double a) {
  return std::remainder(a, 2.0 * std::numbers::pi);
}

}  // namespace

std::vector<std::string> robotNames(const Model& model) {
  std::vector<std::string> out;
  for (const Part& p : model.parts)
    if (p.kind == PartKind::Robot) out.push_back(p.prefix);
  return out;
}

std::vector<JointIndex> programJointsOf(const Model& model, const std::string& robot) {
  const Part& part = robotPart(model, robot);
  const int partIndex = static_cast<int>(&part - model.parts.data());
  std::vector<JointIndex> gripperJoints;
  for (const GripperAnnotation& g : model.grippers)
    if (auto f = model.findFrame(g.link); f && model.frames[*f].part == partIndex)
      gripperJoints.push_back(model.frames[*f].parentJoint);
  std::vector<JointIndex> out;
  for (JointIndex j : part.joints) {
    if (model.joints[j].nq == 0) continue;  // mimic
    const bool onChain =
        gripperJoints.empty() || std::any_of(gripperJoints.begin(), gripperJoints.end(),
                                             [&](JointIndex g) { return model.supports(j, g); });
    if (onChain) out.push_back(j);
  }
  std::sort(out.begin(), out.end());
  return out;
}

RobotTrajectory robotTrajectoryOf(const Model& model, const std::string& robot,
                                  const std::vector<double>& times,
                                  const std::vector<Vector>& configurations,
                                  const std::vector<Vector>& velocities,
                                  const std::vector<TrajectoryEventExport>& events,
                                  const ProgramHeader& header,
                                  const TimeParametrizationOptions& timing) {
  const std::vector<JointIndex> joints = programJointsOf(model, robot);
  const int partIndex = static_cast<int>(&robotPart(model, robot) - model.parts.data());
  if (configurations.size() != times.size() || velocities.size() != times.size())
    throw std::invalid_argument("the run has " + std::to_string(times.size()) + " times, " +
                                std::to_string(configurations.size()) + " configurations and " +
                                std::to_string(velocities.size()) + " velocities");
  Vector vmax, amax;
  effectiveLimits(model, timing, vmax, amax);

  RobotTrajectory out;
  out.header = header;
  out.robot = robot;
  for (JointIndex j : joints) {
    const Joint& joint = model.joints[j];
    ProgramJoint pj;
    pj.name = joint.name;
    switch (joint.type) {
      case JointType::Revolute:
      case JointType::Prismatic:
        pj.type = joint.type;
        pj.lower = model.lowerPositionLimit[joint.idxQ];
        pj.upper = model.upperPositionLimit[joint.idxQ];
        break;
      case JointType::Continuous:
        pj.type = JointType::Revolute;
        break;
      default:
        throw std::invalid_argument("robot '" + robot + "': joint '" + joint.name + "' is " +
                                    toString(joint.type) +
                                    "; a controller program takes revolute and prismatic axes");
    }
    pj.velocityLimit = vmax[joint.idxV];
    pj.accelerationLimit = amax[joint.idxV];
    out.joints.push_back(pj);
  }

  Data data(model);
  const FrameIndex tool = toolFrameOf(model, partIndex);
  std::vector<Vector3> toolPositions;
  for (std::size_t k = 0; k < times.size(); ++k) {
    const Vector& q = configurations[k];
    const Vector& v = velocities[k];
    if (q.size() != model.nq || v.size() != model.nv)
      throw std::invalid_argument("sample " + std::to_string(k) + " of the run has " +
                                  std::to_string(q.size()) + " coordinates and " +
                                  std::to_string(v.size()) + " velocities; the cell has " +
                                  std::to_string(model.nq) + " and " + std::to_string(model.nv));
    std::vector<double> row, rate;
    for (std::size_t i = 0; i < joints.size(); ++i) {
      const Joint& joint = model.joints[joints[i]];
      double value = jointValue(model, joints[i], q);
      // A continuous joint's angle is unwrapped so that the controller sees no jump of 2 pi.
      if (joint.type == JointType::Continuous && k > 0)
        value = out.positions.back()[i] + wrapToPi(value - out.positions.back()[i]);
      row.push_back(value);
      rate.push_back(v[joint.idxV]);
    }
    out.times.push_back(times[k]);
    out.positions.push_back(std::move(row));
    out.velocities.push_back(std::move(rate));
    framesForwardKinematics(model, data, q);
    toolPositions.push_back(framePlacement(model, data, tool).t);
  }
  // Central differences (one-sided at the ends and around dwells, which repeat a position).
  for (std::size_t k = 0; k < times.size(); ++k) {
    const std::size_t a = k == 0 ? 0 : k - 1, b = std::min(k + 1, times.size() - 1);
    const double dt = times[b] - times[a];
    out.toolSpeeds.push_back(dt > 0 ? (toolPositions[b] - toolPositions[a]).norm() / dt : 0.0);
  }

  // Who holds which object, event after event. Events at one stop (dwells that follow each
  // other without motion) form a group; an event is a sync point when another robot holds its
  // object just before or just after the group (a handover closes one gripper and opens the
  // other at the same stop, in either order).
  std::map<int, std::set<int>> holders;  // object part -> robot parts holding it
  auto sampleAtOrBefore = [&](double t) {
    const auto it = std::upper_bound(times.begin(), times.end(), t + 1e-9);
    return it == times.begin() ? std::size_t(0) : std::size_t(it - times.begin()) - 1;
  };
  auto sampleAtOrAfter = [&](double t, std::size_t from) {
    const auto it = std::lower_bound(times.begin() + long(from), times.end(), t - 1e-9);
    return it == times.end() ? times.size() - 1 : std::size_t(it - times.begin());
  };
  std::vector<TrajectoryEventExport> ordered = events;
  std::stable_sort(ordered.begin(), ordered.end(),
                   [](const auto& x, const auto& y) { return x.time < y.time; });
  struct Acting {
    int actor, object;
  };
  std::vector<Acting> acting;
  for (const TrajectoryEventExport& e : ordered) {
    const int actor = partOfName(model, e.gripper), object = partOfName(model, e.handle);
    if (actor < 0 || object < 0)
      throw std::invalid_argument("the run's gripper event at t = " + std::to_string(e.time) +
                                  " names '" + e.gripper + "' and '" + e.handle +
                                  "', which are not in the cell");
    acting.push_back({actor, object});
  }
  int syncCount = 0;
  for (std::size_t first = 0; first < ordered.size();) {
    std::size_t end = first + 1;
    while (end < ordered.size() &&
           std::abs(ordered[end].time - (ordered[end - 1].time + ordered[end - 1].duration)) < 1e-9)
      ++end;
    std::map<int, std::set<int>> after = holders;
    for (std::size_t k = first; k < end; ++k) {
      if (ordered[k].kind == GripperEvent::Kind::Close)
        after[acting[k].object].insert(acting[k].actor);
      else
        after[acting[k].object].erase(acting[k].actor);
    }
    for (std::size_t k = first; k < end; ++k) {
      const TrajectoryEventExport& e = ordered[k];
      std::set<int> others = holders[acting[k].object];
      others.insert(after[acting[k].object].begin(), after[acting[k].object].end());
      others.erase(acting[k].actor);
      ProgramEvent pe;
      pe.time = e.time;
      pe.duration = e.duration;
      pe.kind = e.kind;
      pe.gripper = e.gripper;
      pe.handle = e.handle;
      pe.role = acting[k].actor == partIndex ? ProgramEvent::Role::Own
                : others.count(partIndex)    ? ProgramEvent::Role::Passive
                                             : ProgramEvent::Role::Other;
      if (!others.empty()) {
        ++syncCount;
        out.syncNames.push_back("sync" + std::to_string(syncCount));
        if (pe.role != ProgramEvent::Role::Other) pe.sync = syncCount - 1;
      }
      pe.startSample = sampleAtOrBefore(e.time);
      pe.endSample = sampleAtOrAfter(e.time + e.duration, pe.startSample);
      out.events.push_back(pe);
    }
    holders = std::move(after);
    first = end;
  }
  return out;
}

}  // namespace afford
