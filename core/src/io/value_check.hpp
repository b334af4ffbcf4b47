/// @file value_check.hpp
/// Checks shared by the loaders on values read from files: names usable everywhere Afford
/// writes names (JSON output needs valid UTF-8; messages and terminals no control characters),
/// rotation quaternions, and the magnitude of lengths. Private to core/src/io.
#pragma once

#include <optional>
#include <string>
#include <string_view>

namespace afford::io {

/// Empty when `name` is valid UTF-8 (shortest forms, no surrogates, at most U+10FFFF) without
/// control characters (U+0000..U+001F, U+007F); otherwise what is wrong and at which byte.
std::optional<std::string> nameProblem(std::string_view name);

/// How far from 1 the norm of a rotation quaternion may be. Files written by hand or rounded to
/// 4 digits stay well within it (the third-party SRDF files: 1e-5); the quaternion is then
/// normalized.
inline constexpr double kQuaternionNormTolerance = 1e-3;

/// Empty when (w, x, y, z) is a rotation quaternion within kQuaternionNormTolerance of norm 1;
/// otherwise what is wrong ("has norm 1e+308; ...") for a message. Never overflows.
std::optional<std::string> quaternionProblem(double w, double x, double y, double z);

/// Largest length (metres) accepted for a size, a radius or a position: beyond it the
/// geometry overflows the collision checker's arithmetic long before it means anything.
inline constexpr double kMaxLength = 1e6;

/// The name with each byte outside printable ASCII written as \xHH, for messages.
std::string printableName(std::string_view name);

}  // namespace afford::io
