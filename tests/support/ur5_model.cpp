#include "ur5_model.hpp"

#include <string>

namespace afford::test {
namespace {

GeometryDescription cylinder(const std::string& name, double r, double l, const SE3& origin) {
  GeometryDescription g;
  g.name = name;
  g.origin = origin;
  g.shape = Cylinder{r, l};
  return g;
}

LinkDescription link(const std::string& name, std::vector<GeometryDescription> geometry,
                     double mass) {
  LinkDescription l;
  l.name = name;
  l.collisions = geometry;
  l.visuals = geometry;
  l.mass = mass;
  return l;
}

const Matrix3 kAlongX = exp3(Vector3(0, M_PI / 2, 0));  // cylinder z -> x

}  // namespace

RobotDescription ur5Description() {
  RobotDescription r;
  r.name = "ur5";
  r.rootLink = "base_link";
  const char* links[7] = {"base_link",    "shoulder_link", "upper_arm_link", "forearm_link",
                          "wrist_1_link", "wrist_2_link",  "wrist_3_link"};
  const char* joints[6] = {"shoulder_pan_joint", "shoulder_lift_joint", "elbow_joint",
                           "wrist_1_joint",      "wrist_2_joint",       "wrist_3_joint"};
  // Collision cylinders in each link frame (DH frame i-1 rotated by θ_i): the segment to the
  // next joint runs along z by d_i, then along x by a_i.
  const double* d = Ur5Dh::d;
  const double* a = Ur5Dh::a;
  r.links.push_back(
      link(links[0], {cylinder("base", 0.075, 0.04, SE3::translation({0, 0, 0.02}))}, 4.0));
  r.links.push_back(link(
      links[1], {cylinder("shoulder", 0.06, 0.15, SE3::translation({0, 0, d[0] - 0.02}))}, 3.7));
  r.links.push_back(
      link(links[2],
           {cylinder("upper_arm", 0.055, -a[1], SE3(kAlongX, Vector3(a[1] / 2, 0, 0.135)))}, 8.4));
  r.links.push_back(
      link(links[3], {cylinder("forearm", 0.045, -a[2], SE3(kAlongX, Vector3(a[2] / 2, 0, 0.02)))},
           2.3));
  r.links.push_back(
      link(links[4], {cylinder("wrist_1", 0.04, 0.12, SE3::translation({0, 0, d[3] / 2}))}, 1.2));
  r.links.push_back(
      link(links[5], {cylinder("wrist_2", 0.04, 0.12, SE3::translation({0, 0, d[4] / 2}))}, 1.2));
  GeometryDescription hand;
  hand.name = "hand";
  hand.origin = SE3::translation({0, 0, d[5] + 0.05});
  hand.shape = Box{Vector3(0.06, 0.12, 0.06)};
  r.links.push_back(link(
      links[6], {cylinder("wrist_3", 0.04, d[5], SE3::translation({0, 0, d[5] / 2})), hand}, 0.2));
  for (int i = 0; i < 6; ++i) {
    JointDescription j;
    j.name = joints[i];
    j.type = JointType::Revolute;
    j.parentLink = links[i];
    j.childLink = links[i + 1];
    if (i > 0) {
      j.origin = SE3::translation({0, 0, d[i - 1]}) * SE3::translation({a[i - 1], 0, 0}) *
                 SE3(exp3(Vector3(Ur5Dh::alpha[i - 1], 0, 0)), Vector3::Zero());
    }
    j.axis = Vector3::UnitZ();
    j.limits.lower = {-2 * M_PI};
    j.limits.upper = {2 * M_PI};
    j.limits.velocity = 3.15;
    j.limits.effort = i < 3 ? 150.0 : 28.0;
    r.joints.push_back(j);
  }
  return r;
}

SemanticDescription ur5Semantics() {
  SemanticDescription s;
  s.robotName = "ur5";
  GripperAnnotation g;
  g.name = "gripper";
  g.link = "wrist_3_link";
  g.position = SE3(exp3(Vector3(0, -M_PI / 2, 0)), Vector3(0, 0, Ur5Dh::d[5] + 0.12));
  g.clearance = 0.05;
  g.disabledCollisionLinks = {"wrist_3_link"};
  s.grippers.push_back(g);
  GroupDescription arm;
  arm.name = "arm";
  arm.chains.push_back({"base_link", "wrist_3_link"});
  s.groups.push_back(arm);
  s.disabledCollisions.push_back({"base_link", "shoulder_link", "Adjacent"});
  return s;
}

RobotDescription boxDescription(double size) {
  RobotDescription r;
  r.name = "box";
  r.rootLink = "base_link";
  LinkDescription l;
  l.name = "base_link";
  GeometryDescription g;
  g.name = "box";
  g.shape = Box{Vector3::Constant(size)};
  l.collisions.push_back(g);
  l.visuals.push_back(g);
  l.mass = 0.2;
  r.links.push_back(l);
  return r;
}

SemanticDescription boxSemantics(double size) {
  SemanticDescription s;
  s.robotName = "box";
  HandleAnnotation h;
  h.name = "handle";
  h.link = "base_link";
  h.position = SE3(exp3(Vector3(0, M_PI / 2, 0)), Vector3::Zero());  // x -> -z
  h.clearance = 0.05;
  s.handles.push_back(h);
  ContactAnnotation c;
  c.name = "bottom";
  c.link = "base_link";
  const double e = size / 2;
  // Clockwise seen from +z, so the normal (counter-clockwise seen from outside) is -z.
  c.points = {{-e, -e, -e}, {-e, e, -e}, {e, e, -e}, {e, -e, -e}};
  c.polygons = {{0, 1, 2, 3}};
  s.contacts.push_back(c);
  return s;
}

RobotDescription tableDescription() {
  RobotDescription r;
  r.name = "table";
  r.rootLink = "table_top";
  LinkDescription l;
  l.name = "table_top";
  GeometryDescription g;
  g.name = "top";
  g.origin = SE3::translation({0.6, 0.0, -0.025});
  g.shape = Box{Vector3(0.8, 1.0, 0.05)};
  l.collisions.push_back(g);
  l.visuals.push_back(g);
  r.links.push_back(l);
  return r;
}

SemanticDescription tableSemantics() {
  SemanticDescription s;
  s.robotName = "table";
  ContactAnnotation c;
  c.name = "top";
  c.link = "table_top";
  c.points = {{0.2, -0.5, 0}, {1.0, -0.5, 0}, {1.0, 0.5, 0}, {0.2, 0.5, 0}};
  c.polygons = {{0, 1, 2, 3}};
  s.contacts.push_back(c);
  return s;
}

std::shared_ptr<const Model> ur5BoxTableModel() {
  ModelBuilder b;
  const SemanticDescription ur5s = ur5Semantics(), boxs = boxSemantics(), tables = tableSemantics();
  b.add("ur5", ur5Description(), &ur5s);
  PartOptions box;
  box.kind = PartKind::Object;
  box.rootJoint = JointType::Floating;
  box.rootLower = Vector3::Constant(-1.5);
  box.rootUpper = Vector3::Constant(1.5);
  b.add("box", boxDescription(), &boxs, box);
  PartOptions table;
  table.kind = PartKind::Environment;
  b.add("table", tableDescription(), &tables, table);
  return b.build();
}

}  // namespace afford::test
