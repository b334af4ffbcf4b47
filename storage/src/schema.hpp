// The project file's schema: the version-1 creation SQL (the base every file starts from,
// fresh ones included), the forward migrations, the tables each version must have, and the
// little-endian array encodings of BLOB columns. See docs/project-file.md.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "afford/math/se3.hpp"

namespace afford::storage::detail {

/// PRAGMA application_id of every project file: "AFFD" in ASCII.
constexpr std::int32_t kApplicationId = 0x41464644;

/// The SQL creating a version-1 file (tables only; the caller sets the pragmas).
extern const char* const kCreateVersion1;

/// migrations()[k] upgrades a file from version k + 1 to k + 2.
const std::vector<const char*>& migrations();

/// The tables a file of `version` must hold.
std::vector<std::string> requiredTables(int version);

// BLOB layouts: arrays of IEEE-754 doubles or of 32-bit two's-complement integers, each
// little-endian, packed without header (the count is the byte length / 8 or / 4).
std::string encodeDoubles(const double* values, std::size_t count);
inline std::string encodeDoubles(const std::vector<double>& v) {
  return encodeDoubles(v.data(), v.size());
}
/// Throws std::invalid_argument when the length is not a multiple of 8.
std::vector<double> decodeDoubles(std::string_view bytes);
std::string encodeInt32s(const std::vector<int>& values);
std::vector<int> decodeInt32s(std::string_view bytes);

/// A pose as 12 doubles: R row-major, then t.
std::string encodePose(const SE3& pose);
SE3 decodePose(std::string_view bytes);
std::string encodeVector3(const Vector3& v);
Vector3 decodeVector3(std::string_view bytes);

}  // namespace afford::storage::detail
