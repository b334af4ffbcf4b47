/// @file srdf.hpp
/// SRDF import with HPP's manipulation annotations into a SemanticDescription (see
/// docs/import-formats.md).
///
/// Standard tags read: disable_collisions, group (link, joint, chain, group), group_state,
/// end_effector. HPP tags read: gripper, handle, contact; Afford's extension: `<finger joint
/// open closed>` inside a gripper. Standard tags Afford does not model
/// (virtual_joint, passive_joint, disable_default_collisions,
/// enable_collisions, link_sphere_approximation) are skipped silently; any other tag is
/// skipped with a warning in SemanticDescription::warnings.
///
/// Errors (ImportError with file:line and element): malformed XML, missing required
/// attributes or children, a wrong count of numbers, NaN/infinite/unparsable numbers, a mask
/// that is not six booleans, a position given in no or several forms, a polygon index out of
/// range. Link names are checked against the robot by ModelBuilder::add.
///
/// Thread safety: reentrant.
#pragma once

#include <filesystem>
#include <string>

#include "afford/io/import_error.hpp"
#include "afford/model/description.hpp"

namespace afford {

SemanticDescription loadSrdfFile(const std::filesystem::path& file);
/// `sourceName` names the text in messages and becomes sourcePath.
SemanticDescription parseSrdfString(const std::string& text, const std::string& sourceName);

}  // namespace afford
