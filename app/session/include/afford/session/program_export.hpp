/// @file program_export.hpp
/// Writing a stored run as a robot's controller program (post_processor.hpp), shared by the
/// command line (`afford export --format urscript|rapid|krl|joint-trajectory`) and the studio
/// (File → Export program): pick the run, take one robot's part of its trajectory, run the
/// post-processor, write the files atomically and record them in the project (schema 7).
///
/// Thread safety: reentrant; the database connection is the caller's, used by one thread.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "afford/planning/plugin.hpp"
#include "afford/planning/robot_trajectory.hpp"
#include "afford/storage/project_database.hpp"

namespace afford::session {

struct ProgramExportRequest {
  std::optional<storage::RunId> run;  ///< default: the latest solved run
  std::string postProcessor;
  std::string robot;
  std::vector<std::string> parameters;    ///< "KEY=VALUE", applied in order
  std::filesystem::path outputDirectory;  ///< created when missing
};

struct ProgramExportResult {
  storage::RunId run = 0;
  std::int64_t exportId = 0;
  std::vector<std::filesystem::path> files;  ///< as written, in the post-processor's order
  std::string outputHash;
  std::vector<ProgramFile> program;
};

/// The RobotTrajectory of `robot` in a stored run solved on `model` (the project's cell).
/// Throws std::invalid_argument when the run has no trajectory, its coordinates are not the
/// model's (the cell was edited since) or the robot is unknown (listing the robots). `timing`:
/// the options the run was timed with (timeParametrizationOptions of the project's task), whose
/// scaled limits the program states.
RobotTrajectory robotTrajectoryOfRun(const Model& model, const storage::RunRecord& run,
                                     const std::string& robot, const std::string& project,
                                     const std::string& cell,
                                     const TimeParametrizationOptions& timing = {});

/// SHA-256 (hex) of a program: for each file in order, its name, a NUL, its length in
/// decimal, a NUL, its bytes.
std::string programHash(const std::vector<ProgramFile>& files);

/// Exports a program. Everything is checked before anything is written: an unknown
/// post-processor or robot, a run that is not solved, a parameter that is unknown or out of
/// range, a trajectory the post-processor refuses (joint count, limits) all throw
/// std::invalid_argument (naming the value) with no file written and nothing recorded. The
/// files are written to temporary names in the folder, then renamed; the export is recorded
/// after the renames (when recording fails, the files are removed again). Throws
/// std::invalid_argument when the folder cannot be created or written, storage::StorageError
/// for a read-only or locked project.
ProgramExportResult exportProgram(storage::ProjectDatabase& db, const PluginRegistry& registry,
                                  const ProgramExportRequest& request);

}  // namespace afford::session
