#include "afford/storage/replay.hpp"

#include <stdexcept>

#include "afford/planning/trajectory_sampling.hpp"

namespace afford::storage {

RunRecord pickRun(const ProjectDatabase& db, std::optional<RunId> id, bool needTrajectory) {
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
  RunRecord run = db.loadRun(*id);
  if (needTrajectory && !run.trajectory)
    throw std::invalid_argument("run " + std::to_string(*id) + " of '" + db.path().string() +
                                "' is " + toString(run.status) +
                                " and has no trajectory; 'afford runs' lists the solved ones");
  return run;
}

void expectSameCoordinates(const Model& model, const RunTrajectory& trajectory) {
  if (trajectory.coordinateNames != configurationCoordinateNames(model))
    throw std::invalid_argument(
        "the run's configuration coordinates are not those of the project's cell (the cell was "
        "changed after the run); solve again to get a run of the current cell");
}

std::string transitionAt(const RunTrajectory& trajectory, double time) {
  const std::size_t k = sampleIndexAt(trajectory.times, time);
  const int t = trajectory.transitions.at(k);
  return t >= 0 ? trajectory.transitionNames.at(static_cast<std::size_t>(t)) : std::string();
}

TrajectoryExport trajectoryExportOf(const RunRecord& run, const std::string& cellName) {
  if (!run.trajectory)
    throw std::invalid_argument("run " + std::to_string(run.id) + " is " + toString(run.status) +
                                " and has no trajectory to export");
  const RunTrajectory& t = *run.trajectory;
  TrajectoryExport out;
  out.metadata.cell = cellName;
  out.metadata.planner = run.settings.planner;
  out.metadata.optimizer = run.settings.optimizer;
  out.metadata.seed = run.settings.seed;
  out.metadata.affordVersion = run.affordVersion;
  out.coordinateNames = t.coordinateNames;
  out.times = t.times;
  out.segments = t.segments;
  out.duration = t.duration;
  for (std::size_t k = 0; k < t.size(); ++k) {
    const Vector& q = t.configurations[k];
    out.configurations.emplace_back(q.data(), q.data() + q.size());
    const int label = t.transitions[k];
    out.transitions.push_back(label >= 0 ? t.transitionNames.at(static_cast<std::size_t>(label))
                                         : std::string());
  }
  for (const RunGripperEvent& e : t.events)
    out.events.push_back({e.time, e.duration, e.kind, e.gripper, e.handle});
  return out;
}

}  // namespace afford::storage
