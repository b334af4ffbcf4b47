/// @file input_limits.hpp
/// The size, count and depth limits every loader enforces on what it reads (URDF, SRDF, scene
/// files, meshes, rule patterns), and the one reader of input files.
///
/// A file from someone else can be built to exhaust memory, time or the stack: a URDF of
/// millions of links, a PLY header announcing 10^8 vertices, a FIFO or `/dev/zero` given as a
/// model. Each limit is generous for real models (the largest third-party model in the
/// conformance tests is far below every one) and can be raised through an environment
/// variable, read once per process; a message that refuses an input names the file, the
/// limit and the variable (docs/import-formats.md lists them).
///
/// Thread safety: inputLimits() is initialized once (thread-safe static) and read-only after.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>

#include "afford/io/import_error.hpp"

namespace afford {

struct InputLimits {
  /// Bytes of one input file (URDF, SRDF, scene, mesh). AFFORD_MAX_FILE_BYTES.
  std::uint64_t maxFileBytes = std::uint64_t{512} << 20;
  /// Links, and separately joints, of one URDF. AFFORD_MAX_LINKS.
  std::size_t maxLinks = 20000;
  /// Elements of one SRDF (disable_collisions lines and annotations). AFFORD_MAX_SRDF_ELEMENTS.
  std::size_t maxSrdfElements = 1000000;
  /// Vertices, and separately faces, claimed or held by one mesh file.
  /// AFFORD_MAX_MESH_VERTICES.
  std::uint64_t maxMeshVertices = 50000000;
  /// Nesting depth of a mesh's node tree (COLLADA `<node>`, glTF nodes) and of its XML.
  /// AFFORD_MAX_MESH_DEPTH.
  std::size_t maxMeshDepth = 512;
  /// Characters of one rule pattern (a regular expression). AFFORD_MAX_PATTERN_LENGTH.
  std::size_t maxPatternLength = 4096;
  /// Parenthesis (group) nesting of one rule pattern. AFFORD_MAX_PATTERN_NESTING.
  std::size_t maxPatternNesting = 64;
};

/// The limits in force: the defaults above, each overridden by its environment variable when
/// set to a positive integer. A variable set to anything else is ignored with a warning on
/// stderr the first time the limits are read.
const InputLimits& inputLimits();

/// "N (set VARIABLE to raise it)" for a message that refuses an input.
std::string limitText(std::uint64_t limit, const char* variable);

/// The whole content of `file`, read before any parsing. Refuses at once, with an ImportError
/// naming the file (and `where`, the referring element, when given), a path that is not a
/// regular file (a directory, a FIFO, a device such as /dev/zero, a socket), a missing or
/// unreadable file, and a file larger than InputLimits::maxFileBytes (checked before reading
/// and again while reading, so a file growing under the reader is refused too). `kind` names
/// the file in messages ("URDF", "mesh"). Never blocks on a FIFO.
std::string readInputFile(const std::filesystem::path& file, const std::string& kind,
                          const SourceLocation& where = SourceLocation());

}  // namespace afford
