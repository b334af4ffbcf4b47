// The checks of a scene file that need the built cell (scene.cpp reads the file; these run
// once the cell builds): joint values, grasps, locks, limits, margins and balance named in the
// file exist in the model and are within its limits, each refusal naming the line it came from.
#pragma once

#include <string>
#include <vector>

#include "afford/io/import.hpp"
#include "afford/io/import_error.hpp"
#include "afford/scene/scene_file.hpp"
#include "scene_collision.hpp"
#include "scene_limits.hpp"

namespace afford::detail {

/// A gripper, handle or joint name of the task, kept with its place in the file until the
/// cell is built and the name can be checked.
struct NamedEntry {
  std::string name;
  enum class Kind { Gripper, Handle, Joint } kind = Kind::Joint;
  SourceLocation where;
  std::vector<double> values;  ///< a locked joint's value
};

/// A joint or object value of `initial`/`goal`, kept with its place in the file until the cell
/// is built and the joint can be checked.
struct ValueEntry {
  std::string joint;
  std::vector<double> values;
  SourceLocation where;
};

/// Builds `scene.cell` without its values and checks every entry against the model (with the
/// joint limit overrides, each checked at its line: `limitsAt` pairs with
/// scene.cell.task.jointLimits; the margins, disabled pairs and preplacement distances at
/// their places in `collisionAt`), writing the values into the cell. The values of an
/// overridden joint must lie within its overridden limits. Throws ImportError naming the
/// entry's line in `file`.
void checkSceneAgainstModel(
    SceneFile& scene, const std::string& file, const ImportOptions& importOptions,
    const std::vector<ValueEntry>& initial, const std::vector<ValueEntry>& goal,
    const std::vector<ValueEntry>& goalConfiguration, const std::vector<NamedEntry>& grasps,
    const std::vector<NamedEntry>& locks, const std::vector<SourceLocation>& balanceAt,
    const std::vector<JointLimitEntry>& limitsAt, const CollisionPlaces& collisionAt);

}  // namespace afford::detail
