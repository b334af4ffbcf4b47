/// @file camera.hpp
/// Cameras for rendering a scene: a plain description (eye, target, up, projection) and the
/// automatic fit of a named view to a box.
///
/// Thread safety: plain values and pure functions.
#pragma once

#include <string>

#include "afford/render/box.hpp"

namespace afford::render {

/// Named view directions (z is up in the world):
///  - Iso: a 3/4 view from the front-right, above (eye direction (1, -1, 0.8));
///  - Front: from -y looking along +y (x to the right);
///  - Side: from +x looking along -x (y to the right);
///  - Top: from +z looking down (x to the right, y up in the image).
enum class View { Iso, Front, Top, Side };
enum class Projection { Perspective, Orthographic };

/// "iso", "front", "top", "side"; throws std::invalid_argument naming the text otherwise.
View parseView(const std::string& text);
const char* toString(View view);

struct Camera {
  Vector3 eye = Vector3(3, -3, 2.4);
  Vector3 target = Vector3::Zero();
  Vector3 up = Vector3::UnitZ();
  Projection projection = Projection::Perspective;
  double verticalFovDegrees = 30.0;  ///< perspective: full vertical field of view
  double orthoHalfHeight = 1.0;      ///< orthographic: half the visible height, in metres
};

/// Throws std::invalid_argument for a camera that cannot be drawn: a non-finite eye, target or
/// up, eye == target, up zero or parallel to the view direction, a perspective field of view
/// outside (0, 180) degrees or a non-positive orthographic half height.
void checkCamera(const Camera& camera);

struct CameraFit {
  View view = View::Iso;
  Projection projection = Projection::Perspective;
  double verticalFovDegrees = 30.0;
  /// Fraction of the image left free on each side of the box's projection.
  double margin = 0.05;
};

/// The axes of a view as columns of world_R_view: right, up (in the image) and back (from the
/// target towards the eye).
Matrix3 viewAxes(View view);

/// The camera looking at the centre of `box` from the direction of `fit.view` that sees every
/// corner of the box inside the image of width/height `aspect`, with the margin. The box is
/// expressed in the axes `boxAxes` (world_R_box): bounds taken in viewAxes(fit.view)
/// (Scene::bounds(viewAxes(view))) fit much tighter than world-aligned ones for the iso view.
/// Throws std::invalid_argument for an empty box, aspect <= 0 or not finite, a field of view
/// outside (0, 180), or a margin outside [0, 0.45].
Camera fitCamera(const AxisAlignedBox& box, double aspect, const CameraFit& fit = {},
                 const Matrix3& boxAxes = Matrix3::Identity());

}  // namespace afford::render
