#include "afford/render/snapshot.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace afford::render {

Image renderSnapshot(std::shared_ptr<const Model> model, const Vector& q,
                     const SnapshotOptions& options) {
  Scene scene(std::move(model), q, options.scene);
  OffscreenRenderer renderer(options.render);
  const Matrix3 axes = viewAxes(options.camera.view);
  const Camera camera =
      fitCamera(scene.bounds(axes), double(options.render.width) / options.render.height,
                options.camera, axes);
  return renderer.render(*scene.root(), camera);
}

Image renderContactSheet(std::shared_ptr<const Model> model,
                         const std::vector<TrajectoryFrame>& frames,
                         const ContactSheetOptions& options) {
  if (!model) throw std::invalid_argument("renderContactSheet: the model is null");
  if (frames.empty()) throw std::invalid_argument("renderContactSheet: no frames to render");
  if (options.columns < 0)
    throw std::invalid_argument("contact sheet columns is " + std::to_string(options.columns) +
                                ", expected 0 (automatic) or more");
  if (options.spacing < 0 || options.spacing > 256)
    throw std::invalid_argument("contact sheet spacing is " + std::to_string(options.spacing) +
                                ", expected a value in [0, 256]");
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const std::string what = "frame " + std::to_string(i) + " (" + frames[i].label + ")";
    checkConfiguration(*model, frames[i].configuration, what.c_str());
  }
  const int n = int(frames.size());
  const int columns =
      options.columns > 0 ? options.columns : int(std::ceil(std::sqrt(double(n)) - 1e-9));
  const int rows = (n + columns - 1) / columns;
  RenderOptions tile;
  tile.width = options.tileWidth;
  tile.height = options.tileHeight;
  tile.background = options.tileBackground;
  tile.supersampling = options.supersampling;
  OffscreenRenderer renderer(tile);  // checks the tile size

  const long sheetWidth = long(columns) * (tile.width + options.spacing) + options.spacing;
  const long sheetHeight = long(rows) * (tile.height + options.spacing) + options.spacing;
  if (sheetWidth > 16384 || sheetHeight > 16384)
    throw std::invalid_argument("contact sheet of " + std::to_string(sheetWidth) + "x" +
                                std::to_string(sheetHeight) +
                                " pixels: at most 16384 on a side (fewer frames or smaller tiles)");

  // One camera for every tile: fitted to the union of the bounds over the frames.
  Scene scene(std::move(model), frames.front().configuration, options.scene);
  const Matrix3 axes = viewAxes(options.camera.view);
  AxisAlignedBox bounds;
  for (const TrajectoryFrame& f : frames) {
    scene.setConfiguration(f.configuration);
    bounds.extend(scene.bounds(axes));
  }
  const Camera camera = fitCamera(bounds, double(tile.width) / tile.height, options.camera, axes);

  Image sheet{static_cast<int>(sheetWidth), static_cast<int>(sheetHeight)};
  const Colour& bg = options.sheetBackground;
  for (int y = 0; y < sheet.height; ++y)
    for (int x = 0; x < sheet.width; ++x)
      for (int k = 0; k < 4; ++k)
        sheet.pixel(x, y)[k] = std::uint8_t(std::lround(255.0 * std::clamp(bg[k], 0.0, 1.0)));
  for (int i = 0; i < n; ++i) {
    scene.setConfiguration(frames[i].configuration);
    const Image image = renderer.render(*scene.root(), camera, frames[i].label);
    const int x0 = options.spacing + (i % columns) * (tile.width + options.spacing);
    const int y0 = options.spacing + (i / columns) * (tile.height + options.spacing);
    for (int y = 0; y < image.height; ++y)
      std::copy_n(image.pixel(0, y), 4 * image.width, sheet.pixel(x0, y0 + y));
  }
  return sheet;
}

}  // namespace afford::render
