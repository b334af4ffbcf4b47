// Scene-file test helpers: the built-in pick-place cell written as model files and as a scene
// (shared by scene_test.cpp and scene_limits_test.cpp).
#pragma once

#include <string>

#include "afford/cell/examples.hpp"
#include "afford/scene/scene_file.hpp"
#include "io_test_util.hpp"

namespace afford::test {

// The built-in pick-place cell's model files, written from the texts embedded in the library.
inline void writePickPlaceModels(const TempDir& dir) {
  const CellDescription cell = exampleCell("pick-place");
  for (const CellPart& part : cell.parts) {
    dir.write("models/" + part.prefix + ".urdf", part.source.urdf);
    dir.write("models/" + part.prefix + ".srdf", part.source.srdf);
  }
}

// The same cell as exampleCell("pick-place") (core/src/cell/examples.cpp), written by hand.
inline constexpr const char* kPickPlaceScene = R"(
name: pick-place-from-files
summary: the built-in pick-place cell, from files
robots:
  - name: arm
    urdf: models/arm.urdf
    srdf: models/arm.srdf
environment:
  - name: table
    urdf: models/table.urdf
    srdf: models/table.srdf
    pose: {xyz: [0.55, 0, 0], rpy: [0, 0, 0]}
objects:
  - name: box
    urdf: models/box.urdf
    srdf: models/box.srdf
    root_joint: floating
    bounds: {lower: [0, -0.6, 0], upper: [1, 0.6, 1.2]}
initial:
  arm/shoulder_pan_joint: 0
  arm/shoulder_lift_joint: 0
  arm/elbow_joint: 1
  arm/wrist_1_joint: 0
  arm/wrist_2_joint: 2.14
  arm/wrist_3_joint: 0
  arm/left_finger_joint: 0.04
  box: {xyz: [0.45, 0.2, 0.45]}
goal:
  box: {xyz: [0.6, -0.2, 0.45], rpy: [0, 0, 1.5707963267948966]}
)";

inline SceneFile loadText(const TempDir& dir, const std::string& text,
                          const SceneOptions& options = SceneOptions()) {
  return loadSceneFile(dir.write("cell.yaml", text), options);
}

}  // namespace afford::test
