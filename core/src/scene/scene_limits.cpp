#include "scene_limits.hpp"

#include <algorithm>
#include <set>
#include <sstream>

#include "afford/io/value_check.hpp"
#include "afford/io/yaml_reader.hpp"

namespace afford::detail {
namespace {

using YAML::Node;

std::string str(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

class LimitReader : YamlReader {
 public:
  explicit LimitReader(std::string file) : YamlReader(std::move(file)) {}

  void jointLimits(const Node& n, CellDescription& cell,
                   const std::map<std::string, int>& partBounds,
                   std::vector<JointLimitEntry>& where) const {
    const char* what =
        "a list of joint limits {joint: prefix/joint, lower, upper (or bounds: [lower, upper, "
        "...] as HPP's setJointBounds), velocity, acceleration}";
    requireList(n, "joint_limits", what);
    std::set<std::string> seen;
    for (std::size_t i = 0; i < n.size(); ++i) {
      const std::string p = "joint_limits[" + std::to_string(i) + "]";
      const Node e = n[i];
      requireMap(e, p, what);
      checkKeys(e, p, {"joint", "lower", "upper", "bounds", "velocity", "acceleration"});
      if (!e["joint"]) fail(e, p, "missing 'joint' (a prefixed joint name)");
      JointLimitOverride o;
      o.joint = name(e["joint"], p + ".joint");
      if (!seen.insert(o.joint).second)
        fail(e["joint"], p + ".joint",
             "joint '" + o.joint + "' is given twice; give one entry per joint");
      if (!e["lower"] && !e["upper"] && !e["bounds"] && !e["velocity"] && !e["acceleration"])
        fail(e, p,
             "the entry overrides nothing; give lower and upper, bounds, velocity or "
             "acceleration");
      if (e["bounds"] && (e["lower"] || e["upper"]))
        fail(e["bounds"], p + ".bounds", "both bounds and lower/upper are given; keep one of them");
      if (static_cast<bool>(e["lower"]) != static_cast<bool>(e["upper"]))
        fail(e, p,
             std::string("missing '") + (e["lower"] ? "upper" : "lower") +
                 "'; give both lower and upper");
      CellPart* root = freeRoot(cell, o.joint);
      if (root) {
        rootBounds(e, p, *root, partBounds);
      } else if (const Node b = e["bounds"]) {
        const auto v = numbers(b, p + ".bounds", 2, "lower upper");
        o.lower = {v[0]};
        o.upper = {v[1]};
      } else if (e["lower"]) {
        o.lower = {number(e["lower"], p + ".lower")};
        o.upper = {number(e["upper"], p + ".upper")};
      }
      if (!o.lower.empty() && o.lower[0] > o.upper[0])
        fail(e, p,
             "joint '" + o.joint + "': lower " + str(o.lower[0]) + " is above upper " +
                 str(o.upper[0]) + "; swap them");
      if (const Node v = e["velocity"]) o.velocity = rates(v, p + ".velocity");
      if (const Node v = e["acceleration"]) o.acceleration = rates(v, p + ".acceleration");
      if (o.lower.empty() && o.velocity.empty() && o.acceleration.empty()) continue;
      where.push_back({o.joint, at(e, p)});
      cell.task.jointLimits.push_back(std::move(o));
    }
  }

  void speedScaling(const Node& n, TaskModel& task) const {
    requireMap(n, "speed_scaling", "a map {velocity: s, acceleration: s}, each in (0, 1]");
    checkKeys(n, "speed_scaling", {"velocity", "acceleration"});
    for (auto [key, field] : {std::pair{"velocity", &task.velocityScaling},
                              std::pair{"acceleration", &task.accelerationScaling}}) {
      const Node v = n[key];
      if (!v) continue;
      const std::string p = std::string("speed_scaling.") + key;
      *field = number(v, p);
      if (const auto problem = io::scalingProblem(*field, std::string("the ") + key + " scaling"))
        fail(v, p, *problem);
    }
  }

 private:
  /// The part whose planar or floating root `joint` is, or null.
  static CellPart* freeRoot(CellDescription& cell, const std::string& joint) {
    for (CellPart& part : cell.parts)
      if (part.rootJoint != JointType::Fixed && joint == part.prefix + "/root_joint") return &part;
    return nullptr;
  }

  /// A velocity or acceleration limit: one number for every coordinate, or a list.
  std::vector<double> rates(const Node& v, const std::string& path) const {
    std::vector<double> out = v.IsSequence() ? numbers(v, path, 0,
                                                       "one value per velocity "
                                                       "coordinate")
                                             : std::vector<double>{number(v, path)};
    if (out.empty()) fail(v, path, "the list is empty; give a value or leave the key out");
    for (double x : out)
      if (!(x > 0)) fail(v, path, "the limit " + str(x) + " must be > 0");
    return out;
  }

  /// A free root's translation bounds, as lower/upper (x y [z]) or as HPP's flat list of
  /// (lower, upper) pairs per configuration coordinate, whose rotation pairs (cos, sin or the
  /// quaternion) must allow every rotation.
  void rootBounds(const Node& e, const std::string& p, CellPart& part,
                  const std::map<std::string, int>& partBounds) const {
    if (!e["bounds"] && !e["lower"]) return;
    if (const auto it = partBounds.find(part.prefix); it != partBounds.end())
      fail(e, p,
           "the bounds of '" + part.prefix +
               "/root_joint' are already given by the part's "
               "'bounds' at line " +
               std::to_string(it->second) + "; keep one of them");
    const bool planar = part.rootJoint == JointType::Planar;
    const std::size_t translations = planar ? 2 : 3, coordinates = planar ? 4 : 7;
    Vector3 lower = Vector3::Zero(), upper = Vector3::Zero();
    if (const Node b = e["bounds"]) {
      const std::vector<double> v = numbers(b, p + ".bounds", 0, "lower upper pairs");
      if (v.size() != 2 * translations && v.size() != 2 * coordinates)
        fail(b, p + ".bounds",
             "a " + std::string(toString(part.rootJoint)) + " root takes " +
                 std::to_string(translations) + " (lower, upper) pairs for its translation, or " +
                 std::to_string(coordinates) +
                 " with its rotation coordinates (as HPP writes "
                 "them); got " +
                 std::to_string(v.size()) + " numbers");
      for (std::size_t k = 0; k < translations; ++k) lower[k] = v[2 * k], upper[k] = v[2 * k + 1];
      for (std::size_t k = translations; 2 * k < v.size(); ++k)
        if (v[2 * k] > -1.0 || v[2 * k + 1] < 1.0)
          fail(b, p + ".bounds",
               "rotation coordinate " + std::to_string(k) + " is bounded to [" + str(v[2 * k]) +
                   ", " + str(v[2 * k + 1]) +
                   "]; a free root's rotation is not bounded, give [-1, 1] or wider");
    } else {
      const auto l = numbers(e["lower"], p + ".lower", translations, planar ? "x y" : "x y z");
      const auto u = numbers(e["upper"], p + ".upper", translations, planar ? "x y" : "x y z");
      for (std::size_t k = 0; k < translations; ++k) lower[k] = l[k], upper[k] = u[k];
    }
    if (const auto problem = io::boundsProblem(lower, upper))
      fail(e, p, "joint '" + part.prefix + "/root_joint': " + *problem);
    part.rootLower = lower;
    part.rootUpper = upper;
  }
};

}  // namespace

void readJointLimits(const YAML::Node& n, const std::string& file, CellDescription& cell,
                     const std::map<std::string, int>& partBounds,
                     std::vector<JointLimitEntry>& where) {
  LimitReader(file).jointLimits(n, cell, partBounds, where);
}

void readSpeedScaling(const YAML::Node& n, const std::string& file, TaskModel& task) {
  LimitReader(file).speedScaling(n, task);
}

}  // namespace afford::detail
