#include "common.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "afford/cell/examples.hpp"
#include "afford/io/urdf.hpp"
#include "afford/model/configuration.hpp"
#include "afford/planning/trajectory_export.hpp"

namespace afford::cli {

PluginRegistry& plugins() {
  static PluginRegistry registry;
  static const bool loaded = [] {
    std::vector<std::string> errors;
    registry.loadDefault(&errors);
    for (const auto& e : errors) std::cerr << "afford: warning: " << e << "\n";
    return true;
  }();
  (void)loaded;
  return registry;
}

void addCellInput(CLI::App* command, CellInput& input, const std::string& what) {
  auto* file = command->add_option("file", input.file, "Project file (.afford) " + what);
  auto* example = command->add_option(
      "--example", input.example, "A built-in example instead of a file (afford example --list)");
  file->excludes(example);
}

LoadedCell loadCellInput(const CellInput& input) {
  if (input.file.empty() == input.example.empty())
    throw std::invalid_argument("give a project FILE or --example NAME (not both)");
  LoadedCell out;
  if (!input.example.empty()) {
    out.cell = exampleCell(input.example);
    out.source = "example '" + input.example + "'";
    return out;
  }
  storage::OpenOptions o;
  o.readOnly = true;
  const auto db = storage::ProjectDatabase::open(input.file, o);
  out.cell = db.loadCell();
  out.settings = db.loadSettings();
  out.source = "project '" + input.file + "'";
  return out;
}

std::shared_ptr<const Problem> problemOf(const CellDescription& cell, int acmSamples,
                                         std::uint64_t seed) {
  ProblemOptions po;
  po.computeAcm = acmSamples > 0;
  po.acm.samples = std::max(acmSamples, 1);
  po.acm.seed = seed;
  return buildProblem(cell, ImportOptions(), po);
}

ProgressLine::ProgressLine() : terminal_(::isatty(::fileno(stderr)) == 1) {}

ProgressLine::~ProgressLine() {
  clear();
}

void ProgressLine::update(const std::string& text, bool force) {
  if (!terminal_) return;
  const auto now = std::chrono::steady_clock::now();
  if (!force && shown_ && now - last_ < std::chrono::milliseconds(100)) return;
  last_ = now;
  std::cerr << "\r\033[K" << text << std::flush;
  shown_ = true;
}

void ProgressLine::clear() {
  if (terminal_ && shown_) std::cerr << "\r\033[K" << std::flush;
  shown_ = false;
}

namespace {
void raiseCancel(int) {
  CancelOnInterrupt::flag() = true;
}
}  // namespace

std::atomic<bool>& CancelOnInterrupt::flag() {
  static std::atomic<bool> cancelled{false};
  return cancelled;
}

CancelOnInterrupt::CancelOnInterrupt() {
  flag() = false;
  previous_ = std::signal(SIGINT, raiseCancel);
}

CancelOnInterrupt::~CancelOnInterrupt() {
  std::signal(SIGINT, previous_ == SIG_ERR ? SIG_DFL : previous_);
}

std::string formatSeconds(double seconds) {
  std::ostringstream os;
  os << std::fixed << std::setprecision(seconds < 10 ? 3 : 1) << seconds << " s";
  return os.str();
}

void writeProject(const CellDescription& cell, const SolveSettings& settings,
                  const std::string& output, bool force) {
  CellDescription stored = cell;
  for (CellPart& part : stored.parts)
    if (part.source.meshes.empty()) embedMeshes(part.source, ImportOptions());
  validate(settings);
  std::error_code ec;
  if (std::filesystem::exists(output, ec) && !force)
    throw std::invalid_argument("'" + output + "' exists; give --force to overwrite it");
  // Written beside the target and renamed when complete, so a failure or a kill never leaves a
  // half-written project under the target's name.
  const std::string partial = output + ".partial";
  struct RemoveOnFailure {
    std::string path;
    bool done = false;
    ~RemoveOnFailure() {
      if (done) return;
      std::error_code e;
      for (const char* suffix : {"", "-wal", "-shm"}) std::filesystem::remove(path + suffix, e);
    }
  } guard{partial};
  {
    storage::OpenOptions o;
    o.overwrite = true;
    auto db = storage::ProjectDatabase::create(partial, o);
    db.saveCell(stored);
    db.saveSettings(settings);
  }
  std::filesystem::rename(partial, output, ec);
  if (ec) throw std::invalid_argument("cannot write '" + output + "': " + ec.message());
  guard.done = true;
}

storage::RunRecord pickRun(const storage::ProjectDatabase& db, std::optional<storage::RunId> id,
                           bool needTrajectory) {
  if (!id) {
    const auto runs = db.listRuns();
    for (auto it = runs.rbegin(); it != runs.rend(); ++it)
      if (it->hasTrajectory) {
        id = it->id;
        break;
      }
    if (!id)
      throw std::invalid_argument("project '" + db.path().string() +
                                  "' has no solved run yet; run 'afford solve " +
                                  db.path().string() + "' first");
  }
  storage::RunRecord run = db.loadRun(*id);
  if (needTrajectory && !run.trajectory)
    throw std::invalid_argument("run " + std::to_string(*id) + " of '" + db.path().string() +
                                "' is " + storage::toString(run.status) +
                                " and has no trajectory; 'afford runs' lists the solved ones");
  return run;
}

void expectSameCoordinates(const Model& model, const storage::RunTrajectory& trajectory) {
  if (trajectory.coordinateNames != configurationCoordinateNames(model))
    throw std::invalid_argument(
        "the run's configuration coordinates are not those of the project's cell (the cell was "
        "changed after the run); solve again to get a run of the current cell");
}

namespace {
// Index k with times[k] <= t < times[k + 1] (the last index when t is at or past the end).
std::size_t sampleBefore(const storage::RunTrajectory& trajectory, double time) {
  const auto& times = trajectory.times;
  if (times.empty()) throw std::invalid_argument("the run's trajectory has no sample");
  const auto it = std::upper_bound(times.begin(), times.end(), time);
  return it == times.begin() ? 0 : static_cast<std::size_t>(it - times.begin()) - 1;
}
}  // namespace

Vector configurationAt(const Model& model, const storage::RunTrajectory& trajectory, double time) {
  if (!std::isfinite(time))
    throw std::invalid_argument("time " + std::to_string(time) + " is not a finite number");
  const double t = std::clamp(time, 0.0, trajectory.duration);
  const std::size_t k = sampleBefore(trajectory, t);
  if (k + 1 >= trajectory.size()) return trajectory.configurations.back();
  const double t0 = trajectory.times[k], t1 = trajectory.times[k + 1];
  const double alpha = t1 > t0 ? (t - t0) / (t1 - t0) : 0.0;
  return interpolate(model, trajectory.configurations[k], trajectory.configurations[k + 1], alpha);
}

std::string transitionAt(const storage::RunTrajectory& trajectory, double time) {
  const std::size_t k = sampleBefore(trajectory, time);
  const int t = trajectory.transitions.at(k);
  return t >= 0 ? trajectory.transitionNames.at(static_cast<std::size_t>(t)) : std::string();
}

}  // namespace afford::cli
