/// @file result.hpp
/// What one task leaves behind, and where: a JSON result file per task in the campaign's
/// results folder, `tasks/<first two hash digits>/<hash>.json`, written to a temporary file
/// beside it and renamed (atomic on POSIX file systems, NFS and Lustre included), so a reader
/// sees a whole result or none, and no two nodes ever write the same file. A task that has
/// started leaves `started/<hash>` (host, process, time) until its result is written: a marker
/// without a result is a task that is running or was killed.
///
/// Thread safety: ResultStore is a value holding a folder name; its functions may be called
/// from many processes at once (each task writes only its own files).
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "afford/campaign/task.hpp"
#include "afford/planning/planner.hpp"

namespace afford::campaign {

/// How a task ended. The planner outcomes (Solved … InvalidGoal) are results; Error (the task
/// could not be set up: unreadable problem, unknown plugin or parameter) and Crashed (the worker
/// process died) are failures that a re-run retries.
enum class Outcome { Solved, TimeLimit, IterationLimit, InvalidStart, InvalidGoal, Error, Crashed };
/// "solved", "time_limit", "iteration_limit", "invalid_start", "invalid_goal", "error",
/// "crashed".
const char* toString(Outcome outcome);
/// Inverse of toString; throws std::invalid_argument naming the text.
Outcome outcomeFromString(const std::string& text);
/// Precondition: `status` is not Cancelled (a cancelled task has no result).
Outcome outcomeOf(PlannerStatus status);
/// A planner outcome (solved or not): the task is done and is not run again.
inline bool isFinished(Outcome o) {
  return o != Outcome::Error && o != Outcome::Crashed;
}

/// A sample of the planner's progress during the solve.
struct ProgressSample {
  double time = 0.0;  ///< seconds since the solve started
  std::int64_t iterations = 0;
  std::size_t nodes = 0;
  std::size_t components = 0;
};

struct TaskResult {
  std::string hash;
  std::size_t index = 0;  ///< in the plan the task was run from
  std::string problem;
  std::string configuration;  ///< configurationName()
  std::string planner;
  std::vector<std::string> plannerParameters;
  std::string optimizer;
  std::vector<std::string> optimizerParameters;
  std::uint64_t seed = 0;
  double timeLimit = 0.0;
  Outcome outcome = Outcome::Error;
  std::string message;        ///< why an Error or Crashed task failed; empty otherwise
  double planningTime = 0.0;  ///< seconds the planner ran (the race's elapsed time)
  double totalTime = 0.0;     ///< seconds of planning and optimizing (problem setup excluded)
  /// The winner's statistics; pathLength, optimizedLength and duration of the stored path.
  PlannerStatistics statistics;
  std::vector<ProgressSample> progress;
  std::string host;
  std::string started;  ///< UTC, "YYYY-MM-DD HH:MM:SS"
  std::string version;  ///< "Afford x.y.z"
};

/// The result of `task` before it has run: identity fields filled, outcome Error.
TaskResult resultSkeleton(const Campaign& campaign, const Task& task);

/// The JSON text of a result, and back. fromJson throws std::invalid_argument naming `source`
/// and the missing or malformed field.
std::string toJson(const TaskResult& result);
TaskResult resultFromJson(const std::string& text, const std::string& source);

/// Where a task stands.
enum class TaskState { Pending, Started, Finished, Failed };
const char* toString(TaskState state);

class ResultStore {
 public:
  explicit ResultStore(std::filesystem::path folder) : folder_(std::move(folder)) {}
  const std::filesystem::path& folder() const { return folder_; }

  std::filesystem::path resultPath(const std::string& hash) const;
  std::filesystem::path startedPath(const std::string& hash) const;
  /// The folder for worker logs (`logs/`).
  std::filesystem::path logFolder() const { return folder_ / "logs"; }

  /// Writes `result` atomically (temporary file in the same folder, flushed, renamed) and
  /// removes the started marker. Throws std::runtime_error naming the file when it cannot be
  /// written.
  void write(const TaskResult& result) const;
  /// Marks the task started by this process (host, pid, time); replaces an older marker.
  void markStarted(const std::string& hash) const;
  /// The stored result of `hash`, nullopt when there is none. A file that cannot be parsed
  /// (a disk that filled up, a hand edit) is read as a Failed result carrying the parse error,
  /// so the task is retried.
  std::optional<TaskResult> read(const std::string& hash) const;
  /// The state of `task` from the files alone (cheap: reads the result's outcome only when a
  /// result exists).
  TaskState state(const Task& task) const;

 private:
  std::filesystem::path folder_;
};

/// UTC now as "YYYY-MM-DD HH:MM:SS".
std::string utcNow();
/// This machine's host name.
std::string hostName();
/// "Afford <version of this build>".
std::string affordVersion();

}  // namespace afford::campaign
