#include "afford/render/offscreen_renderer.hpp"

// OSMesa first: it defines the GL types and prototypes OSG's headers then reuse.
#include <GL/osmesa.h>
#include <dlfcn.h>
#include <osg/GLExtensions>
#include <osg/LightSource>
#include <osgText/Text>
#include <osgViewer/Viewer>

#include <cassert>
#include <cmath>
#include <sstream>
#include <stdexcept>

// --- Why gl* calls reach OSMesa ------------------------------------------------------------
// Debian's libosg/libosgUtil/libosgViewer are linked against libGL.so.1 (glvnd). glvnd's gl*
// entry points jump through libGLdispatch's table of the current *GLX/EGL* context; an OSMesa
// context is neither, so every call made that way would be a silent no-op and the image would
// stay whatever was in the buffer. OSG reaches GL in two ways:
//
// 1. Core GL 1.x functions that libosg calls directly (glClear, glViewport, glDrawArrays...).
//    The dynamic linker binds them to the first definition in the process's global scope,
//    searched breadth-first from the executable.
// 2. Everything else (buffer objects, shaders, glGetStringi...) through
//    osg::getGLExtensionFuncPtr, which in OSG 3.6.5 on Linux is dlsym(RTLD_DEFAULT, name): the
//    same global-scope search. (libosg has no reference to glXGetProcAddress; newer OSG
//    versions ask glXGetProcAddressARB first, which the check below would report.)
//
// afford::render is a static library that calls OSMesa, so libOSMesa is a direct dependency
// of the executable while libGL is only a dependency of libosg, one level further down: for
// both kinds of calls OSMesa's exported gl* functions (which dispatch to the current OSMesa
// context through Mesa's glapi) are found before libGL's. No symbol is interposed. The flip
// side: every gl* call of such a process binds to OSMesa, on-screen GLX rendering included,
// which is why the studio's viewport links afford::render_scene and not this library.
//
// The order is a property of how the executable was linked, so the constructor checks it
// (checkCoreDispatch, checkExtensionDispatch) and throws instead of rendering empty images.

namespace afford::render {
namespace {

constexpr int kMaxFramebufferSide = 8192;

std::string libraryOf(const void* address) {
  Dl_info info{};
  if (!address || !dladdr(address, &info) || !info.dli_fname) return "(not found)";
  return info.dli_fname;
}

void checkCoreDispatch() {
  const std::string glClearFrom = libraryOf(dlsym(RTLD_DEFAULT, "glClear"));
  const std::string osmesaFrom = libraryOf(dlsym(RTLD_DEFAULT, "OSMesaCreateContextExt"));
  if (glClearFrom != osmesaFrom)
    throw std::runtime_error(
        "OffscreenRenderer: glClear resolves to " + glClearFrom + ", not to OSMesa (" + osmesaFrom +
        "); link afford::render before any libGL/libOpenGL so that OSMesa's GL functions are "
        "found first (see offscreen_renderer.hpp)");
}

// Requires the OSMesa context to be current. OSMesa's own lookup answers from Mesa's glapi;
// OSG's may find OSMesa's exported copy of the same entry point: either library is fine.
void checkExtensionDispatch() {
  const std::string fromOsg = libraryOf(osg::getGLExtensionFuncPtr("glGenBuffers"));
  const std::string osmesa = libraryOf(dlsym(RTLD_DEFAULT, "OSMesaCreateContextExt"));
  const std::string glapi =
      libraryOf(reinterpret_cast<void*>(OSMesaGetProcAddress("glGenBuffers")));
  if (fromOsg != osmesa && fromOsg != glapi)
    throw std::runtime_error("OffscreenRenderer: OSG's extension lookup finds glGenBuffers in " +
                             fromOsg + ", not in OSMesa (" + osmesa + " or " + glapi +
                             "); OSG would call GL functions with no current context (see "
                             "offscreen_renderer.cpp)");
}

void checkUnit(const Colour& c, const char* what) {
  for (int i = 0; i < 4; ++i)
    if (!(c[i] >= 0.0 && c[i] <= 1.0)) {
      std::ostringstream os;
      os << what << ": component " << i << " is " << c[i] << ", expected a value in [0, 1]";
      throw std::invalid_argument(os.str());
    }
}

void checkOptions(const RenderOptions& o) {
  if (o.width < 1 || o.width > kMaxFramebufferSide || o.height < 1 ||
      o.height > kMaxFramebufferSide)
    throw std::invalid_argument("render size " + std::to_string(o.width) + "x" +
                                std::to_string(o.height) + ": each side must be in [1, " +
                                std::to_string(kMaxFramebufferSide) + "]");
  if (o.supersampling < 1 || o.supersampling > 4)
    throw std::invalid_argument("supersampling is " + std::to_string(o.supersampling) +
                                ", expected 1 (none) to 4");
  if (o.width * o.supersampling > kMaxFramebufferSide ||
      o.height * o.supersampling > kMaxFramebufferSide)
    throw std::invalid_argument("render size " + std::to_string(o.width) + "x" +
                                std::to_string(o.height) + " with supersampling " +
                                std::to_string(o.supersampling) + " exceeds " +
                                std::to_string(kMaxFramebufferSide) + " pixels on a side");
  checkUnit(o.background, "background colour");
}

osg::Vec3d toOsg(const Vector3& v) {
  return osg::Vec3d(v.x(), v.y(), v.z());
}

}  // namespace

struct OffscreenRenderer::Impl {
  RenderOptions options;
  int framebufferWidth = 0, framebufferHeight = 0;
  OSMesaContext context = nullptr;
  std::vector<std::uint8_t> framebuffer;  // bottom row first (OSMesa's default)
  osg::ref_ptr<osgViewer::Viewer> viewer;
  osg::ref_ptr<osg::Group> root;       // key light, the scene being drawn, the caption
  osg::ref_ptr<osg::Group> sceneSlot;  // holds the last scene drawn (its GL objects live here)
  osg::ref_ptr<osg::Camera> captionCamera;
  osg::ref_ptr<osgText::Text> captionText;
  std::string renderer;

  void makeCurrent() {
    if (!OSMesaMakeCurrent(context, framebuffer.data(), GL_UNSIGNED_BYTE, framebufferWidth,
                           framebufferHeight))
      throw std::runtime_error("OffscreenRenderer: OSMesaMakeCurrent failed");
  }
  osg::State* state() const { return viewer->getCamera()->getGraphicsContext()->getState(); }
};

OffscreenRenderer::OffscreenRenderer(const RenderOptions& options) : impl_(new Impl) {
  checkOptions(options);
  checkCoreDispatch();
  Impl& d = *impl_;
  d.options = options;
  d.framebufferWidth = options.width * options.supersampling;
  d.framebufferHeight = options.height * options.supersampling;
  d.framebuffer.assign(4 * std::size_t(d.framebufferWidth) * d.framebufferHeight, 0);
  d.context = OSMesaCreateContextExt(OSMESA_RGBA, 24, 0, 0, nullptr);
  if (!d.context) throw std::runtime_error("OffscreenRenderer: OSMesaCreateContextExt failed");
  try {
    d.makeCurrent();
    checkExtensionDispatch();
    if (const GLubyte* r = glGetString(GL_RENDERER)) d.renderer = reinterpret_cast<const char*>(r);

    d.viewer = new osgViewer::Viewer;
    d.viewer->setThreadingModel(osgViewer::ViewerBase::SingleThreaded);
    // OSG draws into "a window" that is the current context; making it current is ours.
    d.viewer->setUpViewerAsEmbeddedInWindow(0, 0, d.framebufferWidth, d.framebufferHeight);
    d.viewer->setLightingMode(osg::View::HEADLIGHT);
    osg::Light* head = d.viewer->getLight();
    head->setAmbient(osg::Vec4(0.3f, 0.3f, 0.3f, 1));
    head->setDiffuse(osg::Vec4(0.6f, 0.6f, 0.6f, 1));
    head->setSpecular(osg::Vec4(0.2f, 0.2f, 0.2f, 1));

    d.root = new osg::Group;
    d.sceneSlot = new osg::Group;
    d.root->addChild(d.sceneSlot.get());
    if (options.keyLight) {
      addKeyLight(*d.root);
    }

    // The caption: a pixel-aligned overlay drawn after the scene.
    d.captionCamera = new osg::Camera;
    d.captionCamera->setReferenceFrame(osg::Transform::ABSOLUTE_RF);
    d.captionCamera->setProjectionMatrixAsOrtho2D(0, d.framebufferWidth, 0, d.framebufferHeight);
    d.captionCamera->setViewMatrix(osg::Matrix::identity());
    d.captionCamera->setClearMask(GL_DEPTH_BUFFER_BIT);
    d.captionCamera->setRenderOrder(osg::Camera::POST_RENDER);
    d.captionCamera->setAllowEventFocus(false);
    d.captionText = new osgText::Text;
    const float characterSize = std::max(10.0f, 0.065f * float(d.framebufferHeight));
    d.captionText->setCharacterSize(characterSize);
    d.captionText->setColor(osg::Vec4(0.1f, 0.1f, 0.12f, 1));
    d.captionText->setPosition(
        osg::Vec3(0.5f * characterSize, float(d.framebufferHeight) - 1.3f * characterSize, 0));
    osg::ref_ptr<osg::Geode> captionGeode = new osg::Geode;
    captionGeode->addDrawable(d.captionText.get());
    captionGeode->getOrCreateStateSet()->setMode(GL_LIGHTING, osg::StateAttribute::OFF);
    d.captionCamera->addChild(captionGeode.get());
    d.captionCamera->setNodeMask(0);
    d.root->addChild(d.captionCamera.get());

    d.viewer->setSceneData(d.root.get());
    d.viewer->realize();
  } catch (...) {
    d.viewer = nullptr;
    OSMesaDestroyContext(d.context);
    throw;
  }
}

OffscreenRenderer::~OffscreenRenderer() {
  Impl& d = *impl_;
  // OSG deletes the GL objects of what it drew when its context closes; the OSMesa context
  // must be current for that, and the last scene is still attached so that its buffer objects
  // are released too (a later context reusing this context id must not see stale names).
  if (OSMesaMakeCurrent(d.context, d.framebuffer.data(), GL_UNSIGNED_BYTE, d.framebufferWidth,
                        d.framebufferHeight)) {
    d.root->releaseGLObjects(d.state());
    d.viewer = nullptr;
  }
  OSMesaDestroyContext(d.context);
}

const RenderOptions& OffscreenRenderer::options() const {
  return impl_->options;
}
std::string OffscreenRenderer::glRenderer() const {
  return impl_->renderer;
}

Image OffscreenRenderer::render(osg::Node& scene, const Camera& camera,
                                const std::string& caption) {
  checkCamera(camera);
  Impl& d = *impl_;
  d.makeCurrent();

  if (d.sceneSlot->getNumChildren() == 0 || d.sceneSlot->getChild(0) != &scene) {
    // The previous scene leaves this context: drop its GL objects here, not in another one.
    if (d.sceneSlot->getNumChildren() > 0) d.sceneSlot->releaseGLObjects(d.state());
    d.sceneSlot->removeChildren(0, d.sceneSlot->getNumChildren());
    d.sceneSlot->addChild(&scene);
  }
  d.captionText->setText(caption);
  d.captionCamera->setNodeMask(caption.empty() ? 0u : ~0u);

  osg::Camera* c = d.viewer->getCamera();
  const Colour& bg = d.options.background;
  c->setClearColor(osg::Vec4(float(bg[0]), float(bg[1]), float(bg[2]), float(bg[3])));
  c->setViewMatrixAsLookAt(toOsg(camera.eye), toOsg(camera.target), toOsg(camera.up));
  const double aspect = double(d.framebufferWidth) / d.framebufferHeight;
  // Near/far are recomputed by OSG from the scene's bounds at each frame.
  const double distance = (camera.target - camera.eye).norm();
  if (camera.projection == Projection::Perspective) {
    c->setProjectionMatrixAsPerspective(camera.verticalFovDegrees, aspect, 0.01 * distance,
                                        100.0 * distance);
  } else {
    const double h = camera.orthoHalfHeight;
    c->setProjectionMatrixAsOrtho(-h * aspect, h * aspect, -h, h, 0.0, 2.0 * distance + 1.0);
  }
  d.viewer->frame();
  glFinish();

  // Flip to top row first, and box-filter the supersampled framebuffer down.
  const int ss = d.options.supersampling;
  Image image(d.options.width, d.options.height);
  const bool opaque = bg[3] >= 1.0;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) {
      unsigned sum[4] = {0, 0, 0, 0};
      for (int sy = 0; sy < ss; ++sy) {
        const int row = d.framebufferHeight - 1 - (y * ss + sy);
        for (int sx = 0; sx < ss; ++sx) {
          const std::uint8_t* p =
              &d.framebuffer[4 * (std::size_t(row) * d.framebufferWidth + x * ss + sx)];
          for (int k = 0; k < 4; ++k) sum[k] += p[k];
        }
      }
      std::uint8_t* out = image.pixel(x, y);
      const unsigned n = unsigned(ss * ss);
      for (int k = 0; k < 4; ++k) out[k] = std::uint8_t((sum[k] + n / 2) / n);
      // Blending translucent overlays also blends the destination alpha; an opaque
      // background means an opaque image.
      if (opaque) out[3] = 255;
    }
  return image;
}

}  // namespace afford::render
