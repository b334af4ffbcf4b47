#include "afford/cell/examples.hpp"

#include <stdexcept>

#include "example_sources.hpp"

namespace afford {
namespace {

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

// One arm, a table, two boxes standing on it; the boxes are free-flying objects whose poses
// are sampled over the table's footprint.
CellDescription pickPlace() {
  namespace ex = examples::pick_place;
  CellDescription c;
  c.name = "pick-place";
  c.summary =
      "a six-axis arm, a table and two boxes standing on it (the boxes are to be "
      "swapped)";
  c.parts.push_back(
      part("arm", PartKind::Robot, JointType::Fixed, SE3(),
           embedded("pick_place/arm.urdf", ex::arm_urdf, "pick_place/arm.srdf", ex::arm_srdf)));
  c.parts.push_back(part(
      "table", PartKind::Environment, JointType::Fixed, SE3::translation(Vector3(0.55, 0.0, 0.0)),
      embedded("pick_place/table.urdf", ex::table_urdf, "pick_place/table.srdf", ex::table_srdf)));
  for (const char* name : {"box_a", "box_b"}) {
    CellPart box =
        part(name, PartKind::Object, JointType::Floating, SE3(),
             embedded("pick_place/box.urdf", ex::box_urdf, "pick_place/box.srdf", ex::box_srdf));
    box.rootLower = Vector3(0.0, -0.6, 0.0);
    box.rootUpper = Vector3(1.0, 0.6, 1.2);
    c.parts.push_back(std::move(box));
  }
  c.initialJointValues["arm/shoulder_lift_joint"] = {0.3};
  c.initialJointValues["arm/elbow_joint"] = {1.2};
  c.initialJointValues["arm/wrist_2_joint"] = {1.6};
  c.initialJointValues["arm/left_finger_joint"] = {0.04};
  // Standing on the table top (z = 0.4) with their bottom faces: centres 4 cm above it.
  c.initialJointValues["box_a/root_joint"] = {0.45, 0.2, 0.44, 0, 0, 0, 1};
  c.initialJointValues["box_b/root_joint"] = {0.45, -0.2, 0.44, 0, 0, 0, 1};
  return c;
}

struct Entry {
  const char* name;
  CellDescription (*make)();
};
const Entry kExamples[] = {{"pick-place", pickPlace}};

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
