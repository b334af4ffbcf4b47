/// @file serialization.hpp
/// JSON forms of the values commands carry, for the command log: exact (doubles round-trip,
/// poses as rotation matrix and translation, mesh bytes in base64), so that replaying a log
/// rebuilds bit-identical cells. Every `...FromJson` throws std::invalid_argument naming the
/// field that is missing or malformed.
///
/// A part's mesh is written either inline, `"URI": "BASE64"` (portable: what `afford edit log
/// --json` prints and `replay` takes anywhere), or by content, `"URI": {"sha256": "HEX"}`, its
/// bytes in a MeshStore beside the log: the form the project file keeps, so that a cell's
/// meshes are stored once instead of again in every entry that carries the part.
///
/// Thread safety: reentrant.
#pragma once

#include <map>
#include <nlohmann/json.hpp>
#include <string>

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
/// Mesh bytes by SHA-256 of the bytes (64 lower-case hex digits).
using MeshStore = std::map<std::string, std::string>;

/// Meshes inline (base64).
nlohmann::json toJson(const CellPart& part);
/// Accepts both mesh forms; a mesh by hash is looked up in `meshes`. Throws
/// std::invalid_argument naming the URI and hash when `meshes` is null or lacks it.
CellPart partFromJson(const nlohmann::json& j, const MeshStore* meshes = nullptr);
nlohmann::json toJson(const GraphRule& rule);
GraphRule ruleFromJson(const nlohmann::json& j);
nlohmann::json toJson(const SolveSettings& settings);
SolveSettings settingsFromJson(const nlohmann::json& j);
nlohmann::json toJson(const ProjectState& state);
ProjectState stateFromJson(const nlohmann::json& j, const MeshStore* meshes = nullptr);

/// In a command log entry ({"command", "parameters"}, including the "base" snapshot) or a
/// ProjectState's JSON: every inline mesh of its parts replaced by its hash, the bytes added
/// to `store`. Other entries are left alone. Throws std::invalid_argument for malformed base64.
void storeMeshesByHash(nlohmann::json& entryOrState, MeshStore& store);
/// The reverse: every mesh by hash replaced by its bytes in base64. Throws
/// std::invalid_argument naming the URI and hash when `store` lacks one.
void inlineMeshes(nlohmann::json& entryOrState, const MeshStore& store);
/// Adds to `hashes` the hash of every mesh the entry or state refers to by hash.
void addMeshHashes(const nlohmann::json& entryOrState, std::map<std::string, bool>& hashes);

std::string base64Encode(const std::string& bytes);
/// Throws std::invalid_argument for a character outside the base64 alphabet.
std::string base64Decode(const std::string& text);

}  // namespace afford::editor
