/// @file column_codecs.hpp
/// The project database's values <-> columns: how each type of field is bound to a statement
/// parameter and read back from a result column. TEXT for names and enumerations, INTEGER for
/// counts, flags and bit sets (DoF masks), REAL for numbers, JSON text for string lists, the
/// little-endian BLOB layouts of schema.hpp for number arrays and poses, NULL for an absent
/// optional. Table code never converts a value itself: it names the column (table_columns.hpp).
/// Private to storage.
///
/// Errors: reads throw std::invalid_argument naming the value when the stored text or bytes
/// are not of the column's type (the caller reports the file as damaged).
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "afford/cell/cell.hpp"
#include "afford/planning/time_parametrization.hpp"
#include "afford/storage/run.hpp"
#include "sqlite.hpp"

namespace afford::storage::detail {

extern const char* const kJointTypes[6];

/// Throws std::invalid_argument naming the text when it is not a root joint type.
JointType jointTypeFromString(const std::string& text);
/// Throws std::invalid_argument naming the text when it is not a part kind.
PartKind partKindFromString(const std::string& text);
std::string jsonStrings(const std::vector<std::string>& values);
/// Throws std::invalid_argument quoting the text when it is not a JSON list of strings.
std::vector<std::string> stringsFromJson(const std::string& text);
std::string encodeSamples(const std::vector<Vector>& samples);
/// Splits a flat array of doubles into `count` vectors of `width`; throws
/// std::invalid_argument starting with `what` when the sizes do not match.
std::vector<Vector> decodeSamples(std::string_view bytes, std::size_t count, std::size_t width,
                                  const char* what);

// One overload pair per field type: bindValue binds the named parameter, readValue reads the
// named result column into the field.
void bindValue(Statement& s, std::string_view parameter, const std::string& value);  // TEXT
void readValue(const Statement& s, std::string_view column, std::string& value);
void bindValue(Statement& s, std::string_view parameter, double value);
void readValue(const Statement& s, std::string_view column, double& value);
void bindValue(Statement& s, std::string_view parameter, bool value);  // 0 or 1
void readValue(const Statement& s, std::string_view column, bool& value);
void bindValue(Statement& s, std::string_view parameter, int value);
/// Clamped to the range of int (a larger stored value is then refused by the checks).
void readValue(const Statement& s, std::string_view column, int& value);
void bindValue(Statement& s, std::string_view parameter, std::int64_t value);
void readValue(const Statement& s, std::string_view column, std::int64_t& value);
/// Seeds and counts: the 64 bits as SQLite's signed INTEGER (two's complement).
void bindValue(Statement& s, std::string_view parameter, std::uint64_t value);
void readValue(const Statement& s, std::string_view column, std::uint64_t& value);
void bindValue(Statement& s, std::string_view parameter, const std::vector<std::string>& value);
void readValue(const Statement& s, std::string_view column, std::vector<std::string>& value);
void bindValue(Statement& s, std::string_view parameter, const std::vector<double>& value);
void readValue(const Statement& s, std::string_view column, std::vector<double>& value);
void bindValue(Statement& s, std::string_view parameter, const std::vector<int>& value);
void readValue(const Statement& s, std::string_view column, std::vector<int>& value);
void bindValue(Statement& s, std::string_view parameter, const SE3& value);
void readValue(const Statement& s, std::string_view column, SE3& value);
void bindValue(Statement& s, std::string_view parameter, const Vector3& value);
void readValue(const Statement& s, std::string_view column, Vector3& value);
void bindValue(Statement& s, std::string_view parameter, PartKind value);
void readValue(const Statement& s, std::string_view column, PartKind& value);
void bindValue(Statement& s, std::string_view parameter, JointType value);
void readValue(const Statement& s, std::string_view column, JointType& value);
void bindValue(Statement& s, std::string_view parameter, RunStatus value);
void readValue(const Statement& s, std::string_view column, RunStatus& value);
void bindValue(Statement& s, std::string_view parameter, GripperEvent::Kind value);
void readValue(const Statement& s, std::string_view column, GripperEvent::Kind& value);

/// Raw bytes (mesh files): a BLOB, where a plain string is TEXT.
struct Bytes {
  std::string bytes;
  bool operator==(const Bytes&) const = default;
};
void bindValue(Statement& s, std::string_view parameter, const Bytes& value);
void readValue(const Statement& s, std::string_view column, Bytes& value);

/// Flags (DoF masks, centre-of-mass masks) as a bit set: bit i is flag i.
template <std::size_t N>
void bindValue(Statement& s, std::string_view parameter, const std::array<bool, N>& flags) {
  std::int64_t bits = 0;
  for (std::size_t i = 0; i < N; ++i)
    if (flags[i]) bits |= std::int64_t(1) << i;
  s.bind(parameter, bits);
}
template <std::size_t N>
void readValue(const Statement& s, std::string_view column, std::array<bool, N>& flags) {
  const std::int64_t bits = s.integer(column);
  for (std::size_t i = 0; i < N; ++i) flags[i] = (bits >> i) & 1;
}

/// NULL when absent.
template <typename V>
void bindValue(Statement& s, std::string_view parameter, const std::optional<V>& value) {
  if (value)
    bindValue(s, parameter, *value);
  else
    s.bindNull(parameter);
}
template <typename V>
void readValue(const Statement& s, std::string_view column, std::optional<V>& value) {
  if (s.isNull(column)) {
    value.reset();
    return;
  }
  V v{};
  readValue(s, column, v);
  value = std::move(v);
}

}  // namespace afford::storage::detail
