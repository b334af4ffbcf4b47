// `afford render`: draw a built-in example's initial configuration to a PNG with the offscreen
// OSMesa renderer (no display needed). Everything past choosing the Model and configuration
// lives in afford::render (snapshot.hpp), so project files and stored trajectories only have
// to supply those.
#include <iostream>

#include "afford/cell/examples.hpp"
#include "afford/io/urdf.hpp"
#include "afford/render/image.hpp"
#include "afford/render/snapshot.hpp"
#include "commands.hpp"

namespace afford::cli {
namespace {

struct RenderCommandOptions {
  std::string example;
  std::string size = "800x600";
  std::string view = "iso";
  std::string output;
  int supersampling = 2;
  bool orthographic = false;
  bool showFrames = false;
  bool showContacts = false;
  bool goalGhost = false;
};

RenderCommandOptions renderOptions;

// The goal as a configuration: the initial one with the cell's goal joint values written in.
Vector goalConfiguration(const CellDescription& description, const Cell& cell) {
  Vector q = cell.initialConfiguration;
  for (const auto& [joint, values] : description.goalJointValues)
    setJointConfiguration(*cell.model, cell.model->jointIndex(joint), values, q);
  return q;
}

int runRender(const RenderCommandOptions& o) {
  // Bad options are reported before the (slower) model import and rendering.
  const render::ImageSize size = render::parseImageSize(o.size);
  render::SnapshotOptions snapshot;
  snapshot.render.width = size.width;
  snapshot.render.height = size.height;
  snapshot.render.supersampling = o.supersampling;
  snapshot.camera.view = render::parseView(o.view);
  snapshot.camera.projection =
      o.orthographic ? render::Projection::Orthographic : render::Projection::Perspective;
  snapshot.scene.showFrames = o.showFrames;
  snapshot.scene.showContacts = o.showContacts;

  const CellDescription description = exampleCell(o.example);
  const Cell cell = buildCell(description, ImportOptions());
  if (o.goalGhost) snapshot.scene.ghostConfiguration = goalConfiguration(description, cell);
  const render::Image image =
      render::renderSnapshot(cell.model, cell.initialConfiguration, snapshot);
  render::writePng(image, o.output);
  std::cout << "wrote " << o.output << ": " << image.width << "x" << image.height << ", "
            << o.example << " (" << render::toString(snapshot.camera.view) << " view)\n";
  return 0;
}

}  // namespace

void addRenderCommand(CLI::App& app) {
  auto* c = app.add_subcommand(
      "render", "Render a built-in example's initial configuration to a PNG (no display needed)");
  c->add_option("--example", renderOptions.example, "Built-in example name (afford example --list)")
      ->required();
  c->add_option("--size", renderOptions.size, "Image size WIDTHxHEIGHT")->capture_default_str();
  c->add_option("--view", renderOptions.view, "Camera direction: iso, front, top or side")
      ->capture_default_str();
  c->add_option("-o,--output", renderOptions.output, "The PNG file to write")->required();
  c->add_option("--supersampling", renderOptions.supersampling,
                "Anti-aliasing: draw N times larger and filter down (1 = none, up to 4)")
      ->capture_default_str();
  c->add_flag("--orthographic", renderOptions.orthographic,
              "Orthographic instead of perspective projection");
  c->add_flag("--show-frames", renderOptions.showFrames, "Draw gripper and handle frames");
  c->add_flag("--show-contacts", renderOptions.showContacts, "Draw contact polygons");
  c->add_flag("--goal-ghost", renderOptions.goalGhost,
              "Draw the goal configuration as a translucent ghost");
  registerCommand(c, [] { return runRender(renderOptions); });
}

}  // namespace afford::cli
