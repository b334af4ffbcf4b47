// Cells built from the third-party models in ../shared/data, for the real-model collision
// tests and benchmarks:
//  - ur5TableCell: the UR5 (ur5_gripper.urdf/.srdf, STL collision meshes) on a stand at
//    z = 0.73, with hpp_tutorial's table in front of it (top surface at z = 0.73, x from 0.3 to
//    0.9, y from -0.8 to 0.8) and two hpp_tutorial boxes (0.03 x 0.05 x 0.05) resting on the
//    table as floating objects whose translations are bounded to a volume above the table;
//  - pr2Kitchen: the PR2 (pr2.urdf, pr2_manipulation.srdf) on a planar root bounded to the
//    kitchen floor, in hpp_tutorial's kitchen_area (URDF + SRDF with 11,325
//    disable_collisions lines) as an Environment part, its drawers and door held closed
//    (environment parts have no moving joints).
#pragma once

#include <cmath>
#include <filesystem>
#include <memory>
#include <random>
#include <string>

#include "afford/io/import.hpp"
#include "afford/model/builder.hpp"
#include "afford/model/configuration.hpp"

namespace afford::test {

inline constexpr double kTableTop = 0.73;  ///< hpp_tutorial table: top at 0.7175 + 0.0125

inline ImportOptions realImportOptions(const std::filesystem::path& data) {
  ImportOptions o;
  o.packageRoots = {data};
  o.useRosPackagePath = false;
  o.loadVisualMeshes = false;
  return o;
}

/// The UR5 alone (fixed base at the origin), with its SRDF.
inline std::shared_ptr<const Model> ur5Alone(const std::filesystem::path& data) {
  const std::filesystem::path ur = data / "example-robot-data/robots/ur_description";
  const PartDescription ur5 =
      loadPart(ur / "urdf/ur5_gripper.urdf", ur / "srdf/ur5_gripper.srdf", realImportOptions(data));
  ModelBuilder b;
  b.add("ur5", ur5.robot, &ur5.semantics);
  return b.build();
}

/// UR5 at (0, 0, 0.73); table "table" (environment) at x = -0.2 so that its top spans
/// x in [0.3, 0.9]; boxes "box_a" at (0.5, 0.25) and "box_b" at (0.6, -0.3) on the table top,
/// each free to move in [-0.25, 0.25] x [-0.25, 0.25] x [0, 0.4] about its rest pose.
inline std::shared_ptr<const Model> ur5TableCell(const std::filesystem::path& data) {
  const ImportOptions io = realImportOptions(data);
  const std::filesystem::path ur = data / "example-robot-data/robots/ur_description";
  const PartDescription ur5 =
      loadPart(ur / "urdf/ur5_gripper.urdf", ur / "srdf/ur5_gripper.srdf", io);
  const PartDescription table =
      loadPart(data / "hpp_tutorial/urdf/table.urdf", data / "hpp_tutorial/srdf/table.srdf", io);
  const PartDescription box =
      loadPart(data / "hpp_tutorial/urdf/box.urdf", data / "hpp_tutorial/srdf/box.srdf", io);
  ModelBuilder b;
  PartOptions robot;
  robot.basePose = SE3::translation(Vector3(0, 0, kTableTop));
  b.add("ur5", ur5.robot, &ur5.semantics, robot);
  PartOptions env;
  env.kind = PartKind::Environment;
  // The table's base_link puts the top's centre at (0.8, 0): shifted to x = 0.6.
  env.basePose = SE3::translation(Vector3(-0.2, 0, 0));
  b.add("table", table.robot, &table.semantics, env);
  PartOptions object;
  object.kind = PartKind::Object;
  object.rootJoint = JointType::Floating;
  object.rootLower = Vector3(-0.25, -0.25, 0.0);
  object.rootUpper = Vector3(0.25, 0.25, 0.4);
  const double rest = kTableTop + 0.025 + 1e-3;  // half the box's height above the top
  object.basePose = SE3::translation(Vector3(0.5, 0.25, rest));
  b.add("box_a", box.robot, &box.semantics, object);
  object.basePose = SE3::translation(Vector3(0.6, -0.3, rest));
  b.add("box_b", box.robot, &box.semantics, object);
  return b.build();
}

/// The kitchen's 21 drawers and its door are frozen closed by ModelBuilder (environment parts
/// never move).
/// PR2 on a planar root whose (x, y) is bounded to [-5.5, -1.5] x [-7.5, -2.5], the kitchen's
/// floor plus half a metre: the kitchen_area file puts the sink, oven and fridge wall at
/// x = -5.3 .. -4.7, the island at x = -2.8 .. -2.1, y = -7.2 .. -4.95 and the table at
/// x = -2.7 .. -2.1, y = -4.8 .. -3.2, leaving a free aisle at x = -4.7 .. -2.8.
inline std::shared_ptr<const Model> pr2Kitchen(const std::filesystem::path& data) {
  const ImportOptions io = realImportOptions(data);
  const std::filesystem::path pr2dir = data / "example-robot-data/robots/pr2_description";
  const PartDescription pr2 =
      loadPart(pr2dir / "urdf/pr2.urdf", pr2dir / "srdf/pr2_manipulation.srdf", io);
  const PartDescription kitchen = loadPart(data / "hpp_tutorial/urdf/kitchen_area.urdf",
                                           data / "hpp_tutorial/srdf/kitchen_area.srdf", io);
  ModelBuilder b;
  PartOptions robot;
  robot.rootJoint = JointType::Planar;
  robot.rootLower = Vector3(-5.5, -7.5, 0);
  robot.rootUpper = Vector3(-1.5, -2.5, 0);
  b.add("pr2", pr2.robot, &pr2.semantics, robot);
  PartOptions env;
  env.kind = PartKind::Environment;
  b.add("kitchen", kitchen.robot, &kitchen.semantics, env);
  return b.build();
}

/// Planar root pose (x, y, yaw) of the part `prefix` written into q.
inline void setPlanarRoot(const Model& model, const std::string& prefix, double x, double y,
                          double yaw, Vector& q) {
  const Joint& j = model.joints[model.jointIndex(prefix + "/root_joint")];
  q.segment<4>(j.idxQ) << x, y, std::cos(yaw), std::sin(yaw);
}

}  // namespace afford::test
