// "set-world-pose": a gripper's or handle's frame put at a pose given in the world, as a gizmo
// drag in the studio's 3D view gives it. The link-local position the cell stores is computed
// here from the cell's own kinematics at its initial configuration, so that the view, the
// command line and a replayed log agree on what the world pose means.
#include <stdexcept>

#include "afford/editor/commands.hpp"
#include "afford/io/value_check.hpp"
#include "afford/model/kinematics.hpp"
#include "cell_access.hpp"

namespace afford::editor {

using nlohmann::json;

const char* toString(FrameAnnotation kind) {
  return kind == FrameAnnotation::Gripper ? "gripper" : "handle";
}

FrameAnnotation frameAnnotationFromString(const std::string& text) {
  if (text == "gripper") return FrameAnnotation::Gripper;
  if (text == "handle") return FrameAnnotation::Handle;
  throw std::invalid_argument("annotation kind '" + text + "' (gripper or handle)");
}

namespace {

// The link's pose in the world at the cell's initial configuration.
SE3 linkPoseAtInitialConfiguration(const CellDescription& cell, const std::string& prefix,
                                   const std::string& link) {
  const Cell built = buildCell(cell, importOptions());
  const std::string frameName = prefix + "/" + link;
  const auto frame = built.model->findFrame(frameName);
  if (!frame) throw std::invalid_argument("the cell has no link '" + frameName + "'");
  Data data(*built.model);
  framesForwardKinematics(*built.model, data, built.initialConfiguration);
  return data.oMf[std::size_t(*frame)];
}

template <typename A>
A* annotationNamed(std::vector<A>& list, const std::string& name) {
  for (A& a : list)
    if (a.name == name) return &a;
  return nullptr;
}

class SetAnnotationWorldPose : public SliceCommand {
 public:
  SetAnnotationWorldPose(std::string prefix, FrameAnnotation kind, std::string name, SE3 pose)
      : prefix_(std::move(prefix)), kind_(kind), name_(std::move(name)), pose_(pose) {}
  std::string type() const override { return "set-world-pose"; }
  json parameters() const override {
    return {
        {"prefix", prefix_}, {"kind", toString(kind_)}, {"name", name_}, {"pose", toJson(pose_)}};
  }
  std::string description() const override {
    return std::string("move ") + toString(kind_) + " '" + prefix_ + "/" + name_ + "'";
  }

 protected:
  Slice compute(const ProjectState& state) const override {
    const std::size_t i = partIndex(state.cell, prefix_);
    const std::string who = std::string(toString(kind_)) + " '" + prefix_ + "/" + name_ + "'";
    if (const auto problem = io::poseProblem(pose_))
      throw std::invalid_argument("the world pose of " + who + " " + *problem);
    Slice s = capture(state);
    PartAnnotations annotations = editableAnnotations(state.cell.parts[i]);
    SE3* position = nullptr;
    std::string link;
    if (kind_ == FrameAnnotation::Gripper) {
      if (GripperAnnotation* g = annotationNamed(annotations.grippers, name_))
        position = &g->position, link = g->link;
    } else if (HandleAnnotation* h = annotationNamed(annotations.handles, name_)) {
      position = &h->position, link = h->link;
    }
    if (!position)
      throw std::invalid_argument("part '" + prefix_ + "' has no " + toString(kind_) + " '" +
                                  name_ + "'");
    *position = linkPoseAtInitialConfiguration(state.cell, prefix_, link).inverse() * pose_;
    s.headers[i].annotations = std::move(annotations);
    return s;
  }
  std::vector<Change> changes() const override { return {{ChangeKind::Annotation, prefix_}}; }
  bool doMergeWith(const Command& next) override {
    const auto* n = dynamic_cast<const SetAnnotationWorldPose*>(&next);
    if (!n || n->prefix_ != prefix_ || n->kind_ != kind_ || n->name_ != name_) return false;
    pose_ = n->pose_;
    takeEndOf(*n);
    return true;
  }

 private:
  std::string prefix_;
  FrameAnnotation kind_;
  std::string name_;
  SE3 pose_;
};

}  // namespace

CommandPtr setAnnotationWorldPose(std::string prefix, FrameAnnotation kind, std::string name,
                                  SE3 worldPose) {
  return std::make_unique<SetAnnotationWorldPose>(std::move(prefix), kind, std::move(name),
                                                  worldPose);
}

}  // namespace afford::editor
