/// @file value_check.hpp
/// The checks every value of a cell passes, whoever reads it: the importers (URDF, SRDF, scene
/// file) on values read from files, the project database on values loaded from a project, the
/// editor on values a command sets. One set of rules, so that a project holds nothing an import
/// would refuse.
///
/// Each check returns nothing when the value is valid, otherwise what is wrong as a phrase with
/// the value in it and what to give instead ("the clearance -1 is negative; give metres >= 0").
/// The caller adds where the value is: a file and line, a key path, or a part and annotation.
///
/// Thread safety: free functions without state.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "afford/math/se3.hpp"

namespace afford::io {

/// Empty when `name` is valid UTF-8 (shortest forms, no surrogates, at most U+10FFFF) without
/// control characters (U+0000..U+001F, U+007F); otherwise what is wrong and at which byte.
std::optional<std::string> nameProblem(std::string_view name);

/// The name with each byte outside printable ASCII written as \xHH, for messages.
std::string printableName(std::string_view name);

/// Empty when `value` is finite; otherwise "is nan, not a finite number" (or inf).
std::optional<std::string> finiteProblem(double value);

/// How far from 1 the norm of a rotation quaternion may be. Files written by hand or rounded to
/// 4 digits stay well within it (the third-party SRDF files: 1e-5); the quaternion is then
/// normalized.
inline constexpr double kQuaternionNormTolerance = 1e-3;

/// Empty when (w, x, y, z) is a rotation quaternion within kQuaternionNormTolerance of norm 1;
/// otherwise what is wrong ("has norm 1e+308; ...") for a message. Never overflows.
std::optional<std::string> quaternionProblem(double w, double x, double y, double z);

/// How far a stored rotation matrix may be from orthonormal: Afford stores a pose as its 12
/// doubles, so a rotation it wrote is orthonormal to rounding.
inline constexpr double kRotationMatrixTolerance = 1e-6;

/// Empty when `rotation` is finite, orthonormal within kRotationMatrixTolerance (|RᵀR − I|)
/// and has determinant +1; otherwise "has a rotation that is not one (...)".
std::optional<std::string> rotationProblem(const Matrix3& rotation);

/// Empty when `pose` has a finite translation and rotationProblem finds nothing.
std::optional<std::string> poseProblem(const SE3& pose);

/// Largest length (metres) accepted for a size, a radius or a position: beyond it the
/// geometry overflows the collision checker's arithmetic long before it means anything.
inline constexpr double kMaxLength = 1e6;

/// Empty when `clearance` (metres) is finite and not negative.
std::optional<std::string> clearanceProblem(double clearance);

/// Empty when `direction` (a handle's approach) is finite and not zero (it is then
/// normalized); `what` names it in the phrase ("the approach direction").
std::optional<std::string> directionProblem(const Vector3& direction, const std::string& what);

/// Empty when `polygon` (a contact surface's face) has at least 3 point indices, each in
/// [0, pointCount).
std::optional<std::string> polygonProblem(const std::vector<int>& polygon, std::size_t pointCount);

/// Empty when `lower` and `upper` (a part's root bounds) hold no NaN and lower <= upper on
/// each axis.
std::optional<std::string> boundsProblem(const Vector3& lower, const Vector3& upper);

/// Empty when `scaling` (a velocity or acceleration scaling of the time parametrization) is
/// in (0, 1]; `what` names it in the phrase ("the velocity scaling").
std::optional<std::string> scalingProblem(double scaling, const std::string& what);

/// Empty when `weight` (a graph weight) is finite and not negative.
std::optional<std::string> weightProblem(double weight);

}  // namespace afford::io
