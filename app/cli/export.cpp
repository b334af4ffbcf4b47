// `afford export`: a stored run's trajectory (JSON or CSV), one robot's controller program
// (a post-processor plugin: urscript, rapid, krl, joint-trajectory, ...), a part's annotations
// (SRDF), or the constraint graph (DOT), from a project file; and `afford import`: a project
// from a scene file.
#include <filesystem>
#include <fstream>
#include <iostream>

#include "afford/cell/cell.hpp"
#include "afford/graph/export.hpp"
#include "afford/planning/segment_labels.hpp"
#include "afford/planning/trajectory_export.hpp"
#include "afford/scene/scene_file.hpp"
#include "afford/session/program_export.hpp"
#include "afford/session/trajectory_files.hpp"
#include "afford/storage/cell_hash.hpp"
#include "afford/storage/project_database.hpp"
#include "commands.hpp"
#include "common.hpp"

namespace afford::cli {
namespace {

struct ExportOptions {
  std::string file;
  std::optional<storage::RunId> run;
  std::string format;
  std::string output;
  std::string part;
  std::string robot;
  std::vector<std::string> parameters;
  std::string outputDirectory;
} exportOptions;

struct ImportCommandOptions {
  std::string scene;
  std::string output;
  std::vector<std::string> packagePaths;
  bool force = false;
} importOptions;

std::ofstream openOutput(const std::string& path) {
  std::ofstream out(path, std::ios::binary);
  if (!out) throw std::invalid_argument("-o '" + path + "': cannot open the file for writing");
  return out;
}

void closeOutput(std::ofstream& out, const std::string& path) {
  out.close();
  if (!out) throw std::invalid_argument("-o '" + path + "': writing failed (disk full?)");
}

bool isFileFormat(const std::string& format) {
  return format == "json" || format == "csv" || format == "srdf" || format == "dot";
}

// A controller program through a post-processor plugin; the export is recorded in the project.
int runProgramExport(const ExportOptions& o) {
  if (!o.output.empty())
    throw std::invalid_argument("--format " + o.format +
                                " writes a program of one or more files: give a folder with --out "
                                "DIR, not -o");
  if (o.robot.empty()) {
    storage::OpenOptions ro;
    ro.readOnly = true;
    const auto db = storage::ProjectDatabase::open(o.file, ro);
    std::string robots;
    for (const CellPart& p : db.loadCell().parts)
      if (p.kind == PartKind::Robot) robots += (robots.empty() ? "" : ", ") + p.prefix;
    throw std::invalid_argument("--format " + o.format + " needs --robot NAME (robots: " +
                                (robots.empty() ? "none" : robots) + ")");
  }
  auto db = storage::ProjectDatabase::open(o.file);
  session::ProgramExportRequest request;
  request.run = o.run;
  request.postProcessor = o.format;
  request.robot = o.robot;
  request.parameters = o.parameters;
  request.outputDirectory = o.outputDirectory.empty() ? "." : o.outputDirectory;
  const auto result = session::exportProgram(db, plugins(), request);
  std::cout << "wrote";
  for (const auto& f : result.files) std::cout << " " << f.string();
  std::cout << ": robot '" << o.robot << "' of run " << result.run << " (" << o.format
            << "), recorded as export " << result.exportId << ", sha256 "
            << result.outputHash.substr(0, 12) << "\n";
  return 0;
}

int runExport(const ExportOptions& o) {
  if (!isFileFormat(o.format)) {
    std::string known;
    for (const PluginInfo& p : plugins().postProcessors()) {
      if (p.name == o.format) return runProgramExport(o);
      known += ", " + p.name;
    }
    throw std::invalid_argument("--format '" + o.format + "': expected json, csv, srdf, dot" +
                                (known.empty() ? " (no post-processor loaded: check "
                                                 "AFFORD_PLUGIN_PATH)"
                                               : known));
  }
  for (const auto& [flag, given] : {std::pair<const char*, bool>{"--robot", !o.robot.empty()},
                                    {"--param", !o.parameters.empty()},
                                    {"--out", !o.outputDirectory.empty()}})
    if (given)
      throw std::invalid_argument(std::string(flag) +
                                  " is for program formats (afford "
                                  "post-processors lists them), not --format " +
                                  o.format);
  if (o.output.empty()) throw std::invalid_argument("--format " + o.format + " needs -o FILE");
  storage::OpenOptions ro;
  ro.readOnly = true;
  const auto db = storage::ProjectDatabase::open(o.file, ro);
  if (const auto format = session::trajectoryFormatFromString(o.format)) {
    const storage::RunRecord run = pickRun(db, o.run, true);
    const session::WrittenTrajectory w = session::writeRunTrajectory(db, run, *format, o.output);
    if (w.solvedForAnotherCell)
      std::cerr << "afford: warning: run " << w.run
                << " was solved for another cell than the project's current one (edited after "
                   "the solve began); its trajectory may not fit the cell\n";
    if (!w.eventsFile)
      std::cout << "wrote " << o.output << ": run " << w.run << ", " << w.samples << " samples, "
                << w.duration << " s, " << w.events
                << " gripper events (schema: docs/trajectory.schema.json)\n";
    else
      std::cout << "wrote " << o.output << " (" << w.samples << " samples) and "
                << w.eventsFile->string() << " (" << w.events << " gripper events): run " << w.run
                << "\n";
    return 0;
  }
  const CellDescription cell = db.loadCell();
  if (o.format == "srdf") {
    std::vector<const CellPart*> candidates;
    std::string names;
    for (const CellPart& p : cell.parts) {
      names += (names.empty() ? "" : ", ") + p.prefix;
      if (o.part.empty()
              ? !annotationsOf(p).handles.empty() || !annotationsOf(p).grippers.empty() ||
                    !annotationsOf(p).contacts.empty() || !p.source.srdf.empty()
              : p.prefix == o.part)
        candidates.push_back(&p);
    }
    if (candidates.empty())
      throw std::invalid_argument("--part '" + o.part + "': no such model (models: " + names + ")");
    if (candidates.size() > 1)
      throw std::invalid_argument("several models have annotations; choose one with --part (" +
                                  names + ")");
    std::ofstream out = openOutput(o.output);
    out << writePartSrdf(*candidates.front());
    closeOutput(out, o.output);
    std::cout << "wrote " << o.output << ": the SRDF of '" << candidates.front()->prefix << "'\n";
    return 0;
  }
  if (o.format == "dot") {
    const auto problem = problemOf(cell, 0, 1);
    std::ofstream out = openOutput(o.output);
    out << toDot(*problem->graph);
    closeOutput(out, o.output);
    std::cout << "wrote " << o.output << ": " << problem->graph->states().size() << " states, "
              << problem->graph->transitions().size()
              << " transitions (render: dot -Tsvg FILE -o FILE.svg)\n";
    return 0;
  }
  throw std::logic_error("--format '" + o.format + "' is not handled");
}

int runImport(const ImportCommandOptions& o) {
  SceneOptions so;
  for (const auto& p : o.packagePaths) so.packageRoots.emplace_back(p);
  const SceneFile scene = loadSceneFile(o.scene, so);
  for (const auto& w : scene.warnings) std::cerr << "afford: warning: " << w << "\n";
  writeProject(scene.cell, scene.settings, o.output, o.force);
  std::size_t meshes = 0;
  for (const CellPart& p : scene.cell.parts) meshes += p.source.meshes.size();
  std::cout << "wrote " << o.output << ": cell '" << scene.cell.name << "', "
            << scene.cell.parts.size() << " models, " << meshes
            << " mesh files embedded; next: afford info " << o.output << "\n";
  return 0;
}

}  // namespace

void addExportCommands(CLI::App& app) {
  auto* c = app.add_subcommand(
      "export",
      "Export from a project: a run's trajectory (json, csv: time, joint values, segment "
      "transitions, gripper events), one robot's controller program (urscript, rapid, krl, "
      "joint-trajectory: any post-processor, see 'afford post-processors'), a model's "
      "annotations (srdf) or the constraint graph (dot)");
  c->add_option("file", exportOptions.file, "Project file")->required();
  c->add_option("--run", exportOptions.run, "Run id (default: the latest solved run)");
  c->add_option("--format", exportOptions.format,
                "json, csv, srdf, dot, or a post-processor (urscript, rapid, krl, "
                "joint-trajectory, ...)")
      ->required();
  c->add_option("-o,--output", exportOptions.output, "File to write (json, csv, srdf, dot)");
  c->add_option("--robot", exportOptions.robot, "The robot whose program to write (programs)");
  c->add_option("--param", exportOptions.parameters,
                "Post-processor parameter KEY=VALUE (repeatable; 'afford post-processors' "
                "lists them)");
  c->add_option("--out", exportOptions.outputDirectory,
                "Folder for the program's files (programs; default: the current folder)");
  c->add_option("--part", exportOptions.part, "The model whose SRDF to write (srdf)");
  registerCommand(c, [] { return runExport(exportOptions); });

  auto* i = app.add_subcommand("import",
                               "Build a project file from a scene file (YAML, docs/scene-file.md)");
  i->add_option("scene", importOptions.scene, "Scene file")->required();
  i->add_option("-o,--output", importOptions.output, "Project file to create")->required();
  i->add_option("--package-path", importOptions.packagePaths,
                "Folder holding ROS-style packages for package:// URIs (repeatable; searched "
                "before the scene's package_paths)");
  i->add_flag("--force", importOptions.force, "Overwrite an existing project file");
  registerCommand(i, [] { return runImport(importOptions); });
}

}  // namespace afford::cli
