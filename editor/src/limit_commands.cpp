// The joint-limit commands: overrides of a joint's position, velocity and acceleration limits
// (a free root's bounds are its part's) and the speed scaling of the time parametrization
// (TaskModel::jointLimits, velocityScaling, accelerationScaling).
#include <algorithm>
#include <stdexcept>

#include "afford/editor/commands.hpp"
#include "afford/io/value_check.hpp"
#include "cell_access.hpp"

namespace afford::editor {

using nlohmann::json;

namespace {

/// The part whose planar or floating root `joint` is, or nullptr.
CellPart* freeRootOf(std::vector<CellPart>& parts, const std::string& joint) {
  for (CellPart& part : parts)
    if (part.rootJoint != JointType::Fixed && joint == part.prefix + "/root_joint") return &part;
  return nullptr;
}

/// Refuses the values the task gives `joint` (initial, goal, complete goal, lock) that the
/// limits of `cell` put outside them.
void checkTaskValuesOf(const CellDescription& cell, const std::string& joint) {
  const Cell built = buildCell(cell, importOptions());
  const auto j = built.model->findJoint(joint);
  if (!j) return;
  for (const auto& [what, values] :
       {std::pair{"the initial value", &cell.initialJointValues},
        std::pair{"the goal value", &cell.goalJointValues},
        std::pair{"the complete goal's value", &cell.task.goalConfiguration}})
    if (const auto it = values->find(joint); it != values->end())
      checkWithinLimits(*built.model, *j, it->second,
                        std::string("set-joint-limits: ") + what + " of '" + joint + "'");
  for (const LockedJoint& l : cell.task.lockedJoints)
    if (l.joint == joint)
      checkWithinLimits(*built.model, *j, l.values,
                        "set-joint-limits: the locked value of '" + joint + "'");
}

class SetJointLimits : public SliceCommand {
 public:
  explicit SetJointLimits(JointLimitOverride limits) : limits_(std::move(limits)) {}
  std::string type() const override { return "set-joint-limits"; }
  json parameters() const override {
    return {{"joint", limits_.joint},
            {"lower", limits_.lower},
            {"upper", limits_.upper},
            {"velocity", limits_.velocity},
            {"acceleration", limits_.acceleration}};
  }
  std::string description() const override { return "set the limits of '" + limits_.joint + "'"; }

 protected:
  Slice compute(const ProjectState& state) const override {
    if (limits_.lower.empty() && limits_.upper.empty() && limits_.velocity.empty() &&
        limits_.acceleration.empty())
      throw std::invalid_argument("set-joint-limits '" + limits_.joint +
                                  "': nothing to set; give bounds, a velocity or an "
                                  "acceleration (clear-joint-limits removes an override)");
    Slice s = capture(state);
    JointLimitOverride task = limits_;
    if (CellPart* root = freeRootOf(s.headers, limits_.joint)) {
      if (!limits_.lower.empty() || !limits_.upper.empty()) setRootBounds(*root, limits_);
      task.lower.clear();  // the part's, never an override
      task.upper.clear();
    }
    auto& list = s.task.jointLimits;
    const auto same = [&](const JointLimitOverride& l) { return l.joint == limits_.joint; };
    std::erase_if(list, same);
    if (!task.lower.empty() || !task.velocity.empty() || !task.acceleration.empty())
      list.push_back(std::move(task));
    ProjectState after = state;
    restore(after, s);
    checkTaskValuesOf(after.cell, limits_.joint);  // also builds the cell: refuses bad limits
    return s;
  }
  std::vector<Change> changes() const override { return {{ChangeKind::Task, ""}}; }

 private:
  /// A free root's translation bounds (x y for a planar root, x y z for a floating one).
  static void setRootBounds(CellPart& part, const JointLimitOverride& l) {
    const std::size_t n = part.rootJoint == JointType::Planar ? 2 : 3;
    if (l.lower.size() != n || l.upper.size() != n)
      throw std::invalid_argument(
          "set-joint-limits '" + l.joint + "': a " + toString(part.rootJoint) + " root takes " +
          std::to_string(n) + " lower and " + std::to_string(n) + " upper bounds (x y" +
          (n == 3 ? " z" : "") + "), got " + std::to_string(l.lower.size()) + " and " +
          std::to_string(l.upper.size()));
    Vector3 lower = Vector3::Zero(), upper = Vector3::Zero();
    for (std::size_t k = 0; k < n; ++k) lower[k] = l.lower[k], upper[k] = l.upper[k];
    for (int k = 0; k < 3; ++k)
      for (double v : {lower[k], upper[k]})
        if (const auto problem = io::finiteProblem(v))
          throw std::invalid_argument("set-joint-limits '" + l.joint + "': a bound " + *problem);
    if (const auto problem = io::boundsProblem(lower, upper))
      throw std::invalid_argument("set-joint-limits '" + l.joint + "': " + *problem);
    part.rootLower = lower;
    part.rootUpper = upper;
  }

  JointLimitOverride limits_;
};

class ClearJointLimits : public SliceCommand {
 public:
  explicit ClearJointLimits(std::string joint) : joint_(std::move(joint)) {}
  std::string type() const override { return "clear-joint-limits"; }
  json parameters() const override { return {{"joint", joint_}}; }
  std::string description() const override { return "clear the limits of '" + joint_ + "'"; }

 protected:
  Slice compute(const ProjectState& state) const override {
    Slice s = capture(state);
    if (!std::erase_if(s.task.jointLimits,
                       [&](const JointLimitOverride& l) { return l.joint == joint_; }))
      throw std::invalid_argument("clear-joint-limits: joint '" + joint_ +
                                  "' has no override ('afford info' lists them)");
    return s;
  }
  std::vector<Change> changes() const override { return {{ChangeKind::Task, ""}}; }

 private:
  std::string joint_;
};

class SetSpeedScaling : public SliceCommand {
 public:
  SetSpeedScaling(double velocity, double acceleration)
      : velocity_(velocity), acceleration_(acceleration) {}
  std::string type() const override { return "set-speed-scaling"; }
  json parameters() const override {
    return {{"velocity", velocity_}, {"acceleration", acceleration_}};
  }
  std::string description() const override { return "set the speed scaling"; }

 protected:
  Slice compute(const ProjectState& state) const override {
    for (const auto& [value, what] : {std::pair{velocity_, "the velocity scaling"},
                                      std::pair{acceleration_, "the acceleration scaling"}})
      if (const auto problem = io::scalingProblem(value, what))
        throw std::invalid_argument("set-speed-scaling: " + *problem);
    Slice s = capture(state);
    s.task.velocityScaling = velocity_;
    s.task.accelerationScaling = acceleration_;
    return s;
  }
  std::vector<Change> changes() const override { return {{ChangeKind::Task, ""}}; }

 private:
  double velocity_, acceleration_;
};

std::vector<double> doubles(const json& p, const char* name) {
  const json& v = parameter(p, name);
  if (!v.is_array())
    throw std::invalid_argument(std::string("command log: '") + name + "' is not a list");
  return v.get<std::vector<double>>();
}

}  // namespace

CommandPtr setJointLimits(JointLimitOverride limits) {
  return std::make_unique<SetJointLimits>(std::move(limits));
}
CommandPtr clearJointLimits(std::string joint) {
  return std::make_unique<ClearJointLimits>(std::move(joint));
}
CommandPtr setSpeedScaling(double velocityScaling, double accelerationScaling) {
  return std::make_unique<SetSpeedScaling>(velocityScaling, accelerationScaling);
}

CommandPtr limitCommandFromJson(const std::string& type, const json& p) {
  const auto joint = [&] {
    const json& v = parameter(p, "joint");
    if (!v.is_string()) throw std::invalid_argument("command log: 'joint' is not a string");
    return v.get<std::string>();
  };
  if (type == "set-joint-limits")
    return setJointLimits({joint(), doubles(p, "lower"), doubles(p, "upper"),
                           doubles(p, "velocity"), doubles(p, "acceleration")});
  if (type == "clear-joint-limits") return clearJointLimits(joint());
  if (type == "set-speed-scaling")
    return setSpeedScaling(parameter(p, "velocity").get<double>(),
                           parameter(p, "acceleration").get<double>());
  return nullptr;
}

}  // namespace afford::editor
