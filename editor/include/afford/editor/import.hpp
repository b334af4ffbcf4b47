/// @file import.hpp
/// Parts made from files, ready for importPart: sources read, meshes embedded (embedMeshes),
/// so the project needs no file afterwards. Throw ImportError naming the file for unreadable
/// or malformed input, std::invalid_argument for a bad prefix.
///
/// Thread safety: reentrant.
#pragma once

#include <filesystem>

#include "afford/cell/cell.hpp"
#include "afford/io/urdf.hpp"

namespace afford::editor {

/// A robot from URDF and (optional, empty path) SRDF, fixed at `pose`. `options` resolve the
/// model's `package://` mesh paths (ImportOptions::packageRoots) when its meshes are embedded.
CellPart robotPart(const std::string& prefix, const std::filesystem::path& urdf,
                   const std::filesystem::path& srdf, const SE3& pose = SE3(),
                   const ImportOptions& options = ImportOptions());
/// A free-flying object from URDF (+ SRDF), its translation bounded by [lower, upper].
CellPart objectPart(const std::string& prefix, const std::filesystem::path& urdf,
                    const std::filesystem::path& srdf, const Vector3& lower, const Vector3& upper,
                    const ImportOptions& options = ImportOptions());
/// A free-flying object from a bare mesh file (STL, DAE, OBJ, PLY, glTF): one body whose
/// visual and collision are the mesh, the URDF generated here (link "base_link", mass 1 kg),
/// the mesh bytes embedded under the file's name. Throws ImportError when assimp cannot read
/// a triangle from it.
CellPart meshObjectPart(const std::string& prefix, const std::filesystem::path& mesh,
                        const Vector3& lower, const Vector3& upper);
/// Fixed environment bodies from URDF (+ SRDF) at `pose`.
CellPart environmentPart(const std::string& prefix, const std::filesystem::path& urdf,
                         const std::filesystem::path& srdf, const SE3& pose = SE3(),
                         const ImportOptions& options = ImportOptions());

/// The URDF text meshObjectPart generates for `meshUri`.
std::string meshObjectUrdf(const std::string& robotName, const std::string& meshUri);

}  // namespace afford::editor
