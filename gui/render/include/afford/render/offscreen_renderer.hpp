/// @file offscreen_renderer.hpp
/// Renders an OSG scene to an RGBA Image through OSMesa (Mesa's software rasterizer): no
/// display, no X server, no EGL. OSG is driven by an osgViewer::Viewer embedded in the OSMesa
/// buffer (GraphicsWindowEmbedded).
///
/// GL dispatch: Debian's OSG links libGL (glvnd), whose gl* entry points dispatch to the
/// current *GLX* context, which never exists here. Linking this static library makes libOSMesa
/// a direct dependency of the executable, so OSMesa's gl* symbols precede libGL's both for
/// OSG's direct calls and for its extension lookup (dlsym in the global scope); see
/// offscreen_renderer.cpp. The constructor checks this and throws std::runtime_error when the
/// process was linked otherwise (images would silently stay empty): do not link libGL or
/// libOpenGL directly into an executable that uses this renderer.
///
/// Thread safety: a renderer is used by one thread at a time; its OSMesa context is made
/// current on the calling thread by each render(). Distinct renderers are distinct contexts.
#pragma once

#include <memory>
#include <string>

#include "afford/render/camera.hpp"
#include "afford/render/image.hpp"
#include "afford/render/scene.hpp"  // Colour

namespace osg {
class Node;
}

namespace afford::render {

struct RenderOptions {
  int width = 800;   ///< output pixels, in [1, 8192]
  int height = 600;  ///< output pixels, in [1, 8192]
  Colour background{0.93, 0.94, 0.96, 1.0};
  /// Anti-aliasing by supersampling: the scene is drawn at this many times the size in each
  /// direction and box-filtered down. 1 (none) to 4; width and height times it at most 8192.
  int supersampling = 1;
  /// A directional key light from above front-left, besides the headlight.
  bool keyLight = true;
};

class OffscreenRenderer {
 public:
  /// Creates the OSMesa context and buffer and the embedded viewer. Throws
  /// std::invalid_argument naming the value for a size or supersampling out of range or a
  /// background component outside [0, 1]; std::runtime_error when OSMesa cannot create the
  /// context or the GL dispatch checks above fail.
  explicit OffscreenRenderer(const RenderOptions& options = {});
  ~OffscreenRenderer();
  OffscreenRenderer(const OffscreenRenderer&) = delete;
  OffscreenRenderer& operator=(const OffscreenRenderer&) = delete;

  /// Draws `scene` seen by `camera` and returns the image (options().width x height). A
  /// non-empty caption is drawn in the top-left corner (OSG's built-in font).
  /// Throws std::invalid_argument for a camera with a non-finite value, eye == target, up
  /// parallel to the view direction, a field of view outside (0, 180) or a non-positive
  /// orthographic half height.
  Image render(osg::Node& scene, const Camera& camera, const std::string& caption = {});

  const RenderOptions& options() const;
  /// The GL_RENDERER string of the OSMesa context (e.g. "llvmpipe (LLVM 15.0.6, 256 bits)").
  std::string glRenderer() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace afford::render
