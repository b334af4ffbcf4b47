/// @file viewport.hpp
/// The 3D view of the studio: a render::Scene seen by an orbit camera, with picking of bodies.
///
/// Two back-ends draw the same osg scene with the same camera and lights:
///  - OpenGL (`afford_gui_opengl`): a QOpenGLWidget driving an embedded osgViewer, on screen;
///  - software (`afford_gui_software`): afford::render's OSMesa renderer into a QImage painted
///    by a plain QWidget, for platforms without OpenGL (QT_QPA_PLATFORM=offscreen, CI).
/// They cannot share a process: linking afford::render binds every gl* call of the process to
/// OSMesa (docs/render.md), which would leave the OpenGL back-end drawing nothing. So each
/// executable links exactly one back-end library, which defines createViewport() and
/// viewportBackend() below; `afford-studio` (OpenGL) hands over to `afford-studio-software`
/// at start when the platform offers no OpenGL (docs/user-guide.md, "Viewport back-ends").
///
/// Thread safety: GUI thread only.
#pragma once

#include <QImage>
#include <QPoint>
#include <QWidget>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "afford/render/camera.hpp"
#include "afford/render/gizmo.hpp"
#include "afford/render/scene.hpp"

namespace osg {
class Group;
}

namespace afford::gui {

enum class ViewportBackend { OpenGL, Software };

/// A point on a face of a link's collision geometry under the mouse (what a contact from face
/// needs). The fields are those of render::PickHit (afford/render/picking.hpp).
struct FacePick {
  std::string part;  ///< prefix
  std::string link;  ///< the part's own link name, unprefixed
  int geometry = 0;  ///< index among the link's collision geometries
  /// As editor::contactFromFace takes it: a triangle of a mesh, 0..5 for a box's +x -x +y -y
  /// +z -z, 0 / 1 for a cylinder's +z / -z cap; -1 for no flat face (a sphere, a cylinder's
  /// side).
  int face = -1;
  Vector3 point, normal;  ///< world frame; the normal out of the body
  double distance = 0.0;  ///< from the ray's origin
};
const char* toString(ViewportBackend backend);

/// Base of both back-ends: camera (orbit with the left button, pan with the middle or
/// shift+left, zoom with the wheel), fit and standard views, picking (render::Scene::pick on
/// the collision geometry, so overlays are never hit), a translate/rotate gizmo
/// (render::Gizmo) dragged with the left button, and the lights of afford::render (headlight
/// plus a key light fixed in the world).
class Viewport : public QWidget {
  Q_OBJECT
 public:
  explicit Viewport(QWidget* parent = nullptr);
  ~Viewport() override;

  /// Shows `scene` (kept alive by the caller; null: empty view).
  void setScene(std::shared_ptr<render::Scene> scene);
  const std::shared_ptr<render::Scene>& scene() const { return scene_; }
  const render::Camera& camera() const { return camera_; }
  void setCamera(const render::Camera& camera);
  /// Frames the scene from a named view (5 % margin), as `afford render --view` does.
  void fit(render::View view);
  /// Fits again from the last named view (after the scene changed size). Until the camera is
  /// moved otherwise, a resize of the view fits again (the whole scene stays in the picture).
  void fitLastView();
  /// Whether the camera is as the last fit left it (no orbit, pan, zoom or setCamera since).
  bool fitted() const { return fitted_; }
  /// Moves the camera so that it looks at `target` from the same direction and distance.
  void centreOn(const Vector3& target);
  /// Frames the bodies named (prefixed body frame names) from the current view direction;
  /// names not drawn are ignored. Returns whether one was found.
  bool frameBodies(const std::vector<std::string>& frames);
  /// The prefixed name of the body frame whose collision geometry is under widget pixel
  /// `position` (the configuration shown; ghost, overlays and gizmo excluded).
  std::optional<std::string> bodyAt(QPoint position) const;
  /// The nearest face of the collision geometry (of the configuration shown) under widget
  /// pixel `position`; nullopt when the ray meets none.
  std::optional<FacePick> facePickAt(QPoint position) const;
  /// Where the world point `p` is drawn, in widget pixels (pixel (i, j) spans [i, i + 1) x
  /// [j, j + 1) around (i, j); toPoint() gives the pixel); nullopt behind the camera.
  std::optional<QPointF> pixelOf(const Vector3& p) const;
  /// The world ray through the centre of widget pixel `position` (render::rayThroughPixel at
  /// x + 0.5, y + 0.5). Precondition: the widget has a size.
  render::Ray rayAt(QPointF position) const;
  /// The world length one pixel spans at the depth of `p` (render::worldPerPixel).
  double worldPerPixel(const Vector3& p) const;

  /// Shows the gizmo at `pose` (world axes unless `localAxes`), about 90 pixels long whatever
  /// the zoom; nullopt hides it (and ends a drag). Moving it during a drag keeps the drag.
  void setGizmo(std::optional<SE3> pose, bool localAxes = false);
  /// The gizmo shown, null when hidden. Its active handle (yellow) is the one being dragged,
  /// or else the one under the mouse.
  const render::Gizmo* gizmo() const { return gizmoShown_ ? gizmo_.get() : nullptr; }
  /// Whether a gizmo drag is under way (from the press on a handle to the release).
  bool draggingGizmo() const { return drag_.has_value(); }
  /// Snapping of gizmo drags: translation in metres, rotation in radians; 0 is off. Throws
  /// std::invalid_argument for a negative or non-finite step.
  void setSnapping(double translationStep, double angleStep);
  double translationStep() const { return translationStep_; }
  double angleStep() const { return angleStep_; }
  /// In face-picking mode a click reports facePicked (or facePickMissed) instead of
  /// bodyPicked, and the gizmo is not dragged.
  void setFacePicking(bool on) { facePicking_ = on; }
  bool facePicking() const { return facePicking_; }
  /// The picture as last drawn, at the widget's size.
  virtual QImage grabFrame() = 0;
  /// Redraws (after the scene's configuration or overlays changed).
  virtual void refresh() = 0;
  virtual ViewportBackend backend() const = 0;

 signals:
  /// A click (without drag) on a body.
  void bodyPicked(const QString& frameName);
  /// A click in face-picking mode on collision geometry, and one that met none.
  void facePicked(const afford::gui::FacePick& pick);
  void facePickMissed();
  /// A gizmo drag moved the pose to `pose` (render::dragTranslate / dragRotate from the pose
  /// at the press, with the snapping steps); emitted at each move that changes it.
  void gizmoDragged(const afford::SE3& pose);
  /// The gizmo drag ended (mouse released): the edits of the drag are one undo step.
  void gizmoReleased();
  /// A right click: the window offers its context menu at `globalPosition`.
  void contextMenuAt(QPoint globalPosition);

 protected:
  /// The node the back-end draws: lights and the scene's root.
  osg::Group* drawRoot() const;
  void mousePressEvent(QMouseEvent* event) override;
  void mouseMoveEvent(QMouseEvent* event) override;
  void mouseReleaseEvent(QMouseEvent* event) override;
  void wheelEvent(QWheelEvent* event) override;
  void contextMenuEvent(QContextMenuEvent* event) override;
  /// Keeps the gizmo's size on screen (back-ends that override it call it).
  void resizeEvent(QResizeEvent* event) override;
  double aspect() const;

 private:
  std::shared_ptr<render::Scene> scene_;
  render::Camera camera_;
  render::View lastView_ = render::View::Iso;
  bool fitted_ = false;
  struct Lights;
  std::unique_ptr<Lights> lights_;
  void updateGizmoSize();
  struct GizmoDrag {
    render::GizmoHandle handle;
    Vector3 axis;  ///< world, at the press
    SE3 start;
    render::Ray pressed;
    SE3 last;
  };
  std::unique_ptr<render::Gizmo> gizmo_;
  bool gizmoShown_ = false;
  std::optional<GizmoDrag> drag_;
  double translationStep_ = 0.0, angleStep_ = 0.0;
  QPoint pressPosition_, lastPosition_;
  bool dragged_ = false;
  bool facePicking_ = false;
};

/// The back-end this executable links (defined by the back-end library).
ViewportBackend viewportBackend();
/// A viewport of that back-end.
Viewport* createViewport(QWidget* parent);

}  // namespace afford::gui
