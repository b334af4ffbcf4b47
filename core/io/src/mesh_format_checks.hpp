/// @file mesh_format_checks.hpp
/// The checks of mesh bytes per format that checkMeshBytes (mesh_input.hpp) runs before assimp
/// reads them: counts against the bytes and the limits, every line of the text formats assimp
/// 5.2 reads without checking, nesting depth of XML and JSON. Each refuses through a Refusal
/// (an ImportError naming the file and, where it has one, the line). Private to core/io/src.
#pragma once

#include <string>
#include <string_view>

#include "afford/io/import_error.hpp"

namespace afford::io::mesh_checks {

inline bool startsWith(std::string_view s, std::string_view prefix) {
  return s.substr(0, prefix.size()) == prefix;
}

// assimp reads PLY keywords and the magic "ply" in any case; so does the check before it.
inline bool equalsNoCase(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (std::tolower(static_cast<unsigned char>(a[i])) !=
        std::tolower(static_cast<unsigned char>(b[i])))
      return false;
  return true;
}

struct Refusal {
  const std::string& name;
  const SourceLocation& where;
  [[noreturn]] void operator()(const std::string& message) const {
    SourceLocation at = where;
    if (at.file.empty()) at.file = name;
    throw ImportError(at, "mesh file '" + name + "' " + message);
  }
};

/// PLY: the header against PLY's grammar, read as tokens as assimp does; element counts against
/// the limit and the bytes after the header; a 'vertex' element required.
void checkPly(std::string_view bytes, const Refusal& refuse);
/// Binary STL: the triangle count against the file size and the limit.
void checkBinaryStl(std::string_view bytes, const Refusal& refuse);
/// OFF: the whole file (header word, counts, each vertex and face line).
void checkOff(std::string_view s, const Refusal& refuse);
/// XML element nesting (comments, CDATA, declarations and quoted values skipped).
void checkXmlDepth(std::string_view s, const Refusal& refuse);
/// COLLADA number lists hold numbers and white space only.
void checkColladaNumberLists(std::string_view s, const Refusal& refuse);
/// JSON array/object nesting outside strings.
void checkJsonDepth(std::string_view s, const Refusal& refuse);
/// JSON (glTF): its nesting, then its syntax (assimp 5.2 read past the end of a .gltf that is
/// not JSON: mesh fuzz target).
void checkJson(std::string_view s, const Refusal& refuse);
/// Binary glTF 2.0: header, chunk lengths, the JSON chunk first (and its nesting).
void checkGlb(std::string_view s, const Refusal& refuse);

}  // namespace afford::io::mesh_checks
