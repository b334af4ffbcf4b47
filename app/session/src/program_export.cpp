#include "afford/session/program_export.hpp"

#include <unistd.h>

#include <fstream>

#include "afford/cell/cell.hpp"
#include "afford/io/import.hpp"
#include "afford/planning/problem_builder.hpp"
#include "afford/storage/replay.hpp"
#include "afford/storage/sha256.hpp"

namespace afford::session {

using namespace storage;

RobotTrajectory robotTrajectoryOfRun(const Model& model, const RunRecord& run,
                                     const std::string& robot, const std::string& project,
                                     const std::string& cell,
                                     const TimeParametrizationOptions& timing) {
  if (!run.trajectory)
    throw std::invalid_argument("run " + std::to_string(run.id) + " is " + toString(run.status) +
                                " and has no trajectory; 'afford runs' lists the solved ones");
  expectSameCoordinates(model, *run.trajectory);
  const RunTrajectory& t = *run.trajectory;
  std::vector<TrajectoryEventExport> events;
  for (const RunGripperEvent& e : t.events)
    events.push_back({e.time, e.duration, e.kind, e.gripper, e.handle});
  ProgramHeader header;
  header.project = project;
  header.cell = cell;
  header.run = run.id;
  header.seed = run.settings.seed;
  header.planner = run.settings.planner;
  header.optimizer = run.settings.optimizer;
  header.affordVersion = run.affordVersion;
  return robotTrajectoryOf(model, robot, t.times, t.configurations, t.velocities, events, header,
                           timing);
}

std::string programHash(const std::vector<ProgramFile>& files) {
  Sha256 hash;
  for (const ProgramFile& f : files) {
    hash.update(f.name);
    hash.update(std::string_view("\0", 1));
    hash.update(std::to_string(f.content.size()));
    hash.update(std::string_view("\0", 1));
    hash.update(f.content);
  }
  static const char* digits = "0123456789abcdef";
  std::string out;
  for (std::uint8_t b : hash.digest()) {
    out += digits[b >> 4];
    out += digits[b & 15];
  }
  return out;
}

namespace {

// Removes the files it holds unless released: what was written before a failure.
struct WrittenFiles {
  std::vector<std::filesystem::path> paths;
  bool keep = false;
  ~WrittenFiles() {
    if (keep) return;
    std::error_code ec;
    for (const auto& p : paths) std::filesystem::remove(p, ec);
  }
};

void writeFile(const std::filesystem::path& path, const std::string& content) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << content;
  out.close();
  if (!out)
    throw std::invalid_argument("--out '" + path.parent_path().string() + "': cannot write '" +
                                path.filename().string() + "' (permissions, disk full?)");
}

}  // namespace

ProgramExportResult exportProgram(ProjectDatabase& db, const PluginRegistry& registry,
                                  const ProgramExportRequest& request) {
  const std::shared_ptr<PostProcessor> post = registry.createPostProcessor(request.postProcessor);
  for (const std::string& assignment : request.parameters)
    post->editParameters().setFromAssignment(assignment);
  const RunRecord run = pickRun(db, request.run, true);
  if (run.status != RunStatus::Solved)
    throw std::invalid_argument("run " + std::to_string(run.id) + " is " + toString(run.status) +
                                ", not solved; export a solved run ('afford runs' lists them)");
  const CellDescription cell = db.loadCell();
  const Cell built = buildCell(cell, ImportOptions());
  // The solve pipeline timed the run with the task's scaling (solve_pipeline.hpp).
  const RobotTrajectory trajectory =
      robotTrajectoryOfRun(*built.model, run, request.robot, db.path().filename().string(),
                           cell.name, timeParametrizationOptions(cell.task));
  ProgramExportResult result;
  result.run = run.id;
  result.program = post->write(trajectory);
  result.outputHash = programHash(result.program);

  std::error_code ec;
  std::filesystem::create_directories(request.outputDirectory, ec);
  if (ec || !std::filesystem::is_directory(request.outputDirectory))
    throw std::invalid_argument("--out '" + request.outputDirectory.string() +
                                "': cannot create the folder (" + ec.message() + ")");
  WrittenFiles temporary, final;
  const std::string suffix = ".afford-tmp-" + std::to_string(getpid());
  for (const ProgramFile& f : result.program) {
    const auto path = request.outputDirectory / (f.name + suffix);
    temporary.paths.push_back(path);
    writeFile(path, f.content);
  }
  for (std::size_t k = 0; k < result.program.size(); ++k) {
    const auto target = request.outputDirectory / result.program[k].name;
    std::filesystem::rename(temporary.paths[k], target, ec);
    if (ec)
      throw std::invalid_argument("--out '" + request.outputDirectory.string() +
                                  "': cannot rename to '" + target.filename().string() + "' (" +
                                  ec.message() + ")");
    final.paths.push_back(target);
    result.files.push_back(target);
  }
  temporary.paths.clear();
  ExportRecord record;
  record.run = run.id;
  record.postProcessor = request.postProcessor;
  record.robot = request.robot;
  record.parameters = request.parameters;
  for (const ProgramFile& f : result.program) record.files.push_back(f.name);
  record.outputHash = result.outputHash;
  result.exportId = db.recordExport(record);
  final.keep = true;
  return result;
}

}  // namespace afford::session
