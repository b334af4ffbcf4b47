#include "afford/io/value_check.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "xml_util.hpp"

namespace afford::io {

std::optional<std::string> nameProblem(std::string_view name) {
  const auto at = [](std::size_t i) { return " at byte " + std::to_string(i); };
  std::size_t i = 0;
  while (i < name.size()) {
    const auto c = static_cast<unsigned char>(name[i]);
    if (c < 0x80) {
      if (c < 0x20 || c == 0x7f) return "a control character" + at(i);
      ++i;
      continue;
    }
    std::size_t length = 0;
    std::uint32_t code = 0, least = 0;
    if (c >= 0xc2 && c <= 0xdf) {
      length = 2, code = c & 0x1f, least = 0x80;
    } else if (c >= 0xe0 && c <= 0xef) {
      length = 3, code = c & 0x0f, least = 0x800;
    } else if (c >= 0xf0 && c <= 0xf4) {
      length = 4, code = c & 0x07, least = 0x10000;
    } else {
      return "a byte that is not UTF-8" + at(i);
    }
    if (name.size() - i < length) return "a truncated UTF-8 sequence" + at(i);
    for (std::size_t k = 1; k < length; ++k) {
      const auto d = static_cast<unsigned char>(name[i + k]);
      if ((d & 0xc0) != 0x80) return "an invalid UTF-8 sequence" + at(i);
      code = (code << 6) | (d & 0x3f);
    }
    if (code < least || code > 0x10ffff || (code >= 0xd800 && code <= 0xdfff))
      return "an invalid UTF-8 sequence" + at(i);
    i += length;
  }
  return std::nullopt;
}

std::optional<std::string> quaternionProblem(double w, double x, double y, double z) {
  if (!std::isfinite(w) || !std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z))
    return std::string("has a non-finite component; give a unit quaternion");
  // Scaled first: the squares of components near 1e308 would overflow to infinity.
  const double m = std::max({std::abs(w), std::abs(x), std::abs(y), std::abs(z)});
  const double n = m == 0.0 ? 0.0
                            : m * std::sqrt((w / m) * (w / m) + (x / m) * (x / m) +
                                            (y / m) * (y / m) + (z / m) * (z / m));
  if (std::abs(n - 1.0) <= kQuaternionNormTolerance) return std::nullopt;
  return "has norm " + xml::formatNumber(n) + "; a rotation quaternion must have norm 1 (within " +
         xml::formatNumber(kQuaternionNormTolerance) + ")";
}

std::optional<std::string> finiteProblem(double value) {
  if (std::isfinite(value)) return std::nullopt;
  return "is " + xml::formatNumber(value) + ", not a finite number";
}

std::optional<std::string> rotationProblem(const Matrix3& rotation) {
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c)
      if (const auto problem = finiteProblem(rotation(r, c)))
        return "has a rotation entry that " + *problem;
  const double error = (rotation.transpose() * rotation - Matrix3::Identity()).norm();
  const double determinant = rotation.determinant();
  if (error <= kRotationMatrixTolerance && determinant > 0.0) return std::nullopt;
  return "has a rotation that is not one (|RᵀR − I| = " + xml::formatNumber(error) + ", det " +
         xml::formatNumber(determinant) + ")";
}

std::optional<std::string> poseProblem(const SE3& pose) {
  for (int k = 0; k < 3; ++k)
    if (const auto problem = finiteProblem(pose.t[k]))
      return "has a translation component that " + *problem;
  return rotationProblem(pose.R);
}

namespace {
// A quantity that must be finite and not negative; `unit` names what to give instead.
std::optional<std::string> nonNegativeProblem(double value, const char* what, const char* unit) {
  const std::string the = std::string("the ") + what + " " + xml::formatNumber(value);
  if (!std::isfinite(value)) return the + " is not a finite number";
  if (value < 0.0) return the + " is negative; give " + unit + " >= 0";
  return std::nullopt;
}
}  // namespace

std::optional<std::string> clearanceProblem(double clearance) {
  return nonNegativeProblem(clearance, "clearance", "metres");
}

std::optional<std::string> directionProblem(const Vector3& direction, const std::string& what) {
  if (!direction.allFinite()) return what + " has a component that is not a finite number";
  // Scaled first, as for quaternions: the squared norm of components near 1e308 overflows.
  const double m = direction.cwiseAbs().maxCoeff();
  if (!(m > 0.0) || m * (direction / m).norm() <= 1e-12) return what + " is zero; give a direction";
  return std::nullopt;
}

std::optional<std::string> polygonProblem(const std::vector<int>& polygon, std::size_t pointCount) {
  if (polygon.size() < 3)
    return "a polygon needs at least 3 point indices, got " + std::to_string(polygon.size());
  for (const int index : polygon)
    if (index < 0 || static_cast<std::size_t>(index) >= pointCount)
      return "point index " + std::to_string(index) + " is out of range (the contact has " +
             std::to_string(pointCount) + " points" +
             (pointCount ? ", indices 0.." + std::to_string(pointCount - 1) : std::string()) + ")";
  return std::nullopt;
}

std::optional<std::string> boundsProblem(const Vector3& lower, const Vector3& upper) {
  for (int axis = 0; axis < 3; ++axis) {
    const std::string name(1, "xyz"[axis]);
    if (std::isnan(lower[axis]) || std::isnan(upper[axis]))
      return "the bound on " + name + " is not a number";
    if (lower[axis] > upper[axis])
      return "lower " + name + " = " + xml::formatNumber(lower[axis]) + " is above upper " + name +
             " = " + xml::formatNumber(upper[axis]) + "; swap them";
  }
  return std::nullopt;
}

std::optional<std::string> scalingProblem(double scaling, const std::string& what) {
  if (scaling > 0.0 && scaling <= 1.0) return std::nullopt;
  return what + " " + xml::formatNumber(scaling) +
         " is outside (0, 1]; give a fraction of the limits such as 0.5 (1 = full speed)";
}

std::optional<std::string> weightProblem(double weight) {
  return nonNegativeProblem(weight, "weight", "a weight");
}

std::string printableName(std::string_view name) {
  static const char* hex = "0123456789abcdef";
  std::string out;
  for (const char ch : name) {
    const auto c = static_cast<unsigned char>(ch);
    if (c >= 0x20 && c < 0x7f && c != '\\') {
      out.push_back(ch);
    } else {
      out += "\\x";
      out.push_back(hex[c >> 4]);
      out.push_back(hex[c & 15]);
    }
  }
  return out;
}

}  // namespace afford::io
