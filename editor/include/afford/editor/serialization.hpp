/// @file serialization.hpp
/// JSON forms of the values commands carry, for the command log: exact (doubles round-trip,
/// poses as rotation matrix and translation, mesh bytes in base64), so that replaying a log
/// rebuilds bit-identical cells. Every `...FromJson` throws std::invalid_argument naming the
/// field that is missing or malformed.
///
/// Thread safety: reentrant.
#pragma once

#include <nlohmann/json.hpp>

#include "afford/editor/command.hpp"

namespace afford::editor {

nlohmann::json toJson(const SE3& pose);
SE3 poseFromJson(const nlohmann::json& j);
nlohmann::json toJson(const GripperAnnotation& gripper);
GripperAnnotation gripperFromJson(const nlohmann::json& j);
nlohmann::json toJson(const HandleAnnotation& handle);
HandleAnnotation handleFromJson(const nlohmann::json& j);
nlohmann::json toJson(const ContactAnnotation& contact);
ContactAnnotation contactFromJson(const nlohmann::json& j);
nlohmann::json toJson(const CellPart& part);
CellPart partFromJson(const nlohmann::json& j);
nlohmann::json toJson(const GraphRule& rule);
GraphRule ruleFromJson(const nlohmann::json& j);
nlohmann::json toJson(const SolveSettings& settings);
SolveSettings settingsFromJson(const nlohmann::json& j);
nlohmann::json toJson(const ProjectState& state);
ProjectState stateFromJson(const nlohmann::json& j);

std::string base64Encode(const std::string& bytes);
/// Throws std::invalid_argument for a character outside the base64 alphabet.
std::string base64Decode(const std::string& text);

}  // namespace afford::editor
