#include "afford/editor/compare.hpp"

#include <cmath>

namespace afford::editor {
namespace {

// Exact comparison: replay and undo must give back the very same numbers; NaN equals NaN
// so that an unset value compares equal to itself.
bool same(double a, double b) {
  return a == b || (std::isnan(a) && std::isnan(b));
}
bool same(const Vector3& a, const Vector3& b) {
  return same(a.x(), b.x()) && same(a.y(), b.y()) && same(a.z(), b.z());
}
bool same(const SE3& a, const SE3& b) {
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c)
      if (!same(a.R(r, c), b.R(r, c))) return false;
  return same(a.t, b.t);
}
bool same(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t k = 0; k < a.size(); ++k)
    if (!same(a[k], b[k])) return false;
  return true;
}

struct Report {
  std::vector<std::string> lines;
  void expect(bool equal, const std::string& where) {
    if (!equal) lines.push_back(where);
  }
};

void compareGrippers(Report& r, const std::vector<GripperAnnotation>& a,
                     const std::vector<GripperAnnotation>& b, const std::string& at) {
  if (a.size() != b.size()) return r.expect(false, at + ".grippers (count)");
  for (std::size_t k = 0; k < a.size(); ++k) {
    const std::string w = at + ".grippers[" + std::to_string(k) + "]";
    r.expect(a[k].name == b[k].name, w + ".name");
    r.expect(a[k].link == b[k].link, w + ".link");
    r.expect(same(a[k].position, b[k].position), w + ".position");
    r.expect(same(a[k].clearance, b[k].clearance), w + ".clearance");
    r.expect(a[k].disabledCollisionLinks == b[k].disabledCollisionLinks,
             w + ".disabledCollisionLinks");
    r.expect(a[k].fingers.size() == b[k].fingers.size(), w + ".fingers (count)");
    for (std::size_t f = 0; f < a[k].fingers.size() && f < b[k].fingers.size(); ++f) {
      const FingerJoint &x = a[k].fingers[f], &y = b[k].fingers[f];
      r.expect(x.joint == y.joint && same(x.open, y.open) && same(x.closed, y.closed),
               w + ".fingers[" + std::to_string(f) + "]");
    }
  }
}

void compareHandles(Report& r, const std::vector<HandleAnnotation>& a,
                    const std::vector<HandleAnnotation>& b, const std::string& at) {
  if (a.size() != b.size()) return r.expect(false, at + ".handles (count)");
  for (std::size_t k = 0; k < a.size(); ++k) {
    const std::string w = at + ".handles[" + std::to_string(k) + "]";
    r.expect(a[k].name == b[k].name, w + ".name");
    r.expect(a[k].link == b[k].link, w + ".link");
    r.expect(same(a[k].position, b[k].position), w + ".position");
    r.expect(same(a[k].clearance, b[k].clearance), w + ".clearance");
    r.expect(a[k].mask == b[k].mask, w + ".mask");
    r.expect(a[k].maskComplement == b[k].maskComplement, w + ".maskComplement");
    r.expect(same(a[k].approachingDirection, b[k].approachingDirection),
             w + ".approachingDirection");
  }
}

void compareContacts(Report& r, const std::vector<ContactAnnotation>& a,
                     const std::vector<ContactAnnotation>& b, const std::string& at) {
  if (a.size() != b.size()) return r.expect(false, at + ".contacts (count)");
  for (std::size_t k = 0; k < a.size(); ++k) {
    const std::string w = at + ".contacts[" + std::to_string(k) + "]";
    r.expect(a[k].name == b[k].name, w + ".name");
    r.expect(a[k].link == b[k].link, w + ".link");
    bool points = a[k].points.size() == b[k].points.size();
    for (std::size_t p = 0; points && p < a[k].points.size(); ++p)
      points = same(a[k].points[p], b[k].points[p]);
    r.expect(points, w + ".points");
    r.expect(a[k].polygons == b[k].polygons, w + ".polygons");
  }
}

void compareValues(Report& r, const std::map<std::string, std::vector<double>>& a,
                   const std::map<std::string, std::vector<double>>& b, const std::string& at) {
  for (const auto& [joint, v] : a) {
    const auto it = b.find(joint);
    r.expect(it != b.end() && same(v, it->second), at + "['" + joint + "']");
  }
  for (const auto& [joint, v] : b)
    if (!a.count(joint)) r.expect(false, at + "['" + joint + "']");
}

}  // namespace

std::vector<std::string> differences(const CellDescription& a, const CellDescription& b) {
  Report r;
  r.expect(a.name == b.name, "name");
  r.expect(a.summary == b.summary, "summary");
  if (a.parts.size() != b.parts.size()) {
    r.expect(false, "parts (count " + std::to_string(a.parts.size()) + " vs " +
                        std::to_string(b.parts.size()) + ")");
  } else {
    for (std::size_t k = 0; k < a.parts.size(); ++k) {
      const CellPart& p = a.parts[k];
      const CellPart& q = b.parts[k];
      const std::string w = "parts[" + std::to_string(k) + "]";
      r.expect(p.prefix == q.prefix, w + ".prefix");
      r.expect(p.kind == q.kind, w + ".kind");
      r.expect(p.rootJoint == q.rootJoint, w + ".rootJoint");
      r.expect(same(p.basePose, q.basePose), w + ".basePose");
      r.expect(same(p.rootLower, q.rootLower), w + ".rootLower");
      r.expect(same(p.rootUpper, q.rootUpper), w + ".rootUpper");
      r.expect(p.source.urdfName == q.source.urdfName, w + ".source.urdfName");
      r.expect(p.source.urdf == q.source.urdf, w + ".source.urdf");
      r.expect(p.source.srdfName == q.source.srdfName, w + ".source.srdfName");
      r.expect(p.source.srdf == q.source.srdf, w + ".source.srdf");
      r.expect(p.source.baseDirectory == q.source.baseDirectory, w + ".source.baseDirectory");
      r.expect(p.source.meshes == q.source.meshes, w + ".source.meshes");
      if (p.annotations.has_value() != q.annotations.has_value()) {
        r.expect(false, w + ".annotations (set vs not set)");
      } else if (p.annotations) {
        compareGrippers(r, p.annotations->grippers, q.annotations->grippers, w);
        compareHandles(r, p.annotations->handles, q.annotations->handles, w);
        compareContacts(r, p.annotations->contacts, q.annotations->contacts, w);
      }
    }
  }
  compareValues(r, a.initialJointValues, b.initialJointValues, "initialJointValues");
  compareValues(r, a.goalJointValues, b.goalJointValues, "goalJointValues");
  if (a.graphRules.size() != b.graphRules.size()) {
    r.expect(false, "graphRules (count)");
  } else {
    for (std::size_t k = 0; k < a.graphRules.size(); ++k) {
      const GraphRule& x = a.graphRules[k];
      const GraphRule& y = b.graphRules[k];
      r.expect(x.grippers == y.grippers && x.handles == y.handles && x.allow == y.allow,
               "graphRules[" + std::to_string(k) + "]");
    }
  }
  for (const auto& [name, w] : a.graphWeights) {
    const auto it = b.graphWeights.find(name);
    r.expect(it != b.graphWeights.end() && same(w, it->second), "graphWeights['" + name + "']");
  }
  for (const auto& [name, w] : b.graphWeights)
    if (!a.graphWeights.count(name)) r.expect(false, "graphWeights['" + name + "']");
  const TaskModel &x = a.task, &y = b.task;
  r.expect(x.initialGrasps == y.initialGrasps, "task.initialGrasps");
  r.expect(x.goalGrasps == y.goalGrasps, "task.goalGrasps");
  compareValues(r, x.goalConfiguration, y.goalConfiguration, "task.goalConfiguration");
  r.expect(x.lockedJoints == y.lockedJoints, "task.lockedJoints");
  r.expect(x.stateRules == y.stateRules, "task.stateRules");
  r.expect(x.balance == y.balance, "task.balance");
  r.expect(x.jointLimits == y.jointLimits, "task.jointLimits");
  r.expect(same(x.velocityScaling, y.velocityScaling) &&
               same(x.accelerationScaling, y.accelerationScaling),
           "task speed scaling");
  r.expect(x.pairTypeMargins == y.pairTypeMargins, "task.pairTypeMargins");
  r.expect(x.marginOverrides == y.marginOverrides, "task.marginOverrides");
  r.expect(x.disabledPairs == y.disabledPairs, "task.disabledPairs");
  r.expect(x.preplacementDistances == y.preplacementDistances, "task.preplacementDistances");
  r.expect(same(x.projectionTolerance, y.projectionTolerance) &&
               x.errorThreshold == y.errorThreshold &&
               x.maxProjectionIterations == y.maxProjectionIterations,
           "task projection settings");
  return r.lines;
}

std::vector<std::string> differences(const ProjectState& a, const ProjectState& b) {
  std::vector<std::string> out = differences(a.cell, b.cell);
  if (!(a.settings == b.settings)) out.push_back("settings");
  return out;
}

}  // namespace afford::editor
