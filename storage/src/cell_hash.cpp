#include "afford/storage/cell_hash.hpp"

#include <bit>
#include <cstdint>

#include "afford/storage/sha256.hpp"

namespace afford::storage {
namespace {

// Every field goes in with its length or a fixed width, so that no two different cells give
// the same byte stream ("ab","c" and "a","bc" differ).
class Fingerprint {
 public:
  void integer(std::uint64_t v) {
    char bytes[8];
    for (int b = 0; b < 8; ++b) bytes[b] = char((v >> (8 * b)) & 0xff);
    sha_.update(std::string_view(bytes, 8));
  }
  void number(double v) { integer(std::bit_cast<std::uint64_t>(v)); }
  void text(std::string_view s) {
    integer(s.size());
    sha_.update(s);
  }
  void vector3(const Vector3& v) {
    for (int k = 0; k < 3; ++k) number(v[k]);
  }
  void pose(const SE3& p) {
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) number(p.R(r, c));
    vector3(p.t);
  }
  void numbers(const std::vector<double>& v) {
    integer(v.size());
    for (double x : v) number(x);
  }
  std::string hex() {
    static const char digits[] = "0123456789abcdef";
    std::string out;
    for (std::uint8_t byte : sha_.digest()) {
      out += digits[byte >> 4];
      out += digits[byte & 15];
    }
    return out;
  }

 private:
  Sha256 sha_;
};

void addNames(Fingerprint& f, const std::vector<std::string>& names) {
  f.integer(names.size());
  for (const std::string& n : names) f.text(n);
}

void addAnnotations(Fingerprint& f, const PartAnnotations& a) {
  f.integer(a.grippers.size());
  for (const GripperAnnotation& g : a.grippers) {
    f.text(g.name);
    f.text(g.link);
    f.pose(g.position);
    f.number(g.clearance);
    addNames(f, g.disabledCollisionLinks);
    // Only when present, so that the hashes of cells stored before fingers existed stay.
    if (!g.fingers.empty()) {
      f.text("fingers");
      f.integer(g.fingers.size());
      for (const FingerJoint& finger : g.fingers) {
        f.text(finger.joint);
        f.number(finger.open);
        f.number(finger.closed);
      }
    }
  }
  f.integer(a.handles.size());
  for (const HandleAnnotation& h : a.handles) {
    f.text(h.name);
    f.text(h.link);
    f.pose(h.position);
    f.number(h.clearance);
    for (bool b : h.mask) f.integer(b);
    f.integer(h.maskComplement.has_value());
    if (h.maskComplement)
      for (bool b : *h.maskComplement) f.integer(b);
    f.vector3(h.approachingDirection);
  }
  f.integer(a.contacts.size());
  for (const ContactAnnotation& c : a.contacts) {
    f.text(c.name);
    f.text(c.link);
    f.integer(c.points.size());
    for (const Vector3& p : c.points) f.vector3(p);
    f.integer(c.polygons.size());
    for (const auto& polygon : c.polygons) {
      f.integer(polygon.size());
      for (int v : polygon) f.integer(std::uint64_t(std::int64_t(v)));
    }
  }
}

void addGrasps(Fingerprint& f, const std::vector<HeldHandle>& grasps) {
  f.integer(grasps.size());
  for (const HeldHandle& g : grasps) {
    f.text(g.gripper);
    f.text(g.handle);
  }
}

void addJointValues(Fingerprint& f, const std::map<std::string, std::vector<double>>& values) {
  f.integer(values.size());
  for (const auto& [joint, v] : values) {
    f.text(joint);
    f.numbers(v);
  }
}

// Each field of the task goes in, under its own tag, only when it differs from the default
// task, so that the hash of a cell with the default task is the hash it had before the task
// model existed (runs stored then stay current) and no two tasks give the same stream.
void addTask(Fingerprint& f, const TaskModel& task) {
  const TaskModel none;
  if (!task.initialGrasps.empty()) {
    f.text("initial grasps");
    addGrasps(f, task.initialGrasps);
  }
  if (!task.goalGrasps.empty()) {
    f.text("goal grasps");
    addGrasps(f, task.goalGrasps);
  }
  if (!task.goalConfiguration.empty()) {
    f.text("goal configuration");
    addJointValues(f, task.goalConfiguration);
  }
  if (!task.lockedJoints.empty()) {
    f.text("locked joints");
    f.integer(task.lockedJoints.size());
    for (const LockedJoint& l : task.lockedJoints) {
      f.text(l.joint);
      f.numbers(l.values);
      addNames(f, l.states);
    }
  }
  if (!task.stateRules.empty()) {
    f.text("state rules");
    f.integer(task.stateRules.size());
    for (const StateRule& r : task.stateRules) {
      addNames(f, r.grippers);
      addNames(f, r.handles);
      f.integer(r.allow);
    }
  }
  if (!task.balance.empty()) {
    f.text("balance");
    f.integer(task.balance.size());
    for (const BalanceConstraint& b : task.balance) {
      f.text(b.robot);
      f.text(b.leftFoot);
      f.text(b.rightFoot);
      addNames(f, b.comOf);
      for (bool kept : b.comMask) f.integer(kept);
    }
  }
  if (!task.jointLimits.empty()) {
    f.text("joint limits");
    f.integer(task.jointLimits.size());
    for (const JointLimitOverride& l : task.jointLimits) {
      f.text(l.joint);
      for (const auto* values : {&l.lower, &l.upper, &l.velocity, &l.acceleration})
        f.numbers(*values);
    }
  }
  if (task.velocityScaling != none.velocityScaling) {
    f.text("velocity scaling");
    f.number(task.velocityScaling);
  }
  if (task.accelerationScaling != none.accelerationScaling) {
    f.text("acceleration scaling");
    f.number(task.accelerationScaling);
  }
  if (task.pairTypeMargins != none.pairTypeMargins) {
    f.text("pair type margins");
    for (PairType t : kPairTypes) f.number(task.pairTypeMargins.of(t));
  }
  if (!task.marginOverrides.empty()) {
    f.text("margin overrides");
    f.integer(task.marginOverrides.size());
    for (const MarginOverride& m : task.marginOverrides) {
      f.text(m.first);
      f.text(m.second);
      f.number(m.margin);
    }
  }
  if (!task.disabledPairs.empty()) {
    f.text("disabled pairs");
    f.integer(task.disabledPairs.size());
    for (const DisabledPair& d : task.disabledPairs) {
      f.text(d.link1);
      f.text(d.link2);
    }
  }
  if (!task.preplacementDistances.empty()) {
    f.text("preplacement distances");
    f.integer(task.preplacementDistances.size());
    for (const PreplacementDistance& p : task.preplacementDistances) {
      f.text(p.object);
      f.text(p.contact);
      f.number(p.distance);
    }
  }
  if (task.projectionTolerance != none.projectionTolerance) {
    f.text("projection tolerance");
    f.number(task.projectionTolerance);
  }
  if (task.errorThreshold) {
    f.text("error threshold");
    f.number(*task.errorThreshold);
  }
  if (task.maxProjectionIterations) {
    f.text("projection iterations");
    f.integer(std::uint64_t(std::int64_t(*task.maxProjectionIterations)));
  }
}

}  // namespace

std::string cellHash(const CellDescription& cell) {
  Fingerprint f;
  f.text("afford cell 1");
  f.integer(cell.parts.size());
  for (const CellPart& part : cell.parts) {
    f.text(part.prefix);
    f.text(toString(part.kind));
    f.text(toString(part.rootJoint));
    f.pose(part.basePose);
    f.vector3(part.rootLower);
    f.vector3(part.rootUpper);
    f.text(part.source.urdf);
    f.text(part.source.srdf);
    f.integer(part.source.meshes.size());
    for (const auto& [uri, bytes] : part.source.meshes) {
      f.text(uri);
      f.text(sha256Hex(bytes));
    }
    addAnnotations(f, annotationsOf(part));
  }
  for (const auto* values : {&cell.initialJointValues, &cell.goalJointValues})
    addJointValues(f, *values);
  f.integer(cell.graphRules.size());
  for (const GraphRule& r : cell.graphRules) {
    f.text(r.grippers);
    f.text(r.handles);
    f.integer(r.allow);
  }
  f.integer(cell.graphWeights.size());
  for (const auto& [name, weight] : cell.graphWeights) {
    f.text(name);
    f.number(weight);
  }
  addTask(f, cell.task);
  return f.hex();
}

}  // namespace afford::storage
