// The software back-end: afford::render's OSMesa renderer draws into an Image that a plain
// QWidget paints. Linked only into executables without the OpenGL back-end (viewport.hpp).
#include <QPainter>
#include <QResizeEvent>
#include <osg/Group>

#include "afford/gui/viewport.hpp"
#include "afford/render/offscreen_renderer.hpp"

namespace afford::gui {
namespace {

class SoftwareViewport : public Viewport {
 public:
  explicit SoftwareViewport(QWidget* parent) : Viewport(parent) {
    setAttribute(Qt::WA_OpaquePaintEvent);
  }
  QImage grabFrame() override {
    render();
    return frame_;
  }
  void refresh() override {
    stale_ = true;
    update();
  }
  ViewportBackend backend() const override { return ViewportBackend::Software; }

 protected:
  void paintEvent(QPaintEvent*) override {
    if (stale_ || frame_.size() != size()) render();
    QPainter painter(this);
    painter.drawImage(0, 0, frame_);
  }

 private:
  void render() {
    const int w = std::max(1, width()), h = std::max(1, height());
    if (!renderer_ || renderer_->options().width != w || renderer_->options().height != h) {
      render::RenderOptions o;
      o.width = w;
      o.height = h;
      renderer_.reset();  // one OSMesa context at a time
      renderer_ = std::make_unique<render::OffscreenRenderer>(o);
    }
    const render::Image image = renderer_->render(*drawRoot(), camera());
    frame_ = QImage(image.rgba.data(), image.width, image.height, 4 * image.width,
                    QImage::Format_RGBA8888)
                 .copy();
    stale_ = false;
  }
  std::unique_ptr<render::OffscreenRenderer> renderer_;
  QImage frame_;
  bool stale_ = true;
};

}  // namespace

ViewportBackend viewportBackend() {
  return ViewportBackend::Software;
}

Viewport* createViewport(QWidget* parent) {
  return new SoftwareViewport(parent);
}

}  // namespace afford::gui
