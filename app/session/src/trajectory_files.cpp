#include "afford/session/trajectory_files.hpp"

#include <fstream>

#include "afford/planning/problem_builder.hpp"
#include "afford/planning/segment_labels.hpp"
#include "afford/planning/trajectory_export.hpp"
#include "afford/storage/cell_hash.hpp"
#include "afford/storage/replay.hpp"

namespace afford::session {

namespace {

std::ofstream openOutput(const std::filesystem::path& path) {
  std::ofstream out(path, std::ios::binary);
  if (!out)
    throw std::invalid_argument("'" + path.string() +
                                "': cannot open the file for writing (does its folder exist?)");
  return out;
}

void closeOutput(std::ofstream& out, const std::filesystem::path& path) {
  out.close();
  if (!out) throw std::invalid_argument("'" + path.string() + "': writing failed (disk full?)");
}

}  // namespace

std::optional<TrajectoryFormat> trajectoryFormatFromString(const std::string& text) {
  if (text == "json") return TrajectoryFormat::Json;
  if (text == "csv") return TrajectoryFormat::Csv;
  return std::nullopt;
}

std::filesystem::path eventsFileBeside(const std::filesystem::path& csv) {
  const std::string stem =
      csv.extension() == ".csv" ? csv.stem().string() : csv.filename().string();
  return csv.parent_path() / (stem + ".events.csv");
}

WrittenTrajectory writeRunTrajectory(const storage::ProjectDatabase& db,
                                     const storage::RunRecord& run, TrajectoryFormat format,
                                     const std::filesystem::path& output) {
  const CellDescription cell = db.loadCell();
  const TrajectoryExport data = storage::trajectoryExportOf(run, cell.name);
  WrittenTrajectory written;
  written.run = run.id;
  written.file = output;
  written.samples = data.size();
  written.events = data.events.size();
  written.duration = data.duration;
  written.solvedForAnotherCell = !run.cellHash.empty() && run.cellHash != storage::cellHash(cell);
  std::ofstream out = openOutput(output);
  if (format == TrajectoryFormat::Json) {
    writeTrajectoryJson(out, data);
    closeOutput(out, output);
    return written;
  }
  writeTrajectoryCsv(out, data);
  closeOutput(out, output);
  written.eventsFile = eventsFileBeside(output);
  std::ofstream events = openOutput(*written.eventsFile);
  // The graph the run was solved on names each event's step in plain words.
  writeGripperEventsCsv(events, data, eventSteps(*buildSolveProblem(cell, 0, 0)->graph, data));
  closeOutput(events, *written.eventsFile);
  return written;
}

}  // namespace afford::session
