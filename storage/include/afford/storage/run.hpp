/// @file run.hpp
/// What the project database records of a solve: its status, the statistics the planner
/// measured, and the solution as a time-parametrized trajectory that names everything it
/// refers to (configuration coordinates, transitions, grippers, handles), so that it can be
/// exported or replayed from the file alone, without rebuilding the model or the graph.
///
/// Thread safety: plain values; recordTrajectory is reentrant.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "afford/model/model.hpp"
#include "afford/planning/planner.hpp"
#include "afford/planning/solve_settings.hpp"
#include "afford/planning/time_parametrization.hpp"

namespace afford {
class Graph;
}

namespace afford::storage {

/// Row id of a run in its project file; ids grow with the order runs were begun.
using RunId = std::int64_t;

/// A run's state as stored (the `runs.status` column spells them as in toString).
enum class RunStatus {
  Running,         ///< "running": begun, not completed (its writer may still be at it)
  Solved,          ///< "solved"
  Timeout,         ///< "timeout": PlannerStatus::TimeLimit
  IterationLimit,  ///< "iteration-limit"
  Cancelled,       ///< "cancelled"
  InvalidStart,    ///< "invalid-start"
  InvalidGoal,     ///< "invalid-goal"
  Failed,          ///< "failed": the solve threw (RunResult::message says why)
  Interrupted,     ///< "interrupted": its writer died before completing it
};
const char* toString(RunStatus status);
/// Inverse of toString; nullopt for any other text.
std::optional<RunStatus> runStatusFromString(const std::string& text);
/// The run status a planner outcome is stored as.
RunStatus runStatusOf(PlannerStatus status);

struct RunGripperEvent {
  double time = 0.0;  ///< start of the dwell, seconds
  double duration = 0.0;
  std::string gripper;  ///< prefixed gripper name
  std::string handle;   ///< prefixed handle name
  GripperEvent::Kind kind = GripperEvent::Kind::Close;
  bool operator==(const RunGripperEvent&) const = default;
};

/// A Trajectory with names instead of model and graph indices. Invariants (checked by
/// completeRun): every per-sample array has times.size() entries, each configuration
/// coordinateNames.size() values, each velocity velocityNames.size() values, transitions are
/// -1 (unlabelled) or indices into transitionNames, stops are sample indices.
struct RunTrajectory {
  /// One per configuration coordinate, as configurationCoordinateNames (trajectory_export.hpp)
  /// names them ("box/root_joint.qx", "base/root.cos").
  std::vector<std::string> coordinateNames;
  /// One per velocity coordinate, as velocityCoordinateNames ("box/root_joint.wx").
  std::vector<std::string> velocityNames;
  std::vector<double> times;
  std::vector<Vector> configurations;
  std::vector<Vector> velocities;
  std::vector<double> parameters;  ///< path parameter of each sample
  std::vector<int> segments;       ///< segment of the flattened path of each sample
  /// Names of the constraint-graph transitions the samples follow, each once.
  std::vector<std::string> transitionNames;
  std::vector<int> transitions;  ///< per sample: index into transitionNames, or -1
  std::vector<int> stops;        ///< sample indices where the motion stops
  std::vector<RunGripperEvent> events;
  double duration = 0.0;
  double slowdown = 1.0;
  std::size_t size() const { return times.size(); }
};

/// Converts a core Trajectory: coordinate names from `model`, transition names from `graph`
/// (labels become "transition <k>" without a graph), gripper and handle names from `model`.
/// Throws std::invalid_argument when a sample's size is not nq/nv or an index is out of range.
RunTrajectory recordTrajectory(const Trajectory& trajectory, const Model& model,
                               const Graph* graph);

/// How a run ended, given to ProjectDatabase::completeRun.
struct RunResult {
  RunStatus status = RunStatus::Solved;  ///< not Running nor Interrupted
  std::string message;                   ///< why, for Failed; free text otherwise
  PlannerStatistics statistics;          ///< with per-transition counts
  /// Required for Solved (the solution as it would be replayed); allowed for no other status.
  std::optional<RunTrajectory> trajectory;
  /// Solved runs: the planner plugin and seed that found the solution (of a race or a
  /// portfolio, the winner's); empty / absent when unknown.
  std::string winningPlanner;
  std::optional<std::uint64_t> winningSeed;
};

/// A run as listed (no per-transition counts, no trajectory).
struct RunSummary {
  RunId id = 0;
  RunStatus status = RunStatus::Running;
  std::string planner;
  std::string optimizer;
  std::uint64_t seed = 0;
  std::string startedAt;               ///< UTC ISO-8601, "2024-05-01T12:00:00.123Z"
  std::optional<std::string> endedAt;  ///< absent while running and for interrupted runs
  std::optional<double> pathLength;    ///< absent until completed
  std::optional<double> optimizedLength;
  std::optional<double> duration;
  bool hasTrajectory = false;
  /// cellHash of the cell the run solved (schema 6); empty for runs begun before.
  std::string cellHash;
  /// The planner and seed that found the solution (RunRecord::winningPlanner).
  std::string winningPlanner;
  std::optional<std::uint64_t> winningSeed;
};

/// A run as stored, all of it.
struct RunRecord {
  RunId id = 0;
  RunStatus status = RunStatus::Running;
  SolveSettings settings;
  std::string affordVersion;  ///< AFFORD_VERSION_STRING of the writer
  std::string startedAt;
  std::optional<std::string> endedAt;
  std::string message;
  /// Who began it; empty/0 for runs begun before schema 2.
  std::string writerHost;
  std::int64_t writerPid = 0;
  /// cellHash of the cell the run solved (schema 6); empty for runs begun before.
  std::string cellHash;
  /// Statistics as completed; all zero while running and for interrupted runs.
  PlannerStatistics statistics;
  std::optional<RunTrajectory> trajectory;
  /// The planner and seed that found the solution (schema 8): solving with them on one thread
  /// replays the run. Empty / absent for unsolved runs and runs completed before.
  std::string winningPlanner;
  std::optional<std::uint64_t> winningSeed;
};

}  // namespace afford::storage
