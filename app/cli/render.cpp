// `afford render`: draw a project's cell (or a built-in example) to a PNG with the offscreen
// OSMesa renderer (no display needed): the initial configuration, a stored run at a time, or a
// contact sheet of N frames of a run. Everything past choosing the Model and configurations
// lives in afford::render (snapshot.hpp).
#include <cmath>
#include <iostream>

#include "afford/cell/examples.hpp"
#include "afford/io/urdf.hpp"
#include "afford/planning/segment_labels.hpp"
#include "afford/render/image.hpp"
#include "afford/render/snapshot.hpp"
#include "commands.hpp"
#include "common.hpp"

#include <iomanip>
#include <sstream>

namespace afford::cli {
namespace {

struct RenderCommandOptions {
  CellInput input;
  std::optional<storage::RunId> run;
  std::optional<double> at;
  int frames = 0;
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

  const LoadedCell loaded = loadCellInput(o.input);
  const CellDescription& description = loaded.cell;
  const Cell cell = buildCell(description, ImportOptions());
  if (o.goalGhost) snapshot.scene.ghostConfiguration = goalConfiguration(description, cell);
  if (o.frames < 0)
    throw std::invalid_argument("--frames " + std::to_string(o.frames) + ": not negative");

  // Without --run, --at or --frames: the initial configuration.
  std::optional<storage::RunRecord> run;
  if (o.run || o.at || o.frames > 0) {
    if (o.input.file.empty())
      throw std::invalid_argument("--run, --at and --frames need a project FILE with a solved run");
    storage::OpenOptions ro;
    ro.readOnly = true;
    const auto db = storage::ProjectDatabase::open(o.input.file, ro);
    run = pickRun(db, o.run, true);
    expectSameCoordinates(*cell.model, *run->trajectory);
  }
  render::Image image;
  std::string what = "initial configuration";
  if (run && o.frames > 0) {
    const storage::RunTrajectory& t = *run->trajectory;
    // Captions in plain words ("1.2 s  grasp box by top"), not the graph's transition names.
    const TrajectoryExport samples = trajectoryExportOf(*run, description.name);
    const std::vector<std::string> steps =
        sampleLabels(*problemOf(description, 0, 0)->graph, samples);
    std::vector<render::TrajectoryFrame> frames;
    for (int k = 0; k < o.frames; ++k) {
      const double time = o.frames == 1 ? 0.0 : t.duration * k / (o.frames - 1);
      std::ostringstream label;
      label << std::fixed << std::setprecision(1) << time << " s  "
            << steps.at(sampleAt(samples, time));
      frames.push_back(
          {configurationAt(*cell.model, t.times, t.configurations, time), label.str()});
    }
    render::ContactSheetOptions sheet;
    const int columns = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(o.frames))));
    const int rows = (o.frames + columns - 1) / columns;
    sheet.tileWidth = std::max(32, size.width / columns);
    sheet.tileHeight = std::max(24, size.height / rows);
    sheet.supersampling = o.supersampling;
    sheet.camera = snapshot.camera;
    sheet.scene = snapshot.scene;
    image = render::renderContactSheet(cell.model, frames, sheet);
    what = std::to_string(o.frames) + " frames of run " + std::to_string(run->id);
  } else if (run) {
    const double time = o.at.value_or(run->trajectory->duration);
    image = render::renderSnapshot(
        cell.model,
        configurationAt(*cell.model, run->trajectory->times, run->trajectory->configurations, time),
        snapshot);
    std::ostringstream os;
    os << "run " << run->id << " at " << std::min(std::max(time, 0.0), run->trajectory->duration)
       << " s of " << run->trajectory->duration << " s";
    what = os.str();
  } else {
    image = render::renderSnapshot(cell.model, cell.initialConfiguration, snapshot);
  }
  render::writePng(image, o.output);
  std::cout << "wrote " << o.output << ": " << image.width << "x" << image.height << ", "
            << loaded.source << ", " << what << " (" << render::toString(snapshot.camera.view)
            << " view)\n";
  return 0;
}

}  // namespace

void addRenderCommand(CLI::App& app) {
  auto* c = app.add_subcommand(
      "render",
      "Render a project (its initial configuration, a stored run at a time, or a contact sheet "
      "of a run) or a built-in example to a PNG; no display needed");
  addCellInput(c, renderOptions.input, "to render");
  c->add_option("--run", renderOptions.run, "Run id (default: the latest solved run)");
  auto* at = c->add_option("--at", renderOptions.at, "Time in the run's trajectory, seconds");
  c->add_option("--frames", renderOptions.frames,
                "A contact sheet of N frames evenly spread over the run")
      ->excludes(at);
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
