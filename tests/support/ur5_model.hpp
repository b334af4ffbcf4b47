// Test models built in code: a UR5 arm from its published Denavit–Hartenberg parameters with a
// gripper, a box object with a handle and a bottom contact polygon, and a table with a top
// contact polygon. These are Afford's own descriptions (no third-party files).
#pragma once

#include <memory>

#include "afford/model/builder.hpp"

namespace afford::test {

/// UR5 standard DH parameters (Universal Robots): d1, a2, a3, d4, d5, d6 and alpha_i.
struct Ur5Dh {
  static constexpr double d[6] = {0.089159, 0.0, 0.0, 0.10915, 0.09465, 0.0823};
  static constexpr double a[6] = {0.0, -0.425, -0.39225, 0.0, 0.0, 0.0};
  static constexpr double alpha[6] = {M_PI / 2, 0.0, 0.0, M_PI / 2, -M_PI / 2, 0.0};
};

/// Links base_link, shoulder_link, upper_arm_link, forearm_link, wrist_1_link, wrist_2_link,
/// wrist_3_link; joints shoulder_pan_joint ... wrist_3_joint (revolute about z, ±2π). Link i's
/// frame is DH frame i-1 rotated by θ_i, so the flange is wrist_3_link ⊕ Tz(d6).
RobotDescription ur5Description();
/// Gripper "gripper" on wrist_3_link, 0.12 m beyond the flange, x-axis along the flange z
/// (approach), clearance 0.05.
SemanticDescription ur5Semantics();

/// A cube of side `size` (link base_link, centred), handle "handle" at the centre with its x-axis
/// pointing down (grasp from above; full mask, clearance 0.05), contact "bottom" on the bottom
/// face (normal -z, out of the box).
RobotDescription boxDescription(double size = 0.08);
SemanticDescription boxSemantics(double size = 0.08);

/// A table (link table_top) whose top face is the plane z = 0 over x ∈ [0.2, 1], y ∈ [-0.5, 0.5],
/// with contact "top" (normal +z).
RobotDescription tableDescription();
SemanticDescription tableSemantics();

/// "ur5" (fixed at the origin) + "box" (free-flying, translation in [-1.5, 1.5]^3) + "table"
/// (environment). q = (6 UR5 angles, box x y z qx qy qz qw).
std::shared_ptr<const Model> ur5BoxTableModel();

}  // namespace afford::test
