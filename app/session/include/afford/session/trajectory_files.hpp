/// @file trajectory_files.hpp
/// Writing a stored run's trajectory as files (docs/trajectory-format.md), the one way both
/// `afford export --format json|csv` and the studio's File → Export → Trajectory do it: the
/// JSON document, or the samples as CSV with the gripper events beside them in a second CSV
/// whose last column names each event's step in plain words (from the constraint graph of the
/// project's stored cell: segment_labels.hpp eventSteps).
///
/// Thread safety: reentrant; the database connection is the caller's, used by one thread.
#pragma once

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>

#include "afford/storage/project_database.hpp"
#include "afford/storage/run.hpp"

namespace afford::session {

enum class TrajectoryFormat { Json, Csv };
/// "json" or "csv"; nullopt for any other text.
std::optional<TrajectoryFormat> trajectoryFormatFromString(const std::string& text);

/// What writeRunTrajectory wrote.
struct WrittenTrajectory {
  storage::RunId run = 0;
  std::filesystem::path file;                       ///< the JSON document or the samples' CSV
  std::optional<std::filesystem::path> eventsFile;  ///< CSV: the gripper events beside it
  std::size_t samples = 0;
  std::size_t events = 0;
  double duration = 0.0;  ///< seconds
  /// The run was begun for another cell than the project's stored one (the cell was edited
  /// after the solve began): its trajectory may not fit the cell. Callers warn.
  bool solvedForAnotherCell = false;
};

/// The events file beside a CSV trajectory: OUT.csv → OUT.events.csv, any other name
/// OUT → OUT.events.csv.
std::filesystem::path eventsFileBeside(const std::filesystem::path& csv);

/// Writes `run` (read from `db`, e.g. by storage::pickRun) to `output` in `format`, with the
/// stored cell's name as metadata. CSV also writes eventsFileBeside(output). Throws
/// std::invalid_argument when the run has no trajectory or a file cannot be opened or written
/// (naming it), storage::StorageError when the cell cannot be read, and what building the
/// cell's constraint graph throws (CSV only).
WrittenTrajectory writeRunTrajectory(const storage::ProjectDatabase& db,
                                     const storage::RunRecord& run, TrajectoryFormat format,
                                     const std::filesystem::path& output);

}  // namespace afford::session
