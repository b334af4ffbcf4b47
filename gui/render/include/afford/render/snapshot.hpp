/// @file snapshot.hpp
/// What the CLI (and any caller with a Model) renders: one configuration as an image, or a
/// trajectory as a contact sheet. Callers only supply the Model and configurations; scene,
/// camera fit and renderer are set up here.
///
/// Thread safety: each call builds its own scene and renderer (see offscreen_renderer.hpp).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "afford/render/camera.hpp"
#include "afford/render/image.hpp"
#include "afford/render/offscreen_renderer.hpp"
#include "afford/render/scene.hpp"

namespace afford::render {

struct SnapshotOptions {
  RenderOptions render;  ///< size, background, anti-aliasing
  CameraFit camera;      ///< view, projection, margin
  SceneOptions scene;    ///< colours and overlays
};

/// The model at configuration q, with the camera fitted to the scene's bounds. Throws
/// std::invalid_argument as Scene, fitCamera and OffscreenRenderer do.
Image renderSnapshot(std::shared_ptr<const Model> model, const Vector& q,
                     const SnapshotOptions& options = {});

/// One frame of a trajectory: a configuration and the caption drawn on its tile (e.g. "t=1.20 s").
struct TrajectoryFrame {
  Vector configuration;
  std::string label;
};

struct ContactSheetOptions {
  int columns = 0;  ///< tiles per row; 0 = ceil(sqrt(number of frames))
  int tileWidth = 320;
  int tileHeight = 240;
  int spacing = 4;  ///< pixels between tiles and around the sheet, in [0, 256]
  Colour sheetBackground{1.0, 1.0, 1.0, 1.0};
  Colour tileBackground{0.93, 0.94, 0.96, 1.0};
  int supersampling = 1;
  CameraFit camera;
  SceneOptions scene;
};

/// Every frame rendered as a tile of a grid (row by row), all with one camera fitted to the
/// union of the scene's bounds over the frames. Throws std::invalid_argument for no frames,
/// a bad configuration (naming its frame), columns < 0, a tile size outside [1, 8192], a
/// sheet larger than 16384 pixels on a side, or a spacing out of range.
Image renderContactSheet(std::shared_ptr<const Model> model,
                         const std::vector<TrajectoryFrame>& frames,
                         const ContactSheetOptions& options = {});

}  // namespace afford::render
