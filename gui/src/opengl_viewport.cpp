// The OpenGL back-end: a QOpenGLWidget whose context an embedded osgViewer draws into (OSG's
// GraphicsWindowEmbedded draws into whatever context is current; Qt makes the widget's current
// around paintGL). Never linked together with afford::render (viewport.hpp).
#include <QOpenGLWidget>
#include <osg/Group>
#include <osgViewer/Viewer>

#include "afford/gui/viewport.hpp"

namespace afford::gui {
namespace {

// QOpenGLWidget draws into its own framebuffer object, not into framebuffer 0; OSG is told
// its id before each frame (GraphicsContext::setDefaultFboId) so that it binds that one.
class GlWidget : public QOpenGLWidget {
 public:
  GlWidget(Viewport* owner, osg::Group* root) : QOpenGLWidget(owner), root_(root) {
    setAttribute(Qt::WA_TransparentForMouseEvents);  // the Viewport handles the mouse
  }
  std::function<render::Camera()> camera;

 protected:
  void initializeGL() override {
    viewer_ = new osgViewer::Viewer;
    viewer_->setThreadingModel(osgViewer::ViewerBase::SingleThreaded);
    window_ = viewer_->setUpViewerAsEmbeddedInWindow(0, 0, scaledWidth(), scaledHeight());
    viewer_->setLightingMode(osg::View::HEADLIGHT);
    osg::Light* head = viewer_->getLight();
    head->setAmbient(osg::Vec4(0.3f, 0.3f, 0.3f, 1));
    head->setDiffuse(osg::Vec4(0.6f, 0.6f, 0.6f, 1));
    head->setSpecular(osg::Vec4(0.2f, 0.2f, 0.2f, 1));
    viewer_->getCamera()->setClearColor(osg::Vec4(0.93f, 0.94f, 0.96f, 1.0f));
    viewer_->setSceneData(root_);
    viewer_->realize();
  }
  void resizeGL(int, int) override {
    window_->resized(0, 0, scaledWidth(), scaledHeight());
    window_->getEventQueue()->windowResize(0, 0, scaledWidth(), scaledHeight());
  }
  void paintGL() override {
    window_->setDefaultFboId(defaultFramebufferObject());
    const render::Camera c = camera();
    const auto v = [](const Vector3& x) { return osg::Vec3d(x.x(), x.y(), x.z()); };
    osg::Camera* oc = viewer_->getCamera();
    oc->setViewport(0, 0, scaledWidth(), scaledHeight());
    oc->setViewMatrixAsLookAt(v(c.eye), v(c.target), v(c.up));
    const double aspect = double(scaledWidth()) / std::max(1, scaledHeight());
    const double distance = (c.target - c.eye).norm();
    if (c.projection == render::Projection::Perspective)
      oc->setProjectionMatrixAsPerspective(c.verticalFovDegrees, aspect, 0.01 * distance,
                                           100.0 * distance);
    else
      oc->setProjectionMatrixAsOrtho(-c.orthoHalfHeight * aspect, c.orthoHalfHeight * aspect,
                                     -c.orthoHalfHeight, c.orthoHalfHeight, 0.0,
                                     2.0 * distance + 1.0);
    viewer_->frame();
  }

 private:
  int scaledWidth() const { return std::max(1, int(width() * devicePixelRatioF())); }
  int scaledHeight() const { return std::max(1, int(height() * devicePixelRatioF())); }
  osg::ref_ptr<osg::Group> root_;
  osg::ref_ptr<osgViewer::Viewer> viewer_;
  osg::ref_ptr<osgViewer::GraphicsWindowEmbedded> window_;
};

class OpenGlViewport : public Viewport {
 public:
  explicit OpenGlViewport(QWidget* parent) : Viewport(parent) {
    gl_ = new GlWidget(this, drawRoot());
    gl_->camera = [this] { return camera(); };
  }
  QImage grabFrame() override { return gl_->grabFramebuffer(); }
  void refresh() override { gl_->update(); }
  ViewportBackend backend() const override { return ViewportBackend::OpenGL; }

 protected:
  void resizeEvent(QResizeEvent* event) override {
    gl_->setGeometry(rect());
    Viewport::resizeEvent(event);
  }

 private:
  GlWidget* gl_;
};

}  // namespace

ViewportBackend viewportBackend() {
  return ViewportBackend::OpenGL;
}

Viewport* createViewport(QWidget* parent) {
  return new OpenGlViewport(parent);
}

}  // namespace afford::gui
