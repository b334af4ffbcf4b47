#include "afford/editor/commands.hpp"

#include <cmath>
#include <stdexcept>

#include "afford/editor/serialization.hpp"
#include "afford/editor/task_solvers.hpp"
#include "afford/graph/factory.hpp"
#include "afford/io/urdf.hpp"
#include "afford/io/value_check.hpp"
#include "afford/model/finger_joints.hpp"
#include "cell_access.hpp"

namespace afford::editor {

using nlohmann::json;

const char* toString(JointRole role) {
  return role == JointRole::Goal ? "goal" : "initial";
}

JointRole jointRoleFromString(const std::string& text) {
  if (text == "initial") return JointRole::Initial;
  if (text == "goal") return JointRole::Goal;
  throw std::invalid_argument("joint role '" + text + "' (initial or goal)");
}

namespace {

// The checks of afford/io/value_check.hpp, which imports and project loads apply too: a
// command sets nothing a later load of the project would refuse.
void refuseIf(const std::optional<std::string>& problem, const std::string& what) {
  if (problem) throw std::invalid_argument(what + " " + *problem);
}

void checkPose(const SE3& pose, const std::string& what) {
  refuseIf(io::poseProblem(pose), what);
}

void checkPrefix(const CellDescription& cell, const std::string& prefix, const char* what) {
  if (prefix.empty() || prefix.find('/') != std::string::npos ||
      prefix.find_first_of(" \t\n") != std::string::npos)
    throw std::invalid_argument(std::string(what) + " '" + prefix +
                                "' (a part prefix is not empty and has no '/' or space)");
  for (const CellPart& p : cell.parts)
    if (p.prefix == prefix)
      throw std::invalid_argument(std::string(what) + " '" + prefix +
                                  "' is already the prefix of a part");
}

// ---------------------------------------------------------------------------------------------
// Models

class ImportPart : public Command {
 public:
  explicit ImportPart(CellPart part) : part_(std::move(part)) {}
  std::string type() const override {
    switch (part_.kind) {
      case PartKind::Robot:
        return "import-robot";
      case PartKind::Object:
        return "import-object";
      case PartKind::Environment:
        return "import-environment";
    }
    return "import";
  }
  json parameters() const override { return {{"part", toJson(part_)}}; }
  std::string description() const override {
    return std::string("import ") + toString(part_.kind) + " '" + part_.prefix + "'";
  }

 protected:
  std::vector<Change> doApply(ProjectState& state) override {
    checkPrefix(state.cell, part_.prefix, "part prefix");
    checkPose(part_.basePose, "the base pose of part '" + part_.prefix + "'");
    // Parse it alone, as buildCell will in the whole cell (URDF, SRDF, embedded meshes).
    CellDescription alone;
    alone.parts.push_back(part_);
    buildCell(alone, importOptions());
    return doRedo(state);
  }
  std::vector<Change> doRedo(ProjectState& state) override {
    state.cell.parts.push_back(part_);
    return {{ChangeKind::Model, part_.prefix}};
  }
  std::vector<Change> doUndo(ProjectState& state) override {
    state.cell.parts.pop_back();
    return {{ChangeKind::Model, part_.prefix}};
  }

 private:
  CellPart part_;
};

class RemovePart : public Command {
 public:
  explicit RemovePart(std::string prefix) : prefix_(std::move(prefix)) {}
  std::string type() const override { return "remove"; }
  json parameters() const override { return {{"prefix", prefix_}}; }
  std::string description() const override { return "remove part '" + prefix_ + "'"; }

 protected:
  std::vector<Change> doApply(ProjectState& state) override {
    index_ = partIndex(state.cell, prefix_);
    before_ = capture(state);
    after_ = before_;
    after_.headers.erase(after_.headers.begin() + long(index_));
    const std::string p = prefix_ + "/";
    for (auto* values : {&after_.initialJointValues, &after_.goalJointValues})
      std::erase_if(*values, [&](const auto& e) { return e.first.starts_with(p); });
    std::erase_if(after_.graphWeights,
                  [&](const auto& e) { return mentionsPrefix(e.first, prefix_); });
    removePrefixFromTask(after_.task, prefix_);
    return doRedo(state);
  }
  std::vector<Change> doRedo(ProjectState& state) override {
    removed_ = std::move(state.cell.parts[index_]);
    state.cell.parts.erase(state.cell.parts.begin() + long(index_));
    restore(state, after_);
    return {{ChangeKind::Model, prefix_}, {ChangeKind::Task, ""}};
  }
  std::vector<Change> doUndo(ProjectState& state) override {
    state.cell.parts.insert(state.cell.parts.begin() + long(index_), std::move(removed_));
    restore(state, before_);
    return {{ChangeKind::Model, prefix_}, {ChangeKind::Task, ""}};
  }

 private:
  std::string prefix_;
  std::size_t index_ = 0;
  CellPart removed_;
  Slice before_, after_;
};

class RenamePart : public SliceCommand {
 public:
  RenamePart(std::string from, std::string to) : from_(std::move(from)), to_(std::move(to)) {}
  std::string type() const override { return "rename"; }
  json parameters() const override { return {{"from", from_}, {"to", to_}}; }
  std::string description() const override {
    return "rename part '" + from_ + "' to '" + to_ + "'";
  }

 protected:
  Slice compute(const ProjectState& state) const override {
    const std::size_t i = partIndex(state.cell, from_);
    checkPrefix(state.cell, to_, "new prefix");
    Slice s = capture(state);
    s.headers[i].prefix = to_;
    for (auto* values : {&s.initialJointValues, &s.goalJointValues}) {
      std::map<std::string, std::vector<double>> renamed;
      for (auto& [joint, v] : *values) renamed[renamePrefixIn(joint, from_, to_)] = v;
      *values = std::move(renamed);
    }
    for (GraphRule& r : s.graphRules) {
      r.grippers = renamePrefixIn(r.grippers, from_, to_);
      r.handles = renamePrefixIn(r.handles, from_, to_);
    }
    std::map<std::string, double> weights;
    for (auto& [name, w] : s.graphWeights) weights[renamePrefixIn(name, from_, to_)] = w;
    s.graphWeights = std::move(weights);
    renamePrefixInTask(s.task, from_, to_);
    return s;
  }
  std::vector<Change> changes() const override {
    return {{ChangeKind::Model, to_}, {ChangeKind::Task, ""}};
  }

 private:
  std::string from_, to_;
};

class SetBasePose : public SliceCommand {
 public:
  SetBasePose(std::string prefix, SE3 pose) : prefix_(std::move(prefix)), pose_(pose) {}
  std::string type() const override { return "set-pose"; }
  json parameters() const override { return {{"prefix", prefix_}, {"pose", toJson(pose_)}}; }
  std::string description() const override { return "move part '" + prefix_ + "'"; }

 protected:
  Slice compute(const ProjectState& state) const override {
    const std::size_t i = partIndex(state.cell, prefix_);
    checkPose(pose_, "the pose of part '" + prefix_ + "'");
    Slice s = capture(state);
    s.headers[i].basePose = pose_;
    return s;
  }
  std::vector<Change> changes() const override { return {{ChangeKind::Model, prefix_}}; }
  bool doMergeWith(const Command& next) override {
    const auto* n = dynamic_cast<const SetBasePose*>(&next);
    if (!n || n->prefix_ != prefix_) return false;
    pose_ = n->pose_;
    takeEndOf(*n);
    return true;
  }

 private:
  std::string prefix_;
  SE3 pose_;
};

class SetCellInfo : public SliceCommand {
 public:
  SetCellInfo(std::string name, std::string summary)
      : name_(std::move(name)), summary_(std::move(summary)) {}
  std::string type() const override { return "set-info"; }
  json parameters() const override { return {{"name", name_}, {"summary", summary_}}; }
  std::string description() const override { return "rename the cell '" + name_ + "'"; }

 protected:
  Slice compute(const ProjectState& state) const override {
    Slice s = capture(state);
    s.name = name_;
    s.summary = summary_;
    return s;
  }
  std::vector<Change> changes() const override { return {{ChangeKind::Task, ""}}; }

 private:
  std::string name_, summary_;
};

// ---------------------------------------------------------------------------------------------
// Annotations: one template over the three kinds.

enum class Operation { Add, Edit, Remove };

template <typename A>
struct Kind;
template <>
struct Kind<GripperAnnotation> {
  static constexpr const char* name = "gripper";
  static std::vector<GripperAnnotation>& list(PartAnnotations& a) { return a.grippers; }
  static json toJson(const GripperAnnotation& g) { return editor::toJson(g); }
  static GripperAnnotation fromJson(const json& j) { return gripperFromJson(j); }
  static void check(const RobotDescription& robot, const GripperAnnotation& g,
                    const std::string& who) {
    checkLink(robot, g.link, who);
    checkPose(g.position, who + " position");
    refuseIf(io::clearanceProblem(g.clearance), who + ":");
    for (const std::string& l : g.disabledCollisionLinks) checkLink(robot, l, who);
    for (const FingerJoint& f : g.fingers) checkFingerJoint(robot, f, who);
  }
};
template <>
struct Kind<HandleAnnotation> {
  static constexpr const char* name = "handle";
  static std::vector<HandleAnnotation>& list(PartAnnotations& a) { return a.handles; }
  static json toJson(const HandleAnnotation& h) { return editor::toJson(h); }
  static HandleAnnotation fromJson(const json& j) { return handleFromJson(j); }
  static void check(const RobotDescription& robot, const HandleAnnotation& h,
                    const std::string& who) {
    checkLink(robot, h.link, who);
    checkPose(h.position, who + " position");
    refuseIf(io::clearanceProblem(h.clearance), who + ":");
    refuseIf(io::directionProblem(h.approachingDirection, "approaching direction"), who);
  }
};
template <>
struct Kind<ContactAnnotation> {
  static constexpr const char* name = "contact";
  static std::vector<ContactAnnotation>& list(PartAnnotations& a) { return a.contacts; }
  static json toJson(const ContactAnnotation& c) { return editor::toJson(c); }
  static ContactAnnotation fromJson(const json& j) { return contactFromJson(j); }
  static void check(const RobotDescription& robot, const ContactAnnotation& c,
                    const std::string& who) {
    checkLink(robot, c.link, who);
    for (std::size_t k = 0; k < c.points.size(); ++k)
      for (int axis = 0; axis < 3; ++axis)
        refuseIf(io::finiteProblem(c.points[k][axis]), who + " point " + std::to_string(k));
    if (c.polygons.empty()) throw std::invalid_argument(who + " has no polygon");
    for (std::size_t k = 0; k < c.polygons.size(); ++k)
      refuseIf(io::polygonProblem(c.polygons[k], c.points.size()),
               who + " polygon " + std::to_string(k) + ":");
  }
};

template <typename A>
class AnnotationEdit : public SliceCommand {
  using K = Kind<A>;

 public:
  AnnotationEdit(Operation op, std::string prefix, std::string name, A value)
      : op_(op), prefix_(std::move(prefix)), name_(std::move(name)), value_(std::move(value)) {}
  std::string type() const override {
    const char* verb = op_ == Operation::Add    ? "add-"
                       : op_ == Operation::Edit ? "edit-"
                                                : "remove-";
    return verb + std::string(K::name);
  }
  json parameters() const override {
    json p = {{"prefix", prefix_}};
    if (op_ != Operation::Add) p["name"] = name_;
    if (op_ != Operation::Remove) p[K::name] = K::toJson(value_);
    return p;
  }
  std::string description() const override {
    const char* verb = op_ == Operation::Add    ? "add "
                       : op_ == Operation::Edit ? "edit "
                                                : "remove ";
    return verb + std::string(K::name) + " '" + prefix_ + "/" +
           (op_ == Operation::Add ? value_.name : name_) + "'";
  }

 protected:
  Slice compute(const ProjectState& state) const override {
    const std::size_t i = partIndex(state.cell, prefix_);
    Slice s = capture(state);
    PartAnnotations annotations = editableAnnotations(state.cell.parts[i]);
    auto& list = K::list(annotations);
    const auto named = [&](const std::string& n) {
      return std::find_if(list.begin(), list.end(), [&](const A& a) { return a.name == n; });
    };
    const std::string who = std::string(K::name) + " '" + prefix_ + "/";
    if (op_ != Operation::Add && named(name_) == list.end())
      throw std::invalid_argument("part '" + prefix_ + "' has no " + K::name + " '" + name_ + "'");
    if (op_ != Operation::Remove) {
      if (value_.name.empty()) throw std::invalid_argument(std::string(K::name) + " name is empty");
      const auto other = named(value_.name);
      if (other != list.end() && (op_ == Operation::Add || other->name != name_))
        throw std::invalid_argument("part '" + prefix_ + "' already has a " + K::name + " '" +
                                    value_.name + "'");
      K::check(robotOf(state.cell.parts[i]), value_, who + value_.name + "'");
    }
    switch (op_) {
      case Operation::Add:
        list.push_back(value_);
        break;
      case Operation::Edit:
        *named(name_) = value_;
        break;
      case Operation::Remove:
        list.erase(named(name_));
        break;
    }
    s.headers[i].annotations = std::move(annotations);
    return s;
  }
  std::vector<Change> changes() const override { return {{ChangeKind::Annotation, prefix_}}; }
  bool doMergeWith(const Command& next) override {
    const auto* n = dynamic_cast<const AnnotationEdit*>(&next);
    // Dragging a frame: successive edits of one annotation (the drag keeps its name).
    if (op_ != Operation::Edit || !n || n->op_ != Operation::Edit || n->prefix_ != prefix_ ||
        n->name_ != value_.name)
      return false;
    value_ = n->value_;
    takeEndOf(*n);
    return true;
  }

 private:
  Operation op_;
  std::string prefix_, name_;
  A value_;
};

// ---------------------------------------------------------------------------------------------
// Task

std::map<std::string, std::vector<double>>& valuesOf(Slice& s, JointRole role) {
  return role == JointRole::Goal ? s.goalJointValues : s.initialJointValues;
}

class SetJointValues : public SliceCommand {
 public:
  SetJointValues(JointRole role, std::string joint, std::vector<double> values)
      : role_(role), joint_(std::move(joint)), values_(std::move(values)) {}
  std::string type() const override { return "set-joint"; }
  json parameters() const override {
    return {{"role", toString(role_)}, {"joint", joint_}, {"values", values_}};
  }
  std::string description() const override {
    return std::string("set ") + toString(role_) + " value of '" + joint_ + "'";
  }

 protected:
  Slice compute(const ProjectState& state) const override {
    Slice s = capture(state);
    auto& values = valuesOf(s, role_);
    if (values_.empty()) {
      if (!values.erase(joint_))
        throw std::invalid_argument(std::string("joint '") + joint_ + "' has no " +
                                    toString(role_) + " value to remove");
      return s;
    }
    const Cell cell = buildCell(state.cell, importOptions());
    const auto j = cell.model->findJoint(joint_);
    if (!j) throw std::invalid_argument("the cell has no joint '" + joint_ + "'");
    Vector q = cell.initialConfiguration;
    setJointConfiguration(*cell.model, *j, values_, q);  // checks the count and NaN
    values[joint_] = values_;
    return s;
  }
  std::vector<Change> changes() const override { return {{ChangeKind::Task, ""}}; }
  bool doMergeWith(const Command& next) override {
    const auto* n = dynamic_cast<const SetJointValues*>(&next);
    if (!n || n->role_ != role_ || n->joint_ != joint_ || values_.empty() || n->values_.empty())
      return false;
    values_ = n->values_;
    takeEndOf(*n);
    return true;
  }

 private:
  JointRole role_;
  std::string joint_;
  std::vector<double> values_;
};

class SetObjectPose : public SliceCommand {
 public:
  SetObjectPose(JointRole role, std::string prefix, SE3 pose)
      : role_(role), prefix_(std::move(prefix)), pose_(pose) {}
  std::string type() const override { return "set-object-pose"; }
  json parameters() const override {
    return {{"role", toString(role_)}, {"prefix", prefix_}, {"pose", toJson(pose_)}};
  }
  std::string description() const override {
    return std::string("set ") + toString(role_) + " pose of '" + prefix_ + "'";
  }

 protected:
  Slice compute(const ProjectState& state) const override {
    const CellPart& part = state.cell.parts[partIndex(state.cell, prefix_)];
    checkPose(pose_, "the pose of object '" + prefix_ + "'");
    Slice s = capture(state);
    valuesOf(s, role_)[prefix_ + "/root_joint"] = rootJointValues(part, pose_);
    return s;
  }
  std::vector<Change> changes() const override { return {{ChangeKind::Task, prefix_}}; }
  bool doMergeWith(const Command& next) override {
    const auto* n = dynamic_cast<const SetObjectPose*>(&next);
    if (!n || n->role_ != role_ || n->prefix_ != prefix_) return false;
    pose_ = n->pose_;
    takeEndOf(*n);
    return true;
  }

 private:
  JointRole role_;
  std::string prefix_;
  SE3 pose_;
};

class PlaceObject : public SliceCommand {
 public:
  explicit PlaceObject(PlaceRequest r) : r_(std::move(r)) {}
  std::string type() const override { return "place"; }
  json parameters() const override {
    return {{"object", r_.object},
            {"objectContact", r_.objectContact},
            {"support", r_.support},
            {"x", r_.x},
            {"y", r_.y},
            {"yaw", r_.yaw},
            {"role", toString(r_.role)}};
  }
  std::string description() const override {
    return "place '" + r_.object + "' on '" + r_.support + "'";
  }

 protected:
  Slice compute(const ProjectState& state) const override {
    // For a goal, place from the goal values already set (other objects where they end).
    CellDescription cell = state.cell;
    if (r_.role == JointRole::Goal)
      for (const auto& [joint, v] : cell.goalJointValues) cell.initialJointValues[joint] = v;
    const PlacementResult placed = solvePlacement(cell, r_);
    Slice s = capture(state);
    valuesOf(s, r_.role)[placed.rootJoint] = placed.jointValues;
    return s;
  }
  std::vector<Change> changes() const override { return {{ChangeKind::Task, r_.object}}; }

 private:
  PlaceRequest r_;
};

class GraspHandle : public SliceCommand {
 public:
  explicit GraspHandle(GraspRequest r) : r_(std::move(r)) {}
  std::string type() const override { return "grasp"; }
  json parameters() const override {
    return {{"gripper", r_.gripper},
            {"handle", r_.handle},
            {"seed", r_.seed},
            {"attempts", r_.attempts}};
  }
  std::string description() const override {
    return "grasp '" + r_.handle + "' with '" + r_.gripper + "'";
  }

 protected:
  Slice compute(const ProjectState& state) const override {
    const GraspResult grasp = solveGrasp(state.cell, r_);
    Slice s = capture(state);
    for (const auto& [joint, v] : grasp.jointValues) s.initialJointValues[joint] = v;
    return s;
  }
  std::vector<Change> changes() const override { return {{ChangeKind::Task, ""}}; }

 private:
  GraspRequest r_;
};

class SetGraphRules : public SliceCommand {
 public:
  explicit SetGraphRules(std::vector<GraphRule> rules) : rules_(std::move(rules)) {}
  std::string type() const override { return "set-rules"; }
  json parameters() const override {
    json list = json::array();
    for (const GraphRule& r : rules_) list.push_back(toJson(r));
    return {{"rules", list}};
  }
  std::string description() const override { return "set the graph rules"; }

 protected:
  Slice compute(const ProjectState& state) const override {
    for (const GraphRule& r : rules_)
      for (const std::string* pattern : {&r.grippers, &r.handles}) {
        checkRulePattern(*pattern);
      }
    Slice s = capture(state);
    s.graphRules = rules_;
    return s;
  }
  std::vector<Change> changes() const override { return {{ChangeKind::Task, ""}}; }

 private:
  std::vector<GraphRule> rules_;
};

class SetGraphWeight : public SliceCommand {
 public:
  SetGraphWeight(std::string name, std::optional<double> weight)
      : name_(std::move(name)), weight_(weight) {}
  std::string type() const override { return "set-weight"; }
  json parameters() const override {
    return {{"name", name_}, {"weight", weight_ ? json(*weight_) : json()}};
  }
  std::string description() const override { return "set the weight of '" + name_ + "'"; }

 protected:
  Slice compute(const ProjectState& state) const override {
    Slice s = capture(state);
    if (!weight_) {
      if (!s.graphWeights.erase(name_))
        throw std::invalid_argument("graph weight '" + name_ + "' is not set");
      return s;
    }
    refuseIf(io::weightProblem(*weight_), "graph weight of '" + name_ + "':");
    s.graphWeights[name_] = *weight_;
    // buildGraph refuses names it does not make: check against the graph of this cell.
    GraphOptions go;
    go.rules = state.cell.graphRules;
    go.weights = s.graphWeights;
    buildGraph(buildCell(state.cell, importOptions()).model, go);
    return s;
  }
  std::vector<Change> changes() const override { return {{ChangeKind::Task, ""}}; }

 private:
  std::string name_;
  std::optional<double> weight_;
};

class SetSolveSettings : public SliceCommand {
 public:
  explicit SetSolveSettings(SolveSettings settings) : settings_(std::move(settings)) {}
  std::string type() const override { return "set-planner"; }
  json parameters() const override { return {{"settings", toJson(settings_)}}; }
  std::string description() const override { return "set planner '" + settings_.planner + "'"; }

 protected:
  Slice compute(const ProjectState& state) const override {
    validate(settings_);
    Slice s = capture(state);
    s.settings = settings_;
    return s;
  }
  std::vector<Change> changes() const override { return {{ChangeKind::Settings, ""}}; }

 private:
  SolveSettings settings_;
};

}  // namespace

const json& parameter(const json& p, const char* name) {
  if (!p.is_object() || !p.contains(name))
    throw std::invalid_argument(std::string("command log: missing parameter '") + name + "'");
  return p.at(name);
}

CommandPtr importPart(CellPart part) {
  return std::make_unique<ImportPart>(std::move(part));
}
CommandPtr removePart(std::string prefix) {
  return std::make_unique<RemovePart>(std::move(prefix));
}
CommandPtr renamePart(std::string from, std::string to) {
  return std::make_unique<RenamePart>(std::move(from), std::move(to));
}
CommandPtr setBasePose(std::string prefix, SE3 pose) {
  return std::make_unique<SetBasePose>(std::move(prefix), pose);
}
CommandPtr setCellInfo(std::string name, std::string summary) {
  return std::make_unique<SetCellInfo>(std::move(name), std::move(summary));
}
CommandPtr addGripper(std::string prefix, GripperAnnotation g) {
  return std::make_unique<AnnotationEdit<GripperAnnotation>>(Operation::Add, std::move(prefix), "",
                                                             std::move(g));
}
CommandPtr addHandle(std::string prefix, HandleAnnotation h) {
  return std::make_unique<AnnotationEdit<HandleAnnotation>>(Operation::Add, std::move(prefix), "",
                                                            std::move(h));
}
CommandPtr addContact(std::string prefix, ContactAnnotation c) {
  return std::make_unique<AnnotationEdit<ContactAnnotation>>(Operation::Add, std::move(prefix), "",
                                                             std::move(c));
}
CommandPtr editGripper(std::string prefix, std::string name, GripperAnnotation g) {
  return std::make_unique<AnnotationEdit<GripperAnnotation>>(Operation::Edit, std::move(prefix),
                                                             std::move(name), std::move(g));
}
CommandPtr editHandle(std::string prefix, std::string name, HandleAnnotation h) {
  return std::make_unique<AnnotationEdit<HandleAnnotation>>(Operation::Edit, std::move(prefix),
                                                            std::move(name), std::move(h));
}
CommandPtr editContact(std::string prefix, std::string name, ContactAnnotation c) {
  return std::make_unique<AnnotationEdit<ContactAnnotation>>(Operation::Edit, std::move(prefix),
                                                             std::move(name), std::move(c));
}
CommandPtr removeGripper(std::string prefix, std::string name) {
  return std::make_unique<AnnotationEdit<GripperAnnotation>>(Operation::Remove, std::move(prefix),
                                                             std::move(name), GripperAnnotation());
}
CommandPtr removeHandle(std::string prefix, std::string name) {
  return std::make_unique<AnnotationEdit<HandleAnnotation>>(Operation::Remove, std::move(prefix),
                                                            std::move(name), HandleAnnotation());
}
CommandPtr removeContact(std::string prefix, std::string name) {
  return std::make_unique<AnnotationEdit<ContactAnnotation>>(Operation::Remove, std::move(prefix),
                                                             std::move(name), ContactAnnotation());
}
CommandPtr setJointValues(JointRole role, std::string joint, std::vector<double> values) {
  return std::make_unique<SetJointValues>(role, std::move(joint), std::move(values));
}
CommandPtr setObjectPose(JointRole role, std::string prefix, SE3 worldPose) {
  return std::make_unique<SetObjectPose>(role, std::move(prefix), worldPose);
}
CommandPtr placeObject(PlaceRequest request) {
  return std::make_unique<PlaceObject>(std::move(request));
}
CommandPtr graspHandle(GraspRequest request) {
  return std::make_unique<GraspHandle>(std::move(request));
}
CommandPtr setGraphRules(std::vector<GraphRule> rules) {
  return std::make_unique<SetGraphRules>(std::move(rules));
}
CommandPtr setGraphWeight(std::string name, std::optional<double> weight) {
  return std::make_unique<SetGraphWeight>(std::move(name), weight);
}
CommandPtr setSolveSettings(SolveSettings settings) {
  return std::make_unique<SetSolveSettings>(std::move(settings));
}

CommandPtr commandFromJson(const json& entry, const MeshStore* meshes) {
  if (!entry.is_object() || !entry.contains("command") || !entry.at("command").is_string())
    throw std::invalid_argument("command log: an entry without a 'command' name: " +
                                entry.dump().substr(0, 200));
  const std::string type = entry.at("command").get<std::string>();
  const json& p = entry.contains("parameters") ? entry.at("parameters") : json::object();
  const auto text = [&](const char* name) {
    const json& v = parameter(p, name);
    if (!v.is_string())
      throw std::invalid_argument(std::string("command log: parameter '") + name + "' of '" + type +
                                  "' is not a string");
    return v.get<std::string>();
  };
  const auto real = [&](const char* name) {
    const json& v = parameter(p, name);
    if (!v.is_number())
      throw std::invalid_argument(std::string("command log: parameter '") + name + "' of '" + type +
                                  "' is not a number");
    return v.get<double>();
  };
  if (type == "import-robot" || type == "import-object" || type == "import-environment")
    return importPart(partFromJson(parameter(p, "part"), meshes));
  if (type == "remove") return removePart(text("prefix"));
  if (type == "rename") return renamePart(text("from"), text("to"));
  if (type == "set-pose") return setBasePose(text("prefix"), poseFromJson(parameter(p, "pose")));
  if (type == "set-info") return setCellInfo(text("name"), text("summary"));
  if (type == "add-gripper")
    return addGripper(text("prefix"), gripperFromJson(parameter(p, "gripper")));
  if (type == "add-handle")
    return addHandle(text("prefix"), handleFromJson(parameter(p, "handle")));
  if (type == "add-contact")
    return addContact(text("prefix"), contactFromJson(parameter(p, "contact")));
  if (type == "edit-gripper")
    return editGripper(text("prefix"), text("name"), gripperFromJson(parameter(p, "gripper")));
  if (type == "edit-handle")
    return editHandle(text("prefix"), text("name"), handleFromJson(parameter(p, "handle")));
  if (type == "edit-contact")
    return editContact(text("prefix"), text("name"), contactFromJson(parameter(p, "contact")));
  if (type == "remove-gripper") return removeGripper(text("prefix"), text("name"));
  if (type == "remove-handle") return removeHandle(text("prefix"), text("name"));
  if (type == "remove-contact") return removeContact(text("prefix"), text("name"));
  if (type == "set-joint")
    return setJointValues(jointRoleFromString(text("role")), text("joint"),
                          parameter(p, "values").get<std::vector<double>>());
  if (type == "set-object-pose")
    return setObjectPose(jointRoleFromString(text("role")), text("prefix"),
                         poseFromJson(parameter(p, "pose")));
  if (type == "place") {
    PlaceRequest r;
    r.object = text("object");
    r.objectContact = text("objectContact");
    r.support = text("support");
    r.x = real("x");
    r.y = real("y");
    r.yaw = real("yaw");
    r.role = jointRoleFromString(text("role"));
    return placeObject(r);
  }
  if (type == "grasp") {
    GraspRequest r;
    r.gripper = text("gripper");
    r.handle = text("handle");
    r.seed = parameter(p, "seed").get<std::uint64_t>();
    r.attempts = parameter(p, "attempts").get<int>();
    return graspHandle(r);
  }
  if (type == "set-rules") {
    std::vector<GraphRule> rules;
    for (const json& r : parameter(p, "rules")) rules.push_back(ruleFromJson(r));
    return setGraphRules(std::move(rules));
  }
  if (type == "set-weight") {
    const json& w = parameter(p, "weight");
    return setGraphWeight(text("name"),
                          w.is_null() ? std::nullopt : std::optional(w.get<double>()));
  }
  if (type == "set-planner") return setSolveSettings(settingsFromJson(parameter(p, "settings")));
  if (type == "set-world-pose")
    return setAnnotationWorldPose(text("prefix"), frameAnnotationFromString(text("kind")),
                                  text("name"), poseFromJson(parameter(p, "pose")));
  if (CommandPtr task = taskCommandFromJson(type, p)) return task;
  if (CommandPtr limits = limitCommandFromJson(type, p)) return limits;
  if (CommandPtr collision = collisionCommandFromJson(type, p)) return collision;
  throw std::invalid_argument("command log: unknown command '" + type + "'");
}

}  // namespace afford::editor
