/// @file replay.hpp
/// Reading stored runs back for replay and export, shared by the command line (`afford
/// render`, `afford export`) and the studio (Runs and Timeline panels): which run to use, the
/// transition at a time of its trajectory, and its export form. The configuration at a time is
/// core's (planning/trajectory_sampling.hpp: configurationAt of the run's times and
/// configurations).
///
/// Thread safety: pure functions of their arguments (pickRun reads through the caller's
/// connection, which the caller owns for the duration).
#pragma once

#include <optional>
#include <string>

#include "afford/model/model.hpp"
#include "afford/planning/trajectory_export.hpp"
#include "afford/storage/project_database.hpp"
#include "afford/storage/run.hpp"

namespace afford::storage {

/// The run `id`, or when absent the latest run that has a trajectory. Throws
/// std::invalid_argument naming the file when there is none, or the id when it has no
/// trajectory and `needTrajectory`; StorageError when there is no run `id`.
RunRecord pickRun(const ProjectDatabase& db, std::optional<RunId> id, bool needTrajectory);

/// Throws std::invalid_argument when the run's coordinates are not those of `model` (the cell
/// was edited after the run).
void expectSameCoordinates(const Model& model, const RunTrajectory& trajectory);

/// The transition name of the sample at or before `time` ("" when unlabelled). Throws
/// std::invalid_argument for a non-finite time or a trajectory without samples.
std::string transitionAt(const RunTrajectory& trajectory, double time);

/// The export form (docs/trajectory-format.md) of a run with a trajectory, with the run's
/// planner, optimizer, seed and writer version as metadata. Throws std::invalid_argument when
/// the run has no trajectory.
TrajectoryExport trajectoryExportOf(const RunRecord& run, const std::string& cellName);

}  // namespace afford::storage
