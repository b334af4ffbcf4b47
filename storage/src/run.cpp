#include "afford/storage/run.hpp"

#include "afford/planning/trajectory_export.hpp"

#include <map>
#include <stdexcept>

#include "afford/graph/graph.hpp"

namespace afford::storage {

namespace {

constexpr RunStatus kAllStatuses[] = {
    RunStatus::Running,        RunStatus::Solved,    RunStatus::Timeout,
    RunStatus::IterationLimit, RunStatus::Cancelled, RunStatus::InvalidStart,
    RunStatus::InvalidGoal,    RunStatus::Failed,    RunStatus::Interrupted};

/// "name" for one-coordinate joints, "name role" otherwise.
}  // namespace

const char* toString(RunStatus status) {
  switch (status) {
    case RunStatus::Running:
      return "running";
    case RunStatus::Solved:
      return "solved";
    case RunStatus::Timeout:
      return "timeout";
    case RunStatus::IterationLimit:
      return "iteration-limit";
    case RunStatus::Cancelled:
      return "cancelled";
    case RunStatus::InvalidStart:
      return "invalid-start";
    case RunStatus::InvalidGoal:
      return "invalid-goal";
    case RunStatus::Failed:
      return "failed";
    case RunStatus::Interrupted:
      return "interrupted";
  }
  return "?";
}

std::optional<RunStatus> runStatusFromString(const std::string& text) {
  for (RunStatus s : kAllStatuses)
    if (text == toString(s)) return s;
  return std::nullopt;
}

RunStatus runStatusOf(PlannerStatus status) {
  switch (status) {
    case PlannerStatus::Solved:
      return RunStatus::Solved;
    case PlannerStatus::TimeLimit:
      return RunStatus::Timeout;
    case PlannerStatus::IterationLimit:
      return RunStatus::IterationLimit;
    case PlannerStatus::Cancelled:
      return RunStatus::Cancelled;
    case PlannerStatus::InvalidStart:
      return RunStatus::InvalidStart;
    case PlannerStatus::InvalidGoal:
      return RunStatus::InvalidGoal;
  }
  return RunStatus::Failed;
}

RunTrajectory recordTrajectory(const Trajectory& trajectory, const Model& model,
                               const Graph* graph) {
  RunTrajectory out;
  out.coordinateNames = configurationCoordinateNames(model);
  out.velocityNames = velocityCoordinateNames(model);
  const std::size_t n = trajectory.size();
  auto expectSize = [&](std::size_t size, const char* what) {
    if (size != n)
      throw std::invalid_argument(std::string("trajectory: ") + what + " has " +
                                  std::to_string(size) + " entries for " + std::to_string(n) +
                                  " samples");
  };
  expectSize(trajectory.configurations.size(), "configurations");
  expectSize(trajectory.velocities.size(), "velocities");
  expectSize(trajectory.parameters.size(), "parameters");
  expectSize(trajectory.segments.size(), "segments");
  expectSize(trajectory.transitions.size(), "transitions");
  for (std::size_t k = 0; k < n; ++k) {
    if (trajectory.configurations[k].size() != model.nq ||
        trajectory.velocities[k].size() != model.nv)
      throw std::invalid_argument("trajectory: sample " + std::to_string(k) +
                                  " does not match the model (nq " + std::to_string(model.nq) +
                                  ", nv " + std::to_string(model.nv) + ")");
  }
  out.times = trajectory.times;
  out.configurations = trajectory.configurations;
  out.velocities = trajectory.velocities;
  out.parameters = trajectory.parameters;
  out.segments = trajectory.segments;
  std::map<int, int> labelIndex;  // graph transition -> index into transitionNames
  for (int t : trajectory.transitions) {
    if (t < 0) {
      out.transitions.push_back(-1);
      continue;
    }
    auto [it, added] = labelIndex.emplace(t, int(out.transitionNames.size()));
    if (added) {
      if (graph && t >= int(graph->transitions().size()))
        throw std::invalid_argument("trajectory: transition " + std::to_string(t) +
                                    " is not in the graph");
      out.transitionNames.push_back(graph ? graph->transitions()[t].name
                                          : "transition " + std::to_string(t));
    }
    out.transitions.push_back(it->second);
  }
  for (std::size_t s : trajectory.stops) {
    if (s >= n)
      throw std::invalid_argument("trajectory: stop " + std::to_string(s) + " past the end");
    out.stops.push_back(int(s));
  }
  for (const GripperEvent& e : trajectory.events) {
    if (e.gripper < 0 || e.gripper >= int(model.grippers.size()) || e.handle < 0 ||
        e.handle >= int(model.handles.size()))
      throw std::invalid_argument("trajectory: gripper event at " + std::to_string(e.time) +
                                  " s names gripper " + std::to_string(e.gripper) + " / handle " +
                                  std::to_string(e.handle) + ", not in the model");
    out.events.push_back(
        {e.time, e.duration, model.grippers[e.gripper].name, model.handles[e.handle].name, e.kind});
  }
  out.duration = trajectory.duration;
  out.slowdown = trajectory.slowdown;
  return out;
}

}  // namespace afford::storage
