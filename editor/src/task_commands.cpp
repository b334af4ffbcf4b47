// The task-model commands: grasps of the initial and goal states, the complete goal
// configuration, locked joints, balance and projection settings (CellDescription::task).
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "afford/constraints/balance.hpp"
#include "afford/editor/commands.hpp"
#include "afford/graph/factory.hpp"
#include "afford/graph/grasp_state.hpp"
#include "afford/io/srdf.hpp"
#include "cell_access.hpp"

namespace afford::editor {

using nlohmann::json;

namespace {

/// The graph of `cell` with its rules and locks: what checks of state names go against.
std::shared_ptr<const Graph> graphOf(const CellDescription& cell) {
  GraphOptions go;
  go.rules = cell.graphRules;
  for (const LockedJoint& l : cell.task.lockedJoints)
    go.lockedJoints.push_back({l.joint, l.states});
  go.stateRules = cell.task.stateRules;
  return buildGraph(buildCell(cell, importOptions()).model, go);
}

json toJson(const std::vector<HeldHandle>& grasps) {
  json list = json::array();
  for (const HeldHandle& g : grasps) list.push_back({{"gripper", g.gripper}, {"handle", g.handle}});
  return list;
}

std::string text(const json& v, const char* what) {
  if (!v.is_string())
    throw std::invalid_argument(std::string("command log: '") + what + "' is not a string");
  return v.get<std::string>();
}

class SetTaskGrasps : public SliceCommand {
 public:
  SetTaskGrasps(JointRole role, std::vector<HeldHandle> grasps)
      : role_(role), grasps_(std::move(grasps)) {}
  std::string type() const override { return "set-grasps"; }
  json parameters() const override {
    return {{"role", toString(role_)}, {"grasps", toJson(grasps_)}};
  }
  std::string description() const override {
    return std::string("set the ") + toString(role_) + " grasps";
  }

 protected:
  Slice compute(const ProjectState& state) const override {
    graspStateOf(*graphOf(state.cell), grasps_);
    Slice s = capture(state);
    (role_ == JointRole::Goal ? s.task.goalGrasps : s.task.initialGrasps) = grasps_;
    return s;
  }
  std::vector<Change> changes() const override { return {{ChangeKind::Task, ""}}; }

 private:
  JointRole role_;
  std::vector<HeldHandle> grasps_;
};

class SetGoalConfiguration : public SliceCommand {
 public:
  explicit SetGoalConfiguration(std::map<std::string, std::vector<double>> values)
      : values_(std::move(values)) {}
  std::string type() const override { return "set-goal-configuration"; }
  json parameters() const override { return {{"values", values_}}; }
  std::string description() const override { return "set the goal configuration"; }

 protected:
  Slice compute(const ProjectState& state) const override {
    const Cell cell = buildCell(state.cell, importOptions());
    Vector q = cell.initialConfiguration;
    for (const auto& [joint, values] : values_) {
      const auto j = cell.model->findJoint(joint);
      if (!j) throw std::invalid_argument("goal configuration: no joint '" + joint + "'");
      setJointConfiguration(*cell.model, *j, values, q);
    }
    Slice s = capture(state);
    s.task.goalConfiguration = values_;
    return s;
  }
  std::vector<Change> changes() const override { return {{ChangeKind::Task, ""}}; }

 private:
  std::map<std::string, std::vector<double>> values_;
};

class LockJoint : public SliceCommand {
 public:
  explicit LockJoint(LockedJoint lock) : lock_(std::move(lock)) {}
  std::string type() const override { return "lock-joint"; }
  json parameters() const override {
    return {{"joint", lock_.joint}, {"values", lock_.values}, {"states", lock_.states}};
  }
  std::string description() const override { return "lock joint '" + lock_.joint + "'"; }

 protected:
  Slice compute(const ProjectState& state) const override {
    const Cell cell = buildCell(state.cell, importOptions());
    const auto j = cell.model->findJoint(lock_.joint);
    if (!j) throw std::invalid_argument("lock-joint: no joint '" + lock_.joint + "' in the cell");
    checkWithinLimits(*cell.model, *j, lock_.values, "lock-joint '" + lock_.joint + "'");
    Slice s = capture(state);
    auto& locks = s.task.lockedJoints;
    const auto same = [&](const LockedJoint& l) { return l.joint == lock_.joint; };
    if (auto it = std::find_if(locks.begin(), locks.end(), same); it != locks.end())
      *it = lock_;
    else
      locks.push_back(lock_);
    CellDescription after = state.cell;
    after.task = s.task;
    graphOf(after);  // refuses state names the graph does not have
    return s;
  }
  std::vector<Change> changes() const override { return {{ChangeKind::Task, ""}}; }

 private:
  LockedJoint lock_;
};

class SetNamedState : public SliceCommand {
 public:
  SetNamedState(std::string prefix, std::string state, NamedStateRole role)
      : prefix_(std::move(prefix)), state_(std::move(state)), role_(role) {}
  std::string type() const override { return "set-state"; }
  json parameters() const override {
    return {{"prefix", prefix_}, {"state", state_}, {"role", toString(role_)}};
  }
  std::string description() const override {
    return std::string("set ") + toString(role_) + " configuration of '" + prefix_ + "' to '" +
           state_ + "'";
  }

 protected:
  Slice compute(const ProjectState& state) const override {
    const CellPart& part = state.cell.parts[partIndex(state.cell, prefix_)];
    const SemanticDescription srdf = part.source.srdf.empty()
                                         ? SemanticDescription()
                                         : parseSrdfString(part.source.srdf, part.source.srdfName);
    const GroupStateDescription* named = nullptr;
    std::string names;
    for (const GroupStateDescription& g : srdf.groupStates) {
      if (g.name == state_) named = &g;
      names += (names.empty() ? "" : ", ") + g.name;
    }
    if (!named)
      throw std::invalid_argument(
          "set-state: part '" + prefix_ + "' has no named configuration '" + state_ +
          "' (its SRDF group_states: " + (names.empty() ? std::string("none") : names) + ")");
    const Cell cell = buildCell(state.cell, importOptions());
    Slice s = capture(state);
    for (const auto& [local, values] : named->jointValues) {
      const std::string joint = prefix_ + "/" + local;
      const auto j = cell.model->findJoint(joint);
      if (!j)
        throw std::invalid_argument("set-state '" + state_ + "': joint '" + joint +
                                    "' is not a moving joint of the cell (fixed, a mimic joint "
                                    "or frozen in an environment)");
      checkWithinLimits(*cell.model, *j, values, "set-state '" + state_ + "'");
      if (role_ != NamedStateRole::Goal) s.initialJointValues[joint] = values;
      if (role_ != NamedStateRole::Initial) s.goalJointValues[joint] = values;
    }
    return s;
  }
  std::vector<Change> changes() const override { return {{ChangeKind::Task, prefix_}}; }

 private:
  std::string prefix_, state_;
  NamedStateRole role_;
};

class UnlockJoint : public SliceCommand {
 public:
  explicit UnlockJoint(std::string joint) : joint_(std::move(joint)) {}
  std::string type() const override { return "unlock-joint"; }
  json parameters() const override { return {{"joint", joint_}}; }
  std::string description() const override { return "unlock joint '" + joint_ + "'"; }

 protected:
  Slice compute(const ProjectState& state) const override {
    Slice s = capture(state);
    if (!std::erase_if(s.task.lockedJoints,
                       [&](const LockedJoint& l) { return l.joint == joint_; }))
      throw std::invalid_argument("unlock-joint: joint '" + joint_ + "' is not locked");
    return s;
  }
  std::vector<Change> changes() const override { return {{ChangeKind::Task, ""}}; }

 private:
  std::string joint_;
};

class SetStateRules : public SliceCommand {
 public:
  explicit SetStateRules(std::vector<StateRule> rules) : rules_(std::move(rules)) {}
  std::string type() const override { return "set-state-rules"; }
  json parameters() const override {
    json list = json::array();
    for (const StateRule& r : rules_)
      list.push_back({{"grippers", r.grippers}, {"handles", r.handles}, {"allow", r.allow}});
    return {{"rules", list}};
  }
  std::string description() const override { return "set the state rules"; }

 protected:
  Slice compute(const ProjectState& state) const override {
    Slice s = capture(state);
    s.task.stateRules = rules_;
    CellDescription after = state.cell;
    after.task = s.task;
    // Refuses bad patterns, and rules that leave no state or exclude the task's own states.
    const auto graph = graphOf(after);
    graspStateOf(*graph, after.task.initialGrasps);
    graspStateOf(*graph, after.task.goalGrasps);
    return s;
  }
  std::vector<Change> changes() const override { return {{ChangeKind::Task, ""}}; }

 private:
  std::vector<StateRule> rules_;
};

json toJson(const BalanceConstraint& b) {
  return {{"robot", b.robot},
          {"leftFoot", b.leftFoot},
          {"rightFoot", b.rightFoot},
          {"comOf", b.comOf},
          {"comMask", b.comMask}};
}

class SetBalance : public SliceCommand {
 public:
  explicit SetBalance(BalanceConstraint balance) : balance_(std::move(balance)) {}
  std::string type() const override { return "set-balance"; }
  json parameters() const override { return toJson(balance_); }
  std::string description() const override { return "balance '" + balance_.robot + "'"; }

 protected:
  Slice compute(const ProjectState& state) const override {
    const Cell cell = buildCell(state.cell, importOptions());
    // Refuses unknown names, feet off the robot and a robot without inertials.
    balanceConstraints(*cell.model, balance_, cell.initialConfiguration);
    Slice s = capture(state);
    auto& list = s.task.balance;
    const auto same = [&](const BalanceConstraint& b) { return b.robot == balance_.robot; };
    if (auto it = std::find_if(list.begin(), list.end(), same); it != list.end())
      *it = balance_;
    else
      list.push_back(balance_);
    return s;
  }
  std::vector<Change> changes() const override { return {{ChangeKind::Task, ""}}; }

 private:
  BalanceConstraint balance_;
};

class RemoveBalance : public SliceCommand {
 public:
  explicit RemoveBalance(std::string robot) : robot_(std::move(robot)) {}
  std::string type() const override { return "remove-balance"; }
  json parameters() const override { return {{"robot", robot_}}; }
  std::string description() const override { return "stop balancing '" + robot_ + "'"; }

 protected:
  Slice compute(const ProjectState& state) const override {
    Slice s = capture(state);
    if (!std::erase_if(s.task.balance,
                       [&](const BalanceConstraint& b) { return b.robot == robot_; }))
      throw std::invalid_argument("remove-balance: robot '" + robot_ + "' is not balanced");
    return s;
  }
  std::vector<Change> changes() const override { return {{ChangeKind::Task, ""}}; }

 private:
  std::string robot_;
};

class SetProjectionSettings : public SliceCommand {
 public:
  SetProjectionSettings(double tolerance, std::optional<double> threshold,
                        std::optional<int> iterations)
      : tolerance_(tolerance), threshold_(threshold), iterations_(iterations) {}
  std::string type() const override { return "set-projection"; }
  json parameters() const override {
    return {{"tolerance", tolerance_},
            {"errorThreshold", threshold_ ? json(*threshold_) : json()},
            {"maxIterations", iterations_ ? json(*iterations_) : json()}};
  }
  std::string description() const override { return "set the projection settings"; }

 protected:
  Slice compute(const ProjectState& state) const override {
    if (!(tolerance_ >= 0.0) || !std::isfinite(tolerance_))
      throw std::invalid_argument("projection tolerance " + std::to_string(tolerance_) +
                                  " (must be finite and >= 0)");
    if (threshold_ && !(*threshold_ > 0.0))
      throw std::invalid_argument("projection error threshold " + std::to_string(*threshold_) +
                                  " (must be > 0)");
    if (iterations_ && *iterations_ < 1)
      throw std::invalid_argument("projection iteration cap " + std::to_string(*iterations_) +
                                  " (must be >= 1)");
    Slice s = capture(state);
    s.task.projectionTolerance = tolerance_;
    s.task.errorThreshold = threshold_;
    s.task.maxProjectionIterations = iterations_;
    return s;
  }
  std::vector<Change> changes() const override { return {{ChangeKind::Task, ""}}; }

 private:
  double tolerance_;
  std::optional<double> threshold_;
  std::optional<int> iterations_;
};

}  // namespace

CommandPtr setTaskGrasps(JointRole role, std::vector<HeldHandle> grasps) {
  return std::make_unique<SetTaskGrasps>(role, std::move(grasps));
}
CommandPtr setGoalConfiguration(std::map<std::string, std::vector<double>> values) {
  return std::make_unique<SetGoalConfiguration>(std::move(values));
}
CommandPtr lockJoint(LockedJoint lock) {
  return std::make_unique<LockJoint>(std::move(lock));
}
const char* toString(NamedStateRole role) {
  switch (role) {
    case NamedStateRole::Initial:
      return "initial";
    case NamedStateRole::Goal:
      return "goal";
    case NamedStateRole::Home:
      return "home";
  }
  return "?";
}
NamedStateRole namedStateRoleFromString(const std::string& text) {
  for (NamedStateRole r : {NamedStateRole::Initial, NamedStateRole::Goal, NamedStateRole::Home})
    if (text == toString(r)) return r;
  throw std::invalid_argument("'" + text +
                              "' is not a role of a named configuration (initial, "
                              "goal or home)");
}
CommandPtr setNamedState(std::string prefix, std::string state, NamedStateRole role) {
  return std::make_unique<SetNamedState>(std::move(prefix), std::move(state), role);
}
CommandPtr unlockJoint(std::string joint) {
  return std::make_unique<UnlockJoint>(std::move(joint));
}
CommandPtr setStateRules(std::vector<StateRule> rules) {
  return std::make_unique<SetStateRules>(std::move(rules));
}
CommandPtr setProjectionSettings(double tolerance, std::optional<double> errorThreshold,
                                 std::optional<int> maxIterations) {
  return std::make_unique<SetProjectionSettings>(tolerance, errorThreshold, maxIterations);
}
CommandPtr setBalance(BalanceConstraint balance) {
  return std::make_unique<SetBalance>(std::move(balance));
}
CommandPtr removeBalance(std::string robot) {
  return std::make_unique<RemoveBalance>(std::move(robot));
}

CommandPtr taskCommandFromJson(const std::string& type, const json& p) {
  if (type == "set-grasps") {
    std::vector<HeldHandle> grasps;
    for (const json& g : parameter(p, "grasps"))
      grasps.push_back(
          {text(parameter(g, "gripper"), "gripper"), text(parameter(g, "handle"), "handle")});
    return setTaskGrasps(jointRoleFromString(text(parameter(p, "role"), "role")),
                         std::move(grasps));
  }
  if (type == "set-goal-configuration")
    return setGoalConfiguration(
        parameter(p, "values").get<std::map<std::string, std::vector<double>>>());
  if (type == "lock-joint")
    return lockJoint({text(parameter(p, "joint"), "joint"),
                      parameter(p, "values").get<std::vector<double>>(),
                      parameter(p, "states").get<std::vector<std::string>>()});
  if (type == "set-state-rules") {
    std::vector<StateRule> rules;
    for (const json& r : parameter(p, "rules"))
      rules.push_back({parameter(r, "grippers").get<std::vector<std::string>>(),
                       parameter(r, "handles").get<std::vector<std::string>>(),
                       parameter(r, "allow").get<bool>()});
    return setStateRules(std::move(rules));
  }
  if (type == "unlock-joint") return unlockJoint(text(parameter(p, "joint"), "joint"));
  if (type == "set-balance")
    return setBalance({text(parameter(p, "robot"), "robot"),
                       text(parameter(p, "leftFoot"), "leftFoot"),
                       text(parameter(p, "rightFoot"), "rightFoot"),
                       parameter(p, "comOf").get<std::vector<std::string>>(),
                       parameter(p, "comMask").get<std::array<bool, 3>>()});
  if (type == "remove-balance") return removeBalance(text(parameter(p, "robot"), "robot"));
  if (type == "set-state")
    return setNamedState(text(parameter(p, "prefix"), "prefix"),
                         text(parameter(p, "state"), "state"),
                         namedStateRoleFromString(text(parameter(p, "role"), "role")));
  if (type == "set-projection") {
    const json& t = parameter(p, "errorThreshold");
    const json& i = parameter(p, "maxIterations");
    return setProjectionSettings(parameter(p, "tolerance").get<double>(),
                                 t.is_null() ? std::nullopt : std::optional(t.get<double>()),
                                 i.is_null() ? std::nullopt : std::optional(i.get<int>()));
  }
  return nullptr;
}

}  // namespace afford::editor
