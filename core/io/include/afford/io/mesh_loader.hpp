/// @file mesh_loader.hpp
/// Triangle meshes from files, through assimp: STL (binary and ASCII), COLLADA (.dae), OBJ,
/// PLY, glTF (.gltf/.glb), and whatever else assimp reads.
///
/// The node hierarchy is flattened with the node transforms, polygons are triangulated,
/// points and lines are dropped, and degenerate triangles (a repeated vertex or zero area) are
/// removed. The URDF `scale` is applied last, per axis, in the file's frame (a negative
/// product of the scales flips the triangles so that normals still point out).
///
/// COLLADA units and up axis (checked against assimp 5.2 in tests/io/mesh_loader_test.cpp):
/// assimp multiplies by `<unit meter="s">` and, by default, also rotates every COLLADA scene
/// to Y-up. URDF tools of the ROS world (rviz, MoveIt, hpp-fcl) apply the unit but do not
/// rotate meshes by their `<up_axis>`, and real files depend on it: Baxter's torso mesh is
/// tagged Y_UP yet drawn Z-up (its height is along z). Afford therefore always applies the
/// unit and by default ignores `<up_axis>` (vertices as written, in metres). With
/// MeshLoadOptions::honourColladaUpAxis the file's up axis is mapped onto +Z (a Y_UP file:
/// (x, y, z) -> (x, -z, y)); Z_UP files are the same either way.
/// Other formats are read as written (glTF stays in its own axes, like in rviz).
///
/// Thread safety: loadMesh is reentrant; MeshCache is internally synchronized.
#pragma once

#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <tuple>

#include "afford/io/import_error.hpp"
#include "afford/model/description.hpp"

namespace afford {

struct MeshLoadOptions {
  /// Rotate COLLADA files so that their `<up_axis>` becomes +Z (see the file comment).
  bool honourColladaUpAxis = false;
};

/// Loads `file` (absolute or relative to the working directory) scaled by `scale`.
/// Throws ImportError naming the file (and `where`, the referring element, when given) when it
/// is missing, unreadable, or holds no triangle.
std::shared_ptr<const Mesh> loadMesh(const std::filesystem::path& file,
                                     const Vector3& scale = Vector3::Ones(),
                                     const MeshLoadOptions& options = MeshLoadOptions(),
                                     const SourceLocation& where = SourceLocation());

/// Loads a mesh from the bytes of a file (e.g. stored in a project database). `name` is the
/// file's name or URI: its extension tells the format, and it names the mesh in messages and
/// becomes Mesh::source. Throws ImportError as loadMesh does (also for an empty buffer).
std::shared_ptr<const Mesh> loadMeshFromMemory(const std::string& bytes, const std::string& name,
                                               const Vector3& scale = Vector3::Ones(),
                                               const MeshLoadOptions& options = MeshLoadOptions(),
                                               const SourceLocation& where = SourceLocation());

/// Loads each (absolute path, scale, options) once; a mesh used by many links is shared.
class MeshCache {
 public:
  std::shared_ptr<const Mesh> load(const std::filesystem::path& file,
                                   const Vector3& scale = Vector3::Ones(),
                                   const MeshLoadOptions& options = MeshLoadOptions(),
                                   const SourceLocation& where = SourceLocation());
  std::size_t size() const;
  void clear();

 private:
  using Key = std::tuple<std::string, double, double, double, bool>;
  mutable std::mutex mutex_;
  std::map<Key, std::shared_ptr<const Mesh>> meshes_;
};

}  // namespace afford
