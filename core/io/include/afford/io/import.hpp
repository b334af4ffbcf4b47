/// @file import.hpp
/// One call to read a part: its URDF and, optionally, its SRDF.
/// Thread safety: reentrant (see urdf.hpp).
#pragma once

#include <filesystem>
#include <optional>

#include "afford/io/srdf.hpp"
#include "afford/io/urdf.hpp"

namespace afford {

struct PartDescription {
  RobotDescription robot;
  SemanticDescription semantics;  ///< empty when no SRDF was given
};

/// loadUrdfFile + loadSrdfFile. Throws ImportError (see urdf.hpp, srdf.hpp). Link names of
/// the SRDF are checked when the part is given to ModelBuilder::add.
PartDescription loadPart(const std::filesystem::path& urdfPath,
                         const std::optional<std::filesystem::path>& srdfPath = std::nullopt,
                         const ImportOptions& options = ImportOptions());

}  // namespace afford
