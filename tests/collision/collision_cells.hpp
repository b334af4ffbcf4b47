// Cells built in code for the collision tests and benchmarks (no importers needed): meshes
// generated as afford::Mesh, an arm of mesh links over a table, and a kitchen of 289 boxes and
// 8 cylinders around a mobile manipulator.
#pragma once

#include <cmath>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "afford/model/builder.hpp"

namespace afford::test {

/// Axis-aligned cube of side `side` centred on the origin: 8 vertices, 12 triangles.
inline std::shared_ptr<const Mesh> cubeMesh(double side = 1.0) {
  auto m = std::make_shared<Mesh>();
  const double h = 0.5 * side;
  for (int k = 0; k < 8; ++k)
    m->vertices.emplace_back(k & 1 ? h : -h, k & 2 ? h : -h, k & 4 ? h : -h);
  const int f[12][3] = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                        {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  for (const auto& t : f) m->triangles.emplace_back(t[0], t[1], t[2]);
  m->source = "cube (code)";
  return m;
}

/// Closed cylinder along x from 0 to `length`: 2 * segments * stacks + 2 * segments triangles.
inline std::shared_ptr<const Mesh> cylinderMesh(double radius, double length, int segments = 32,
                                                int stacks = 16) {
  auto m = std::make_shared<Mesh>();
  for (int s = 0; s <= stacks; ++s)
    for (int k = 0; k < segments; ++k) {
      const double a = 2.0 * M_PI * k / segments;
      m->vertices.emplace_back(length * s / stacks, radius * std::cos(a), radius * std::sin(a));
    }
  const int c0 = static_cast<int>(m->vertices.size());
  m->vertices.emplace_back(0.0, 0.0, 0.0);
  m->vertices.emplace_back(length, 0.0, 0.0);
  for (int s = 0; s < stacks; ++s)
    for (int k = 0; k < segments; ++k) {
      const int a = s * segments + k, b = s * segments + (k + 1) % segments;
      m->triangles.emplace_back(a, b, a + segments);
      m->triangles.emplace_back(b, b + segments, a + segments);
    }
  for (int k = 0; k < segments; ++k) {
    m->triangles.emplace_back(c0, (k + 1) % segments, k);
    m->triangles.emplace_back(c0 + 1, stacks * segments + k,
                              stacks * segments + (k + 1) % segments);
  }
  m->source = "cylinder (code)";
  return m;
}

inline GeometryDescription geometry(const std::string& name, const Shape& shape,
                                    const SE3& origin = SE3()) {
  GeometryDescription g;
  g.name = name;
  g.shape = shape;
  g.origin = origin;
  return g;
}

inline MeshShape meshShape(std::shared_ptr<const Mesh> mesh, const std::string& uri) {
  MeshShape s;
  s.uri = uri;
  s.mesh = std::move(mesh);
  return s;
}

/// An environment part made of the given geometry on one link.
inline RobotDescription environment(const std::string& name,
                                    const std::vector<GeometryDescription>& geometries) {
  RobotDescription r;
  r.name = name;
  LinkDescription l;
  l.name = "base";
  l.collisions = geometries;
  r.links.push_back(l);
  return r;
}

inline JointDescription fixedJoint(const std::string& name, const std::string& parent,
                                   const std::string& child, const SE3& origin) {
  JointDescription j;
  j.name = name;
  j.type = JointType::Fixed;
  j.parentLink = parent;
  j.childLink = child;
  j.origin = origin;
  return j;
}

inline JointDescription revolute(const std::string& name, const std::string& parent,
                                 const std::string& child, const SE3& origin, const Vector3& axis,
                                 double lo = -3.1, double hi = 3.1) {
  JointDescription j;
  j.name = name;
  j.type = JointType::Revolute;
  j.parentLink = parent;
  j.childLink = child;
  j.origin = origin;
  j.axis = axis;
  j.limits.lower = {lo};
  j.limits.upper = {hi};
  return j;
}

/// A UR5-like arm: a base and six revolute joints, seven links each carrying one cylinder mesh
/// of `segments` x `stacks` (about 1100 triangles by default).
inline RobotDescription meshArm(int segments = 32, int stacks = 16) {
  RobotDescription r;
  r.name = "mesh_arm";
  const double lengths[7] = {0.09, 0.14, 0.425, 0.392, 0.11, 0.1, 0.08};
  const double radii[7] = {0.075, 0.065, 0.055, 0.045, 0.04, 0.04, 0.035};
  const Vector3 axes[6] = {Vector3::UnitZ(), Vector3::UnitY(), Vector3::UnitY(),
                           Vector3::UnitY(), Vector3::UnitZ(), Vector3::UnitY()};
  for (int k = 0; k < 7; ++k) {
    LinkDescription l;
    l.name = "link" + std::to_string(k);
    // Links 0, 1, 4 stand along z; the others reach along x.
    const bool vertical = k == 0 || k == 1 || k == 4;
    const SE3 origin =
        vertical ? SE3(exp3(Vector3(0, -M_PI / 2, 0)), Vector3::Zero()) : SE3::Identity();
    l.collisions.push_back(geometry(l.name + "_mesh",
                                    meshShape(cylinderMesh(radii[k], lengths[k], segments, stacks),
                                              "code://" + l.name + ".stl"),
                                    origin));
    r.links.push_back(l);
  }
  for (int k = 0; k < 6; ++k) {
    const bool vertical = k == 0 || k == 1 || k == 4;
    const Vector3 offset = vertical ? Vector3(0, 0, lengths[k]) : Vector3(lengths[k], 0, 0);
    r.joints.push_back(revolute("joint" + std::to_string(k + 1), "link" + std::to_string(k),
                                "link" + std::to_string(k + 1), SE3::translation(offset), axes[k]));
  }
  return r;
}

/// The mesh arm on a table with two boxes beside it.
inline std::shared_ptr<const Model> meshArmCell(int segments = 32, int stacks = 16) {
  ModelBuilder b;
  PartOptions arm;
  arm.basePose = SE3::translation(Vector3(0, 0, 0.8));
  b.add("ur", meshArm(segments, stacks), nullptr, arm);
  PartOptions env;
  env.kind = PartKind::Environment;
  b.add("cell",
        environment("cell", {geometry("table", Box{Vector3(1.6, 1.0, 0.05)},
                                      SE3::translation(Vector3(0.3, 0, 0.775))),
                             geometry("box_a", Box{Vector3(0.2, 0.2, 0.3)},
                                      SE3::translation(Vector3(0.5, 0.3, 0.95))),
                             geometry("box_b", Box{Vector3(0.15, 0.3, 0.2)},
                                      SE3::translation(Vector3(0.45, -0.35, 0.9)))}),
        nullptr, env);
  return b.build();
}

/// A kitchen: exactly 289 boxes and 8 cylinders (walls, counters, cabinets, an island, a
/// table with legs, items), deterministic.
inline RobotDescription kitchen() {
  std::vector<GeometryDescription> g;
  auto box = [&](const Vector3& size, const Vector3& centre) {
    g.push_back(geometry("box" + std::to_string(g.size()), Box{size}, SE3::translation(centre)));
  };
  // 4 walls and the floor.
  box(Vector3(8, 0.1, 2.5), Vector3(0, 4, 1.25));
  box(Vector3(8, 0.1, 2.5), Vector3(0, -4, 1.25));
  box(Vector3(0.1, 8, 2.5), Vector3(4, 0, 1.25));
  box(Vector3(0.1, 8, 2.5), Vector3(-4, 0, 1.25));
  box(Vector3(8, 8, 0.02), Vector3(0, 0, -0.06));  // top 5 cm below the robot's base
  // Counters and upper cabinets along the walls: 4 walls x 12 units x (counter + cabinet).
  for (int w = 0; w < 4; ++w)
    for (int k = 0; k < 12; ++k) {
      const double s = -3.3 + 0.6 * k;
      const Vector3 counter = w == 0   ? Vector3(s, 3.6, 0.45)
                              : w == 1 ? Vector3(s, -3.6, 0.45)
                              : w == 2 ? Vector3(3.6, s, 0.45)
                                       : Vector3(-3.6, s, 0.45);
      box(Vector3(0.58, 0.58, 0.9), counter);
      box(Vector3(0.58, 0.58, 0.7), counter + Vector3(0, 0, 1.2));
    }
  // Items on the counters: 4 x 12 x 3 small boxes.
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> u(-0.2, 0.2), size(0.05, 0.15);
  for (int w = 0; w < 4; ++w)
    for (int k = 0; k < 12; ++k)
      for (int i = 0; i < 3; ++i) {
        const double s = -3.3 + 0.6 * k + u(rng);
        const double c = 3.6 + u(rng);
        const double h = size(rng);
        const Vector3 at = w == 0   ? Vector3(s, c, 0.9 + h / 2)
                           : w == 1 ? Vector3(s, -c, 0.9 + h / 2)
                           : w == 2 ? Vector3(c, s, 0.9 + h / 2)
                                    : Vector3(-c, s, 0.9 + h / 2);
        box(Vector3(size(rng), size(rng), h), at);
      }
  // Island (4 boxes), table top, and items on the island.
  box(Vector3(1.2, 0.6, 0.9), Vector3(-0.6, -1.5, 0.45));
  box(Vector3(1.2, 0.6, 0.9), Vector3(0.6, -1.5, 0.45));
  box(Vector3(2.4, 0.8, 0.04), Vector3(0, -1.5, 0.92));
  box(Vector3(1.2, 0.8, 0.04), Vector3(1.5, 1.5, 0.74));
  while (g.size() < 289) {
    const double h = size(rng);
    box(Vector3(size(rng), size(rng), h), Vector3(2 * u(rng) * 2.5, -1.5 + u(rng), 0.94 + h / 2));
  }
  // Table legs and bins: 8 cylinders.
  for (int k = 0; k < 4; ++k)
    g.push_back(geometry("leg" + std::to_string(k), Cylinder{0.03, 0.72},
                         SE3::translation(Vector3(1.5 + (k & 1 ? 0.55 : -0.55),
                                                  1.5 + (k & 2 ? 0.35 : -0.35), 0.36))));
  for (int k = 0; k < 4; ++k)
    g.push_back(geometry("bin" + std::to_string(k), Cylinder{0.15, 0.5},
                         SE3::translation(Vector3(-2.0 + 1.3 * k, 2.9, 0.25))));
  return environment("kitchen", g);
}

/// A mobile manipulator: planar base (box), prismatic torso (box), the mesh arm on the torso,
/// a head (sphere) on a pan joint.
inline RobotDescription mobileManipulator(int segments = 16, int stacks = 8) {
  RobotDescription r = meshArm(segments, stacks);
  r.name = "mobile";
  LinkDescription base;
  base.name = "base";
  base.collisions.push_back(
      geometry("base_box", Box{Vector3(0.65, 0.65, 0.3)}, SE3::translation(Vector3(0, 0, 0.15))));
  LinkDescription torso;
  torso.name = "torso";
  torso.collisions.push_back(
      geometry("torso_box", Box{Vector3(0.3, 0.4, 0.8)}, SE3::translation(Vector3(-0.1, 0, 0.4))));
  LinkDescription head;
  head.name = "head";
  head.collisions.push_back(geometry("head_sphere", Sphere{0.12}));
  r.links.push_back(base);
  r.links.push_back(torso);
  r.links.push_back(head);
  JointDescription lift;
  lift.name = "torso_lift";
  lift.type = JointType::Prismatic;
  lift.parentLink = "base";
  lift.childLink = "torso";
  lift.origin = SE3::translation(Vector3(-0.05, 0, 0.3));
  lift.axis = Vector3::UnitZ();
  lift.limits.lower = {0.0};
  lift.limits.upper = {0.3};
  r.joints.push_back(lift);
  r.joints.push_back(
      fixedJoint("arm_mount", "torso", "link0", SE3::translation(Vector3(0.1, 0, 0.7))));
  r.joints.push_back(revolute("head_pan", "torso", "head", SE3::translation(Vector3(-0.1, 0, 0.95)),
                              Vector3::UnitZ()));
  r.rootLink = "base";
  return r;
}

inline std::shared_ptr<const Model> kitchenCell(int segments = 16, int stacks = 8) {
  ModelBuilder b;
  PartOptions robot;
  robot.rootJoint = JointType::Planar;
  robot.rootLower = Vector3(-2.8, -2.8, 0);
  robot.rootUpper = Vector3(2.8, 2.8, 0);
  b.add("pr2", mobileManipulator(segments, stacks), nullptr, robot);
  PartOptions env;
  env.kind = PartKind::Environment;
  b.add("kitchen", kitchen(), nullptr, env);
  return b.build();
}

}  // namespace afford::test
