#include "afford/render/camera.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

namespace afford::render {

View parseView(const std::string& text) {
  if (text == "iso") return View::Iso;
  if (text == "front") return View::Front;
  if (text == "top") return View::Top;
  if (text == "side") return View::Side;
  throw std::invalid_argument("view '" + text + "': expected iso, front, top or side");
}

const char* toString(View view) {
  switch (view) {
    case View::Iso:
      return "iso";
    case View::Front:
      return "front";
    case View::Top:
      return "top";
    case View::Side:
      return "side";
  }
  return "?";
}

void checkCamera(const Camera& c) {
  if (!c.eye.allFinite() || !c.target.allFinite() || !c.up.allFinite())
    throw std::invalid_argument("camera: eye, target and up must be finite");
  const Vector3 forward = c.target - c.eye;
  if (!(forward.norm() > 0.0)) throw std::invalid_argument("camera: eye and target coincide");
  if (!(forward.normalized().cross(c.up).norm() > 1e-9 * c.up.norm()) || !(c.up.norm() > 0.0))
    throw std::invalid_argument("camera: up is zero or parallel to the view direction");
  if (c.projection == Projection::Perspective &&
      !(c.verticalFovDegrees > 0.0 && c.verticalFovDegrees < 180.0))
    throw std::invalid_argument("camera: vertical field of view is " +
                                std::to_string(c.verticalFovDegrees) +
                                " degrees, expected a value in (0, 180)");
  if (c.projection == Projection::Orthographic &&
      !(c.orthoHalfHeight > 0.0 && std::isfinite(c.orthoHalfHeight)))
    throw std::invalid_argument("camera: orthographic half height is " +
                                std::to_string(c.orthoHalfHeight) + ", expected a positive value");
}

Matrix3 viewAxes(View view) {
  Vector3 back = Vector3::UnitZ(), up = Vector3::UnitZ();
  switch (view) {
    case View::Iso:
      back = Vector3(1.0, -1.0, 0.8);
      break;
    case View::Front:
      back = -Vector3::UnitY();
      break;
    case View::Side:
      back = Vector3::UnitX();
      break;
    case View::Top:
      back = Vector3::UnitZ();
      up = Vector3::UnitY();
      break;
  }
  back.normalize();
  const Vector3 right = up.cross(back).normalized();
  Matrix3 axes;
  axes << right, back.cross(right), back;
  return axes;
}

Camera fitCamera(const AxisAlignedBox& box, double aspect, const CameraFit& fit,
                 const Matrix3& boxAxes) {
  if (box.empty() || !box.min.allFinite() || !box.max.allFinite())
    throw std::invalid_argument(
        "nothing to look at: the scene's bounding box is empty or not finite (the cell has no "
        "part with geometry, or a pose is not finite)");
  if (!(aspect > 0.0) || !std::isfinite(aspect))
    throw std::invalid_argument("the view's aspect ratio is " + std::to_string(aspect) +
                                ", expected a positive width/height ratio");
  if (!(fit.verticalFovDegrees > 0.0 && fit.verticalFovDegrees < 180.0))
    throw std::invalid_argument("the camera's vertical field of view is " +
                                std::to_string(fit.verticalFovDegrees) +
                                " degrees, expected a value in (0, 180)");
  if (!(fit.margin >= 0.0 && fit.margin <= 0.45))
    throw std::invalid_argument("the framing margin is " + std::to_string(fit.margin) +
                                ", expected a value in [0, 0.45]");

  const Matrix3 axes = viewAxes(fit.view);
  const Vector3 right = axes.col(0), up = axes.col(1), back = axes.col(2);

  // Corners relative to the centre, in world axes.
  const Vector3 centre = boxAxes * (0.5 * (box.min + box.max));
  std::array<Vector3, 8> corners;
  for (int k = 0; k < 8; ++k)
    corners[k] =
        boxAxes * Vector3(k & 1 ? box.max.x() : box.min.x(), k & 2 ? box.max.y() : box.min.y(),
                          k & 4 ? box.max.z() : box.min.z()) -
        centre;
  // The usable part of the image, in [-1, 1] normalized coordinates, after the margins.
  const double usable = 1.0 - 2.0 * fit.margin;
  // A flat box seen edge-on still needs a non-zero extent.
  const double minExtent = 1e-3 * std::max(1e-3, (box.max - box.min).norm());

  Camera camera;
  camera.target = centre;
  camera.up = up;
  camera.projection = fit.projection;
  camera.verticalFovDegrees = fit.verticalFovDegrees;
  if (fit.projection == Projection::Orthographic) {
    double halfHeight = minExtent;
    double depth = 0.0;
    for (const Vector3& c : corners) {
      halfHeight = std::max({halfHeight, std::abs(c.dot(up)), std::abs(c.dot(right)) / aspect});
      depth = std::max(depth, std::abs(c.dot(back)));
    }
    camera.orthoHalfHeight = halfHeight / usable;
    // Far enough that the whole box is in front of the eye; depth does not change the image.
    camera.eye = centre + back * (2.0 * depth + 2.0 * camera.orthoHalfHeight + 1.0);
    return camera;
  }
  // Perspective: a corner at right/up offsets (x, y) and depth z towards the eye is inside
  // the frustum of an eye at distance d when |x| <= (d - z) tan(hfov/2), same for y.
  const double tanV = std::tan(0.5 * fit.verticalFovDegrees * M_PI / 180.0) * usable;
  const double tanH = tanV * aspect;
  double distance = 0.0;
  for (const Vector3& c : corners) {
    const double z = c.dot(back);
    distance = std::max({distance, std::abs(c.dot(right)) / tanH + z,
                         std::abs(c.dot(up)) / tanV + z, minExtent / tanV + z});
  }
  camera.eye = centre + back * distance;
  return camera;
}

}  // namespace afford::render
