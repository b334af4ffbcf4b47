/// @file box.hpp
/// An axis-aligned box: the bounds a Scene computes (scene.hpp) and a camera is fitted to
/// (camera.hpp), in their own header so that the camera needs no scene.
///
/// Thread safety: a plain value.
#pragma once

#include <limits>

#include "afford/math/se3.hpp"

namespace afford::render {

/// An axis-aligned box in world coordinates (or in the axes a caller states); empty when
/// min > max on some axis, as it is when default-constructed.
struct AxisAlignedBox {
  Vector3 min = Vector3::Constant(std::numeric_limits<double>::infinity());
  Vector3 max = Vector3::Constant(-std::numeric_limits<double>::infinity());
  bool empty() const { return (min.array() > max.array()).any(); }
  /// The smallest box holding this one and `other`.
  void extend(const AxisAlignedBox& other) {
    min = min.cwiseMin(other.min);
    max = max.cwiseMax(other.max);
  }
};

}  // namespace afford::render
