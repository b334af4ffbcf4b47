#include "afford/cell/examples.hpp"

#include <cmath>
#include <stdexcept>

#include "example_sources.hpp"

// The built-in example cells (issue 4). Every model is our own (core/examples/): the six-axis
// arm with a parallel gripper, the work table, and per example the objects. Geometry in
// metres; the arm reaches about 0.9 m from its shoulder, the table top is at z = 0.4.
// Initial and goal configurations put every object exactly on a support (its bottom contact
// polygon in the plane of a support polygon, normals opposed) and the arms at "home".

namespace afford {
namespace {

constexpr double kPi = 3.141592653589793;

ModelSource embedded(const char* urdfName, const char* urdf, const char* srdfName,
                     const char* srdf) {
  ModelSource s;
  s.urdfName = std::string("example:") + urdfName;
  s.urdf = urdf;
  s.srdfName = std::string("example:") + srdfName;
  s.srdf = srdf;
  return s;
}

CellPart part(const std::string& prefix, PartKind kind, JointType root, const SE3& pose,
              ModelSource source) {
  CellPart p;
  p.prefix = prefix;
  p.kind = kind;
  p.rootJoint = root;
  p.basePose = pose;
  p.source = std::move(source);
  return p;
}

SE3 placeAt(double x, double y, double yaw = 0.0) {
  return SE3::fromRpy(Vector3(x, y, 0.0), Vector3(0.0, 0.0, yaw));
}

// The arm at `pose`, with its home pose and open fingers as initial values.
CellPart arm(CellDescription& c, const std::string& prefix, const SE3& pose) {
  namespace ex = examples::common;
  c.initialJointValues[prefix + "/shoulder_pan_joint"] = {0.0};
  c.initialJointValues[prefix + "/shoulder_lift_joint"] = {0.0};
  c.initialJointValues[prefix + "/elbow_joint"] = {1.0};
  c.initialJointValues[prefix + "/wrist_1_joint"] = {0.0};
  c.initialJointValues[prefix + "/wrist_2_joint"] = {2.14};
  c.initialJointValues[prefix + "/wrist_3_joint"] = {0.0};
  c.initialJointValues[prefix + "/left_finger_joint"] = {0.04};
  return part(prefix, PartKind::Robot, JointType::Fixed, pose,
              embedded("common/arm.urdf", ex::arm_urdf, "common/arm.srdf", ex::arm_srdf));
}

// The work table (0.6 x 0.8 m, top at z = 0.4) with the given support annotations.
CellPart table(const SE3& pose, const char* srdfName, const char* srdf) {
  return part("table", PartKind::Environment, JointType::Fixed, pose,
              embedded("common/table.urdf", examples::common::table_urdf, srdfName, srdf));
}

CellPart table(const SE3& pose) {
  return table(pose, "common/table.srdf", examples::common::table_srdf);
}

// A free-flying object whose translation is bounded by [lower, upper].
CellPart object(const std::string& prefix, ModelSource source, const Vector3& lower,
                const Vector3& upper) {
  CellPart p = part(prefix, PartKind::Object, JointType::Floating, SE3(), std::move(source));
  p.rootLower = lower;
  p.rootUpper = upper;
  return p;
}

// Floating-joint values (x y z qx qy qz qw) for a pose turned by `yaw` about the vertical.
std::vector<double> standing(double x, double y, double z, double yaw = 0.0) {
  return {x, y, z, 0.0, 0.0, std::sin(yaw / 2), std::cos(yaw / 2)};
}

// Root bounds of objects in the one-arm cells: the table's footprint and the space above it.
const Vector3 kOneArmLower(0.0, -0.6, 0.0);
const Vector3 kOneArmUpper(1.0, 0.6, 1.2);

ModelSource boxSource() {
  namespace ex = examples::common;
  return embedded("common/box.urdf", ex::box_urdf, "common/box.srdf", ex::box_srdf);
}

// One arm, the table, one box with a top handle and four side handles; the box goes to
// another spot of the table, turned a quarter turn.
CellDescription pickPlace() {
  CellDescription c;
  c.name = "pick-place";
  c.summary = "one arm moves a box with six handles to another spot of the table";
  c.parts.push_back(arm(c, "arm", SE3()));
  c.parts.push_back(table(placeAt(0.55, 0.0)));
  c.parts.push_back(object("box", boxSource(), kOneArmLower, kOneArmUpper));
  // The box stands on its bottom face: centre 5 cm above the table top.
  c.initialJointValues["box/root_joint"] = standing(0.45, 0.2, 0.45);
  c.goalJointValues["box/root_joint"] = standing(0.6, -0.2, 0.45, kPi / 2);
  return c;
}

// The pick-place cell whose goal lies in a grasp state: the box, taken from the table, held by
// its top handle 20 cm above the table top, where no support is. The planner must end in the
// holding state, at that pose of the box (goal generation in a state with a grasp).
CellDescription holdAbove() {
  CellDescription c = pickPlace();
  c.name = "hold-above";
  c.summary = "one arm takes a box from the table and holds it by its top handle above the table";
  c.goalJointValues["box/root_joint"] = standing(0.5, -0.1, 0.65);
  c.task.goalGrasps = {{"arm/gripper", "box/top"}};
  return c;
}

// Three pads on the table, two boxes on pads A and B: exchanging them needs the third pad C
// as a buffer, the only other place where a box can be put down (the boxes have no top
// contact, so they cannot be stacked).
CellDescription swapBoxes() {
  namespace ex = examples::swap;
  CellDescription c;
  c.name = "swap";
  c.summary = "one arm exchanges two boxes standing on pads A and B through the free pad C";
  c.parts.push_back(arm(c, "arm", SE3()));
  c.parts.push_back(table(placeAt(0.55, 0.0), "swap/table.srdf", ex::table_srdf));
  c.parts.push_back(object("box_a", boxSource(), kOneArmLower, kOneArmUpper));
  c.parts.push_back(object("box_b", boxSource(), kOneArmLower, kOneArmUpper));
  // Pad centres: A (0.5, -0.22), B (0.5, 0), C (0.5, 0.22) in the world.
  c.initialJointValues["box_a/root_joint"] = standing(0.5, -0.22, 0.45);
  c.initialJointValues["box_b/root_joint"] = standing(0.5, 0.0, 0.45);
  c.goalJointValues["box_a/root_joint"] = standing(0.5, 0.0, 0.45);
  c.goalJointValues["box_b/root_joint"] = standing(0.5, -0.22, 0.45);
  return c;
}

// A block that must end upside down. Its handles are on the top and bottom faces only: the
// hand holding "top" is outside the top face, which is against the table when the block is
// upside down, and "bottom" is against the table at the start; so no single grasp turns it
// over. It must be laid on an end face (contacts x_minus, x_plus), released and regrasped by
// "bottom" (see flip/block.srdf).
CellDescription flip() {
  namespace ex = examples::flip;
  CellDescription c;
  c.name = "flip";
  c.summary = "one arm turns a block upside down, laying it on an end face to regrasp it";
  c.parts.push_back(arm(c, "arm", SE3()));
  c.parts.push_back(table(placeAt(0.55, 0.0)));
  c.parts.push_back(object(
      "block", embedded("flip/block.urdf", ex::block_urdf, "flip/block.srdf", ex::block_srdf),
      kOneArmLower, kOneArmUpper));
  c.initialJointValues["block/root_joint"] = standing(0.5, 0.15, 0.44);
  // Half a turn about x: the top face down on the table, centre still 4 cm above it.
  c.goalJointValues["block/root_joint"] = {0.5, -0.15, 0.44, 1.0, 0.0, 0.0, 0.0};
  return c;
}

// flip with each handle's rotation about its z-axis left free: every grasp of the block has a
// parameter (the angle of the hand about the handle's z-axis, across the face), so the holding
// states are foliated as well as the placements. The start side (holding "top" at an angle it
// chose) and the goal side (holding "bottom" at another) reach leaves that only meet through a
// level-set transition (Mirabel & Lamiraux, "Manipulation planning: addressing the crossed
// foliation issue", ICRA 2017): the planner's crossed-foliation test case.
CellDescription flipCrossed() {
  CellDescription c = flip();
  c.name = "flip-crossed";
  c.summary = "flip with free grasp angles: a crossed foliation, solved through level sets";
  for (CellPart& part : c.parts) {
    if (part.prefix != "block") continue;
    PartAnnotations a = annotationsOf(part);
    for (HandleAnnotation& h : a.handles) {
      h.mask[5] = false;
      h.maskComplement.reset();
    }
    part.annotations = a;
  }
  return c;
}

// A cabinet (an object fixed to the world) whose drawer slides on a prismatic joint; the arm
// opens it by its bar handle.
CellDescription drawer() {
  namespace ex = examples::drawer;
  CellDescription c;
  c.name = "drawer";
  c.summary = "one arm opens the drawer of a cabinet by pulling its handle 0.25 m";
  c.parts.push_back(arm(c, "arm", SE3()));
  // Front face at x = 0.7, offset to the left so that the open drawer stays clear of the base.
  c.parts.push_back(part(
      "cabinet", PartKind::Object, JointType::Fixed, placeAt(0.9, 0.25),
      embedded("drawer/cabinet.urdf", ex::cabinet_urdf, "drawer/cabinet.srdf", ex::cabinet_srdf)));
  c.initialJointValues["cabinet/drawer_joint"] = {0.0};
  c.goalJointValues["cabinet/drawer_joint"] = {0.25};
  return c;
}

// Two arms at the ends of the table, facing each other. The table supports objects only at
// its ends (|y| in [0.2, 0.38]) and each arm reaches only its own end, so the bar must pass
// from the right gripper to the left one in the air, held by both for a moment.
CellDescription handover() {
  namespace ex = examples::handover;
  CellDescription c;
  c.name = "handover";
  c.summary = "two arms pass a bar from one end of the table to the other, gripper to gripper";
  c.parts.push_back(arm(c, "left_arm", placeAt(0.0, 0.75, -kPi / 2)));
  c.parts.push_back(arm(c, "right_arm", placeAt(0.0, -0.75, kPi / 2)));
  c.parts.push_back(table(SE3(), "handover/table.srdf", ex::table_srdf));
  c.parts.push_back(
      object("bar", embedded("handover/bar.urdf", ex::bar_urdf, "handover/bar.srdf", ex::bar_srdf),
             Vector3(-0.5, -0.6, 0.0), Vector3(0.5, 0.6, 1.2)));
  // Lying along y (a quarter turn), centre 2 cm above the table top.
  c.initialJointValues["bar/root_joint"] = standing(0.0, -0.28, 0.42, kPi / 2);
  c.goalJointValues["bar/root_joint"] = standing(0.0, 0.28, 0.42, kPi / 2);
  return c;
}

// Four cubes on the table, to be stacked into one tower; each cube's top face supports the
// next.
CellDescription stack() {
  namespace ex = examples::stack;
  CellDescription c;
  c.name = "stack";
  c.summary = "one arm stacks four cubes into a tower (each cube's top face supports the next)";
  c.parts.push_back(arm(c, "arm", SE3()));
  c.parts.push_back(table(placeAt(0.55, 0.0)));
  const char* names[] = {"cube_a", "cube_b", "cube_c", "cube_d"};
  const double start[][2] = {{0.45, -0.25}, {0.6, -0.25}, {0.45, -0.1}, {0.6, -0.1}};
  for (int k = 0; k < 4; ++k) {
    c.parts.push_back(object(
        names[k], embedded("stack/cube.urdf", ex::cube_urdf, "stack/cube.srdf", ex::cube_srdf),
        kOneArmLower, kOneArmUpper));
    const std::string joint = std::string(names[k]) + "/root_joint";
    c.initialJointValues[joint] = standing(start[k][0], start[k][1], 0.425);
    // cube_a at the bottom of the tower, cube_d on top.
    c.goalJointValues[joint] = standing(0.5, 0.2, 0.425 + 0.05 * k);
  }
  return c;
}

struct Entry {
  const char* name;
  CellDescription (*make)();
};
const Entry kExamples[] = {{"pick-place", pickPlace},     {"hold-above", holdAbove},
                           {"swap", swapBoxes},           {"flip", flip},
                           {"flip-crossed", flipCrossed}, {"drawer", drawer},
                           {"handover", handover},        {"stack", stack}};

}  // namespace

std::vector<ExampleInfo> listExamples() {
  std::vector<ExampleInfo> out;
  for (const Entry& e : kExamples) out.push_back({e.name, e.make().summary});
  return out;
}

CellDescription exampleCell(const std::string& name) {
  std::string known;
  for (const Entry& e : kExamples) {
    if (name == e.name) return e.make();
    known += known.empty() ? e.name : std::string(", ") + e.name;
  }
  throw std::invalid_argument("no built-in example named '" + name + "' (known: " + known + ")");
}

}  // namespace afford
