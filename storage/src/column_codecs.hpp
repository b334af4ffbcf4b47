/// @file column_codecs.hpp
/// The project database's values <-> columns: root joint types, part kinds, DoF masks as bit
/// sets, string lists as JSON text, sample lists as flat arrays of doubles. Private to storage.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "afford/cell/cell.hpp"

namespace afford::storage::detail {

extern const char* const kJointTypes[6];

/// Throws std::invalid_argument naming the text when it is not a root joint type.
JointType jointTypeFromString(const std::string& text);
/// Throws std::invalid_argument naming the text when it is not a part kind.
PartKind partKindFromString(const std::string& text);
int maskBits(const DofMask& mask);
DofMask maskFromBits(std::int64_t bits);
std::string jsonStrings(const std::vector<std::string>& values);
/// Throws std::invalid_argument quoting the text when it is not a JSON list of strings.
std::vector<std::string> stringsFromJson(const std::string& text);
std::string encodeSamples(const std::vector<Vector>& samples);
/// Splits a flat array of doubles into `count` vectors of `width`; throws
/// std::invalid_argument starting with `what` when the sizes do not match.
std::vector<Vector> decodeSamples(std::string_view bytes, std::size_t count, std::size_t width,
                                  const char* what);

}  // namespace afford::storage::detail
