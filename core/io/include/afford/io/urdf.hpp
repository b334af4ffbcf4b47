/// @file urdf.hpp
/// URDF import into a RobotDescription (see docs/import-formats.md for what is supported).
///
/// The XML is checked first with tinyxml2 so that every error carries file:line and the
/// element: malformed XML, unknown joint types, missing required attributes, unparsable,
/// NaN or infinite numbers, duplicate link/joint names, unknown geometry. The checked text is
/// then parsed by urdfdom (tree structure, values). Links and joints keep their file order.
///
/// Meshes: a collision mesh that cannot be loaded is an ImportError; a visual mesh that cannot
/// be loaded is dropped with a warning in RobotDescription::warnings. An unresolvable
/// package:// URI is an error for both (the package roots are wrong).
///
/// Thread safety: reentrant; a shared MeshCache is internally synchronized. urdfdom's log
/// output is captured under a process-wide mutex while it parses.
#pragma once

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "afford/io/import_error.hpp"
#include "afford/io/mesh_loader.hpp"
#include "afford/model/description.hpp"

namespace afford {

struct ImportOptions {
  /// Folders holding packages (R/NAME/... for package://NAME/...), searched first, in order.
  std::vector<std::filesystem::path> packageRoots;
  /// Also search the colon-separated ROS_PACKAGE_PATH, after packageRoots.
  bool useRosPackagePath = true;
  /// When false, visual meshes are resolved but not loaded (MeshShape::mesh stays null).
  bool loadVisualMeshes = true;
  /// Shared cache (optional, not owned); when null each import uses its own cache.
  MeshCache* meshCache = nullptr;
  MeshLoadOptions mesh;
  /// Mesh file bytes by URI exactly as written in the URDF `filename` attribute (not owned).
  /// When set, meshes are read from here and never from the file system, so a model stored in
  /// a project loads the same on any machine; a collision mesh whose URI is missing is an
  /// ImportError, a missing visual mesh a warning.
  const std::map<std::string, std::string>* embeddedMeshes = nullptr;
};

/// Reads and parses `file`; relative mesh paths are taken from its folder.
/// Throws ImportError (see the file comment).
RobotDescription loadUrdfFile(const std::filesystem::path& file,
                              const ImportOptions& options = ImportOptions());

/// Parses URDF text. `sourceName` names it in messages and becomes sourcePath; relative mesh
/// paths are resolved against `baseDir`.
RobotDescription parseUrdfString(const std::string& text, const std::string& sourceName,
                                 const std::filesystem::path& baseDir,
                                 const ImportOptions& options = ImportOptions());

}  // namespace afford
