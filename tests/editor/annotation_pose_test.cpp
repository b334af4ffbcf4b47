// "set-world-pose" (commands.hpp setAnnotationWorldPose): the link-local position it stores maps
// back through the cell's own kinematics at the initial configuration to the world pose asked
// for, within 1e-12, for a handle on a free-flying object and a gripper at the end of a robot
// arm; a drag of many world poses is one undo step; the log form names the world pose.
#include <gtest/gtest.h>

#include "afford/cell/examples.hpp"
#include "afford/editor/commands.hpp"
#include "afford/editor/serialization.hpp"
#include "afford/io/urdf.hpp"
#include "afford/model/kinematics.hpp"
#include "editor_test_support.hpp"

namespace afford::editor {
namespace {

using test::pickPlace;

// The world pose of an annotation of the project's cell: the link at the initial
// configuration times the stored position.
SE3 worldPoseOf(const Project& project, const std::string& prefix, FrameAnnotation kind,
                const std::string& name) {
  const CellPart* part = nullptr;
  for (const CellPart& p : project.cell().parts)
    if (p.prefix == prefix) part = &p;
  if (!part) throw std::runtime_error("no part " + prefix);
  const PartAnnotations a = annotationsOf(*part);
  std::string link;
  SE3 position;
  if (kind == FrameAnnotation::Gripper) {
    for (const GripperAnnotation& g : a.grippers)
      if (g.name == name) link = g.link, position = g.position;
  } else {
    for (const HandleAnnotation& h : a.handles)
      if (h.name == name) link = h.link, position = h.position;
  }
  if (link.empty()) throw std::runtime_error("no annotation " + name);
  const Cell cell = buildCell(project.cell(), ImportOptions());
  Data data(*cell.model);
  framesForwardKinematics(*cell.model, data, cell.initialConfiguration);
  return data.oMf[std::size_t(*cell.model->findFrame(prefix + "/" + link))] * position;
}

void expectSamePose(const SE3& a, const SE3& b, double tolerance) {
  EXPECT_LT((a.t - b.t).norm(), tolerance) << a.t.transpose() << " vs " << b.t.transpose();
  EXPECT_LT((a.R - b.R).norm(), tolerance);
}

TEST(AnnotationWorldPose, TheStoredLinkLocalPoseMapsBackToTheRequestedWorldPose) {
  struct Target {
    const char* prefix;
    FrameAnnotation kind;
    const char* name;
    SE3 world;
  };
  // The arm's gripper sits at the end of six revolute joints at non-zero initial values, and
  // the box's handle on a free-flying root: neither link frame is the identity.
  const Target targets[] = {
      {"box", FrameAnnotation::Handle, "top",
       SE3::fromRpy(Vector3(0.51, -0.07, 0.48), Vector3(0.3, 1.2, -0.4))},
      {"arm", FrameAnnotation::Gripper, "gripper",
       SE3::fromRpy(Vector3(0.25, 0.31, 0.66), Vector3(-2.9, 0.4, 1.7))},
  };
  for (const Target& t : targets) {
    SCOPED_TRACE(t.name);
    Project project(pickPlace());
    const SE3 before = worldPoseOf(project, t.prefix, t.kind, t.name);
    EXPECT_GT((before.t - t.world.t).norm(), 0.01) << "the target is where it already is";
    project.execute(setAnnotationWorldPose(t.prefix, t.kind, t.name, t.world));
    expectSamePose(worldPoseOf(project, t.prefix, t.kind, t.name), t.world, 1e-12);
    project.undo();
    expectSamePose(worldPoseOf(project, t.prefix, t.kind, t.name), before, 1e-12);
  }
}

TEST(AnnotationWorldPose, ADragOfWorldPosesIsOneUndoStepLoggedAtItsEnd) {
  Project project(pickPlace());
  const ProjectState before = project.state();
  SE3 world = worldPoseOf(project, "box", FrameAnnotation::Handle, "top");
  for (int k = 0; k < 4; ++k) {
    world.t.x() += 0.01;
    project.execute(setAnnotationWorldPose("box", FrameAnnotation::Handle, "top", world));
  }
  ASSERT_EQ(project.commandLog().size(), 2u);  // the base snapshot and one merged command
  const auto logged = nlohmann::json::parse(project.commandLog().back().command);
  EXPECT_EQ(logged["command"], "set-world-pose");
  EXPECT_EQ(logged["parameters"]["kind"], "handle");
  expectSamePose(poseFromJson(logged["parameters"]["pose"]), world, 1e-15);
  expectSamePose(worldPoseOf(project, "box", FrameAnnotation::Handle, "top"), world, 1e-12);
  project.undo();
  EXPECT_SAME_STATE(project.state(), before);
  // Another annotation does not merge into it.
  project.redo();
  project.execute(
      setAnnotationWorldPose("arm", FrameAnnotation::Gripper, "gripper",
                             worldPoseOf(project, "arm", FrameAnnotation::Gripper, "gripper")));
  EXPECT_EQ(project.commandLog().size(), 3u);
}

TEST(AnnotationWorldPose, KindsAreNamedAndOtherNamesRefused) {
  EXPECT_EQ(frameAnnotationFromString(toString(FrameAnnotation::Gripper)),
            FrameAnnotation::Gripper);
  EXPECT_EQ(frameAnnotationFromString(toString(FrameAnnotation::Handle)), FrameAnnotation::Handle);
  EXPECT_THROW(frameAnnotationFromString("contact"), std::invalid_argument);
}

}  // namespace
}  // namespace afford::editor
