/// @file scene_file.hpp
/// The human-written scene file (YAML): a cell described by files on disk — robots, objects
/// and environment models with their placements and annotation edits, the initial
/// configuration, the goal, the graph rules and the planner settings. `docs/scene-file.md`
/// documents every key; `docs/examples/ur5-box.yaml` is a complete example.
///
/// Loading reads every URDF/SRDF into the parts' ModelSource and (by default) embeds their
/// mesh bytes, so the CellDescription returned is self-contained: a project database can
/// store it and buildCell needs no file system afterwards. The cell is built once while
/// loading, to check that every initial/goal entry names a joint or object of the model and
/// has the right number of values.
///
/// Errors: ImportError whose file is the scene file (or the model file at fault), whose line
/// is the 1-based line of the offending YAML node, and whose element is the key path, e.g.
///   cell.yaml:14: objects[0] (box).pose.rpy: expected 3 numbers (roll pitch yaw), got 2
/// Unknown keys are errors that list the valid keys; so are wrong types, missing or
/// unreadable files (named with the path as resolved), unknown joints, objects and links,
/// malformed poses, masks and polygons, bounds with lower > upper and bad planner settings.
///
/// Thread safety: reentrant.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "afford/cell/cell.hpp"
#include "afford/io/import_error.hpp"
#include "afford/planning/solve_settings.hpp"

namespace afford {

/// How a scene file is loaded.
struct SceneOptions {
  /// Package roots given on the command line (`--package-path`). They are searched before the
  /// scene file's own `package_paths`, so a user can point a scene at another copy of a
  /// package without editing it.
  std::vector<std::filesystem::path> packageRoots;
  /// Also search the colon-separated ROS_PACKAGE_PATH, after every other root.
  bool useRosPackagePath = true;
  /// Read every mesh the URDFs refer to into ModelSource::meshes (see embedMeshes). Off, the
  /// parts keep referring to the files, resolved through SceneFile::packageRoots.
  bool embedMeshes = true;
};

/// What a scene file describes.
struct SceneFile {
  /// The cell: parts with their sources (URDF/SRDF text, base directory, embedded meshes),
  /// annotations (SRDF's merged with the scene's edits; unset for a part the scene does not
  /// annotate), initial and goal joint values and graph rules.
  CellDescription cell;
  /// The `planner` block; SolveSettings' defaults for what it does not give.
  SolveSettings settings;
  /// Every package root used to resolve the scene: SceneOptions::packageRoots first, then the
  /// scene's `package_paths` (absolute). Pass them in ImportOptions::packageRoots when the
  /// meshes are not embedded.
  std::vector<std::filesystem::path> packageRoots;
  /// Non-fatal findings: visual meshes that cannot be read, unknown SRDF tags, an object
  /// whose free root has no bounds, the model builder's warnings.
  std::vector<std::string> warnings;
};

/// Reads and loads the scene file `file`. Relative paths in it are taken from its folder.
/// Throws ImportError (see the file comment).
SceneFile loadSceneFile(const std::filesystem::path& file,
                        const SceneOptions& options = SceneOptions());

/// Loads scene text. `sourceName` names it in messages and gives the default cell name (its
/// stem); relative paths are taken from `baseDirectory`. Throws ImportError.
SceneFile parseSceneString(const std::string& text, const std::string& sourceName,
                           const std::filesystem::path& baseDirectory,
                           const SceneOptions& options = SceneOptions());

}  // namespace afford
