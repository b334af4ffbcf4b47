// ProjectDatabase: runs (begun, completed, listed, loaded) and the programs exported from them.
#include <unistd.h>
#include <cassert>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>

#include "afford/storage/project_database.hpp"
#include "project_database_impl.hpp"
#include "schema.hpp"
#include "table_codecs.hpp"

namespace afford::storage {

namespace {

void checkRunTrajectory(const RunTrajectory& t) {
  const std::size_t n = t.size();
  auto expect = [&](bool ok, const std::string& what) {
    if (!ok) throw std::invalid_argument("run trajectory: " + what);
  };
  expect(t.configurations.size() == n, "configurations and times differ in count");
  expect(t.velocities.size() == n, "velocities and times differ in count");
  expect(t.parameters.size() == n, "parameters and times differ in count");
  expect(t.segments.size() == n, "segments and times differ in count");
  expect(t.transitions.size() == n, "transition labels and times differ in count");
  for (std::size_t k = 0; k < n; ++k) {
    expect(std::size_t(t.configurations[k].size()) == t.coordinateNames.size(),
           "configuration " + std::to_string(k) + " does not have one value per coordinate name");
    expect(std::size_t(t.velocities[k].size()) == t.velocityNames.size(),
           "velocity " + std::to_string(k) + " does not have one value per velocity name");
    expect(t.transitions[k] >= -1 && t.transitions[k] < int(t.transitionNames.size()),
           "sample " + std::to_string(k) + " has transition label " +
               std::to_string(t.transitions[k]) + ", not an index into transitionNames");
  }
  for (int s : t.stops)
    expect(s >= 0 && std::size_t(s) < n, "stop " + std::to_string(s) + " is not a sample");
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Runs

RunId ProjectDatabase::beginRun(const SolveSettings& settings, const std::string& cellHash) {
  validate(settings);
  if (cellHash.size() != 64 || cellHash.find_first_not_of("0123456789abcdef") != std::string::npos)
    throw std::invalid_argument("beginRun: cell hash '" + cellHash +
                                "' is not 64 hexadecimal digits");
  const char* context = "beginning a run";
  WriteTransaction tx(impl_->connection, context);
  Statement s(impl_->connection,
              "INSERT INTO runs (" + kSolveSettingsColumns.names() + ", " +
                  kRunStartColumns.names() +
                  ", status, writer_process_start, schema_at_start) VALUES (" +
                  kSolveSettingsColumns.parameters() + ", " + kRunStartColumns.parameters() +
                  ", 'running', :writer_process_start, :schema_at_start)",
              context);
  RunRecord start;
  start.affordVersion = AFFORD_VERSION_STRING;
  start.startedAt = utcNow();
  start.writerHost = hostName();
  start.writerPid = getpid();
  start.cellHash = cellHash;
  kSolveSettingsColumns.bind(s, settings);
  kRunStartColumns.bind(s, start);
  s.bind(":writer_process_start", processStartTime(start.writerPid));
  s.bind(":schema_at_start", kSchemaVersion);
  s.run();
  const RunId id = s.lastInsertId();
  tx.commit();
  return id;
}

void ProjectDatabase::completeRun(RunId run, const RunResult& result) {
  if (result.status == RunStatus::Running || result.status == RunStatus::Interrupted)
    throw std::invalid_argument(std::string("completeRun: a run cannot be completed as '") +
                                toString(result.status) + "'");
  if (result.status == RunStatus::Solved && !result.trajectory)
    throw std::invalid_argument("completeRun: a solved run needs its trajectory");
  if (result.status != RunStatus::Solved && result.trajectory)
    throw std::invalid_argument(std::string("completeRun: a run ending '") +
                                toString(result.status) + "' has no solution to store");
  if (result.trajectory) checkRunTrajectory(*result.trajectory);
  Connection& c = impl_->connection;
  const std::string context = "completing run " + std::to_string(run);
  WriteTransaction tx(c, context);
  {
    Statement s(c, "SELECT status FROM runs WHERE id = :id", context);
    s.bind(":id", run);
    if (!s.step()) throw StorageError(impl_->path.string(), "has no run " + std::to_string(run));
    if (s.text("status") != "running")
      throw StorageError(impl_->path.string(), "holds run " + std::to_string(run) + " as '" +
                                                   s.text("status") +
                                                   "', not running; it cannot be completed");
  }
  const PlannerStatistics& st = result.statistics;
  {
    Statement s(c,
                "UPDATE runs SET " + kRunOutcomeColumns.assignments() + ", " +
                    kRunStatisticsColumns.assignments() + " WHERE id = :id AND status = 'running'",
                context);
    RunRecord outcome;
    outcome.status = result.status;
    outcome.endedAt = utcNow();
    outcome.message = result.message;
    outcome.winningPlanner = result.winningPlanner;
    outcome.winningSeed = result.winningSeed;
    kRunOutcomeColumns.bind(s, outcome);
    kRunStatisticsColumns.bind(s, st);
    s.bind(":id", run);
    s.run();
  }
  {
    Statement s(c, kRunTransitionColumns.insertInto("run_transitions", {"run_id", "position"}),
                context);
    for (std::size_t k = 0; k < st.transitions.size(); ++k) {
      s.bind(":run_id", run).bind(":position", int(k));
      kRunTransitionColumns.bind(s, st.transitions[k]);
      s.run();
    }
  }
  if (const auto& t = result.trajectory) {
    Statement s(c, kRunTrajectoryColumns.insertInto("run_trajectories", {"run_id"}), context);
    s.bind(":run_id", run);
    kRunTrajectoryColumns.bind(s, *t);
    s.run();
    Statement label(
        c, kRunTrajectoryLabelColumns.insertInto("run_trajectory_labels", {"run_id", "position"}),
        context);
    for (std::size_t k = 0; k < t->transitionNames.size(); ++k) {
      label.bind(":run_id", run).bind(":position", int(k));
      kRunTrajectoryLabelColumns.bind(label, t->transitionNames[k]);
      label.run();
    }
    Statement event(
        c, kRunGripperEventColumns.insertInto("run_gripper_events", {"run_id", "position"}),
        context);
    for (std::size_t k = 0; k < t->events.size(); ++k) {
      event.bind(":run_id", run).bind(":position", int(k));
      kRunGripperEventColumns.bind(event, t->events[k]);
      event.run();
    }
  }
  tx.commit();
}

std::int64_t ProjectDatabase::recordExport(const ExportRecord& r) {
  if (r.postProcessor.empty() || r.robot.empty() || r.files.empty())
    throw std::invalid_argument("recordExport: a post-processor, a robot and files are needed");
  if (r.outputHash.size() != 64 ||
      r.outputHash.find_first_not_of("0123456789abcdef") != std::string::npos)
    throw std::invalid_argument("recordExport: output hash '" + r.outputHash +
                                "' is not 64 lower-case hexadecimal digits");
  const char* context = "recording an export";
  WriteTransaction tx(impl_->connection, context);
  {
    Statement run(impl_->connection, "SELECT 1 FROM runs WHERE id = :id", context);
    run.bind(":id", r.run);
    if (!run.step())
      throw StorageError(impl_->path.string(), "has no run " + std::to_string(r.run));
  }
  Statement s(impl_->connection, kExportColumns.insertInto("exports"), context);
  ExportRecord recorded = r;
  recorded.affordVersion = AFFORD_VERSION_STRING;
  recorded.exportedAt = utcNow();
  kExportColumns.bind(s, recorded);
  s.run();
  const std::int64_t id = s.lastInsertId();
  tx.commit();
  return id;
}

std::vector<ExportRecord> ProjectDatabase::listExports() const {
  Statement s(impl_->connection, kExportColumns.selectFrom("exports", "ORDER BY id", {"id"}),
              "listing the exports");
  std::vector<ExportRecord> out;
  while (s.step()) {
    ExportRecord r;
    r.id = s.integer("id");
    try {
      kExportColumns.read(s, r);
    } catch (const std::invalid_argument& e) {
      throw impl_->damaged("export " + std::to_string(r.id) + " holds " + e.what());
    }
    out.push_back(std::move(r));
  }
  return out;
}

namespace {

/// The columns of `runs` a RunRecord holds (all but its trajectory and transitions), after
/// `extra`.
std::string runColumns(std::initializer_list<std::string_view> extra = {}) {
  std::string out;
  for (std::string_view e : extra) out += std::string(e) + ", ";
  return out + kSolveSettingsColumns.names() + ", " + kRunStartColumns.names() + ", " +
         kRunOutcomeColumns.names() + ", " + kRunStatisticsColumns.names();
}

void readRun(const Statement& s, RunRecord& r) {
  kSolveSettingsColumns.read(s, r.settings);
  kRunStartColumns.read(s, r);
  kRunOutcomeColumns.read(s, r);
  kRunStatisticsColumns.read(s, r.statistics);
}

}  // namespace

std::vector<RunSummary> ProjectDatabase::listRuns() const {
  Statement s(impl_->connection,
              "SELECT " +
                  runColumns({"id",
                              "EXISTS (SELECT 1 FROM run_trajectories t WHERE t.run_id = "
                              "runs.id) AS has_trajectory"}) +
                  " FROM runs ORDER BY id",
              "listing the runs");
  std::vector<RunSummary> out;
  while (s.step()) {
    RunRecord record;
    record.id = s.integer("id");
    try {
      readRun(s, record);
    } catch (const std::invalid_argument& e) {
      throw impl_->damaged("run " + std::to_string(record.id) + " has " + e.what());
    }
    RunSummary& r = out.emplace_back();
    r.id = record.id;
    r.status = record.status;
    r.planner = record.settings.planner;
    r.optimizer = record.settings.optimizer;
    r.seed = record.settings.seed;
    r.startedAt = record.startedAt;
    r.endedAt = record.endedAt;
    // NULL until the run is completed.
    if (!s.isNull("path_length")) r.pathLength = record.statistics.pathLength;
    if (!s.isNull("optimized_length")) r.optimizedLength = record.statistics.optimizedLength;
    if (!s.isNull("duration")) r.duration = record.statistics.duration;
    r.hasTrajectory = s.integer("has_trajectory") != 0;
    r.cellHash = record.cellHash;
    r.winningPlanner = record.winningPlanner;
    r.winningSeed = record.winningSeed;
  }
  return out;
}

RunRecord ProjectDatabase::loadRun(RunId run) const {
  Connection& c = impl_->connection;
  const std::string context = "loading run " + std::to_string(run);
  ReadTransaction snapshot(c, context);
  RunRecord r;
  r.id = run;
  try {
    {
      Statement s(c, "SELECT " + runColumns() + " FROM runs WHERE id = :id", context);
      s.bind(":id", run);
      if (!s.step()) throw StorageError(impl_->path.string(), "has no run " + std::to_string(run));
      readRun(s, r);
    }
    const char* byRun = "WHERE run_id = :run_id ORDER BY position";
    {
      Statement s(c, kRunTransitionColumns.selectFrom("run_transitions", byRun), context);
      s.bind(":run_id", run);
      while (s.step()) r.statistics.transitions.push_back(kRunTransitionColumns.read(s));
    }
    Statement s(c, kRunTrajectoryColumns.selectFrom("run_trajectories", "WHERE run_id = :run_id"),
                context);
    s.bind(":run_id", run);
    if (s.step()) {
      RunTrajectory t = kRunTrajectoryColumns.read(s);
      Statement labels(c, kRunTrajectoryLabelColumns.selectFrom("run_trajectory_labels", byRun),
                       context);
      labels.bind(":run_id", run);
      while (labels.step()) t.transitionNames.push_back(kRunTrajectoryLabelColumns.read(labels));
      Statement events(c, kRunGripperEventColumns.selectFrom("run_gripper_events", byRun), context);
      events.bind(":run_id", run);
      while (events.step()) t.events.push_back(kRunGripperEventColumns.read(events));
      checkRunTrajectory(t);
      r.trajectory = std::move(t);
    }
  } catch (const std::invalid_argument& e) {
    throw impl_->damaged("run " + std::to_string(run) + ": " + e.what());
  }
  return r;
}

}  // namespace afford::storage
