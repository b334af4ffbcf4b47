/// @file mesh_input.hpp
/// What assimp is given: bytes that were read and checked first, never a path it would open
/// itself. assimp allocates what a header claims and walks node trees recursively (also when
/// it frees a scene), so counts and nesting are bounded here, before it sees the bytes.
/// Private to core/io/src.
#pragma once

#include <assimp/IOSystem.hpp>
#include <list>
#include <map>
#include <string>

#include "afford/io/import_error.hpp"

namespace afford::io {

/// Refuses, with an ImportError at `where` naming `name`, mesh bytes that claim more elements
/// than they can hold or than InputLimits::maxMeshVertices (PLY headers, binary STL counts),
/// and XML (COLLADA, X3D...) or JSON (glTF, also inside .glb) nested deeper than
/// InputLimits::maxMeshDepth. The format is recognized from the content, as assimp does, so a
/// misleading extension changes nothing; `extension` (lowercase, without the dot) only tells a
/// binary STL, which has no signature.
void checkMeshBytes(const std::string& bytes, const std::string& name, const std::string& extension,
                    const SourceLocation& where);

/// The lowercase extension of `name` without its dot ("dae"), empty when none.
std::string meshExtension(const std::string& name);

/// The file system assimp sees: the mesh itself from memory, and the files it names (an OBJ's
/// material library, a glTF's buffers) read with readInputFile and checkMeshBytes when
/// `allowFiles`, or not at all (a mesh stored in a project must not read the machine's
/// files). Not thread-safe: one per import.
class CheckedIOSystem : public Assimp::IOSystem {
 public:
  CheckedIOSystem(std::string mainPath, const std::string& mainBytes, bool allowFiles);
  bool Exists(const char* file) const override;
  char getOsSeparator() const override { return '/'; }
  Assimp::IOStream* Open(const char* file, const char* mode = "rb") override;
  void Close(Assimp::IOStream* stream) override;

 private:
  std::string mainPath_;
  const std::string& mainBytes_;
  bool allowFiles_;
  std::list<std::string> extraFiles_;  ///< bytes of the other files opened, kept until the end
};

}  // namespace afford::io
