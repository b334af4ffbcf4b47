// ProjectDatabase: runs (begun, completed, listed, loaded) and the programs exported from them.
#include <unistd.h>
#include <cassert>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>

#include "afford/storage/project_database.hpp"
#include "project_database_impl.hpp"
#include "schema.hpp"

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
              "INSERT INTO runs (planner, planner_parameters, optimizer, optimizer_parameters, "
              "seed, time_limit, max_iterations, threads, afford_version, started_at, status, "
              "writer_host, writer_pid, writer_process_start, schema_at_start, cell_hash) "
              "VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, 'running', ?, ?, ?, ?, ?)",
              context);
  const std::int64_t pid = getpid();
  s.bindAll(settings.planner, jsonStrings(settings.plannerParameters), settings.optimizer,
            jsonStrings(settings.optimizerParameters), std::int64_t(settings.seed),
            settings.timeLimit, settings.maxIterations, settings.threads, AFFORD_VERSION_STRING,
            utcNow(), hostName(), pid, processStartTime(pid), kSchemaVersion, cellHash);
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
    Statement s(c, "SELECT status FROM runs WHERE id = ?", context);
    s.bind(1, run);
    if (!s.step()) throw StorageError(impl_->path.string(), "has no run " + std::to_string(run));
    if (s.text(0) != "running")
      throw StorageError(impl_->path.string(), "holds run " + std::to_string(run) + " as '" +
                                                   s.text(0) +
                                                   "', not running; it cannot be completed");
  }
  const PlannerStatistics& st = result.statistics;
  {
    Statement s(c,
                "UPDATE runs SET status = ?, ended_at = ?, message = ?, time = ?, iterations = ?, "
                "nodes = ?, connected_components = ?, states_reached = ?, leaves = ?, "
                "e_distribution = ?, e_foliation = ?, path_length = ?, optimized_length = ?, "
                "duration = ?, winning_planner = ?, winning_seed = ? "
                "WHERE id = ? AND status = 'running'",
                context);
    const std::optional<std::string> winner =
        result.winningPlanner.empty() ? std::nullopt : std::optional(result.winningPlanner);
    std::optional<std::int64_t> winningSeed;
    if (result.winningSeed) winningSeed = std::int64_t(*result.winningSeed);
    s.bindAll(toString(result.status), utcNow(), result.message, st.time, st.iterations,
              std::int64_t(st.nodes), std::int64_t(st.connectedComponents),
              std::int64_t(st.statesReached), std::int64_t(st.leaves), st.eDistribution,
              st.eFoliation, st.pathLength, st.optimizedLength, st.duration, winner, winningSeed,
              run);
    s.run();
  }
  {
    Statement s(c,
                "INSERT INTO run_transitions (run_id, position, name, tries, projection_failures, "
                "continuity_failures, collision_failures, successes) "
                "VALUES (?, ?, ?, ?, ?, ?, ?, ?)",
                context);
    for (std::size_t k = 0; k < st.transitions.size(); ++k) {
      const TransitionStatistics& t = st.transitions[k];
      s.bindAll(run, int(k), t.name, t.tries, t.projectionFailures, t.continuityFailures,
                t.collisionFailures, t.successes);
      s.run();
    }
  }
  if (const auto& t = result.trajectory) {
    Statement s(c,
                "INSERT INTO run_trajectories (run_id, sample_count, nq, nv, coordinate_names, "
                "velocity_names, times, configurations, velocities, parameters, segments, "
                "transitions, stops, duration, slowdown) "
                "VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)",
                context);
    const std::string times = detail::encodeDoubles(t->times);
    const std::string configurations = encodeSamples(t->configurations);
    const std::string velocities = encodeSamples(t->velocities);
    const std::string parameters = detail::encodeDoubles(t->parameters);
    const std::string segments = detail::encodeInt32s(t->segments);
    const std::string transitions = detail::encodeInt32s(t->transitions);
    const std::string stops = detail::encodeInt32s(t->stops);
    s.bindAll(run, std::int64_t(t->size()), std::int64_t(t->coordinateNames.size()),
              std::int64_t(t->velocityNames.size()), jsonStrings(t->coordinateNames),
              jsonStrings(t->velocityNames), BlobView{times}, BlobView{configurations},
              BlobView{velocities}, BlobView{parameters}, BlobView{segments}, BlobView{transitions},
              BlobView{stops}, t->duration, t->slowdown);
    s.run();
    Statement label(
        c, "INSERT INTO run_trajectory_labels (run_id, position, name) VALUES (?, ?, ?)", context);
    for (std::size_t k = 0; k < t->transitionNames.size(); ++k) {
      label.bindAll(run, int(k), t->transitionNames[k]);
      label.run();
    }
    Statement event(c,
                    "INSERT INTO run_gripper_events (run_id, position, time, duration, gripper, "
                    "handle, kind) VALUES (?, ?, ?, ?, ?, ?, ?)",
                    context);
    for (std::size_t k = 0; k < t->events.size(); ++k) {
      const RunGripperEvent& e = t->events[k];
      event.bindAll(run, int(k), e.time, e.duration, e.gripper, e.handle, toString(e.kind));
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
    Statement run(impl_->connection, "SELECT 1 FROM runs WHERE id = ?", context);
    run.bind(1, r.run);
    if (!run.step())
      throw StorageError(impl_->path.string(), "has no run " + std::to_string(r.run));
  }
  Statement s(impl_->connection,
              "INSERT INTO exports (run_id, post_processor, robot, parameters, files, "
              "output_hash, afford_version, exported_at) VALUES (?, ?, ?, ?, ?, ?, ?, ?)",
              context);
  s.bindAll(r.run, r.postProcessor, r.robot, jsonStrings(r.parameters), jsonStrings(r.files),
            r.outputHash, AFFORD_VERSION_STRING, utcNow());
  s.run();
  const std::int64_t id = s.lastInsertId();
  tx.commit();
  return id;
}

std::vector<ExportRecord> ProjectDatabase::listExports() const {
  Statement s(impl_->connection,
              "SELECT id, run_id, post_processor, robot, parameters, files, output_hash, "
              "afford_version, exported_at FROM exports ORDER BY id",
              "listing the exports");
  std::vector<ExportRecord> out;
  while (s.step()) {
    ExportRecord r;
    r.id = s.integer(0);
    r.run = s.integer(1);
    r.postProcessor = s.text(2);
    r.robot = s.text(3);
    try {
      r.parameters = stringsFromJson(s.text(4));
      r.files = stringsFromJson(s.text(5));
    } catch (const std::invalid_argument& e) {
      throw impl_->damaged("export " + std::to_string(r.id) + " holds " + e.what());
    }
    r.outputHash = s.text(6);
    r.affordVersion = s.text(7);
    r.exportedAt = s.text(8);
    out.push_back(std::move(r));
  }
  return out;
}

std::vector<RunSummary> ProjectDatabase::listRuns() const {
  Statement s(impl_->connection,
              "SELECT id, status, planner, optimizer, seed, started_at, ended_at, path_length, "
              "optimized_length, duration, "
              "EXISTS (SELECT 1 FROM run_trajectories t WHERE t.run_id = runs.id), cell_hash, "
              "winning_planner, winning_seed FROM runs ORDER BY id",
              "listing the runs");
  std::vector<RunSummary> out;
  while (s.step()) {
    RunSummary r;
    r.id = s.integer(0);
    const auto status = runStatusFromString(s.text(1));
    if (!status)
      throw impl_->damaged("run " + std::to_string(r.id) + " has status '" + s.text(1) + "'");
    r.status = *status;
    r.planner = s.text(2);
    r.optimizer = s.text(3);
    r.seed = std::uint64_t(s.integer(4));
    r.startedAt = s.text(5);
    if (!s.isNull(6)) r.endedAt = s.text(6);
    if (!s.isNull(7)) r.pathLength = s.real(7);
    if (!s.isNull(8)) r.optimizedLength = s.real(8);
    if (!s.isNull(9)) r.duration = s.real(9);
    r.hasTrajectory = s.integer(10) != 0;
    r.cellHash = s.text(11);
    if (!s.isNull(12)) r.winningPlanner = s.text(12);
    if (!s.isNull(13)) r.winningSeed = std::uint64_t(s.integer(13));
    out.push_back(std::move(r));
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
      Statement s(c,
                  "SELECT status, planner, planner_parameters, optimizer, optimizer_parameters, "
                  "seed, time_limit, max_iterations, threads, afford_version, started_at, "
                  "ended_at, message, writer_host, writer_pid, time, iterations, nodes, "
                  "connected_components, states_reached, leaves, e_distribution, e_foliation, "
                  "path_length, optimized_length, duration, cell_hash, winning_planner, "
                  "winning_seed FROM runs WHERE id = ?",
                  context);
      s.bind(1, run);
      if (!s.step()) throw StorageError(impl_->path.string(), "has no run " + std::to_string(run));
      const auto status = runStatusFromString(s.text(0));
      if (!status) throw std::invalid_argument("status '" + s.text(0) + "'");
      r.status = *status;
      r.settings.planner = s.text(1);
      r.settings.plannerParameters = stringsFromJson(s.text(2));
      r.settings.optimizer = s.text(3);
      r.settings.optimizerParameters = stringsFromJson(s.text(4));
      r.settings.seed = std::uint64_t(s.integer(5));
      r.settings.timeLimit = s.real(6);
      r.settings.maxIterations = s.integer(7);
      r.settings.threads = int(s.integer(8));
      r.affordVersion = s.text(9);
      r.startedAt = s.text(10);
      if (!s.isNull(11)) r.endedAt = s.text(11);
      r.message = s.text(12);
      r.writerHost = s.text(13);
      r.writerPid = s.integer(14);
      PlannerStatistics& st = r.statistics;
      st.time = s.real(15);
      st.iterations = s.integer(16);
      st.nodes = std::size_t(s.integer(17));
      st.connectedComponents = std::size_t(s.integer(18));
      st.statesReached = std::size_t(s.integer(19));
      st.leaves = std::size_t(s.integer(20));
      st.eDistribution = s.real(21);
      st.eFoliation = s.real(22);
      st.pathLength = s.real(23);
      st.optimizedLength = s.real(24);
      st.duration = s.real(25);
      r.cellHash = s.text(26);
      if (!s.isNull(27)) r.winningPlanner = s.text(27);
      if (!s.isNull(28)) r.winningSeed = std::uint64_t(s.integer(28));
    }
    {
      Statement s(c,
                  "SELECT name, tries, projection_failures, continuity_failures, "
                  "collision_failures, successes FROM run_transitions WHERE run_id = ? "
                  "ORDER BY position",
                  context);
      s.bind(1, run);
      while (s.step())
        r.statistics.transitions.push_back(
            {s.text(0), s.integer(1), s.integer(2), s.integer(3), s.integer(4), s.integer(5)});
    }
    Statement s(c,
                "SELECT sample_count, nq, nv, coordinate_names, velocity_names, times, "
                "configurations, velocities, parameters, segments, transitions, stops, duration, "
                "slowdown FROM run_trajectories WHERE run_id = ?",
                context);
    s.bind(1, run);
    if (s.step()) {
      RunTrajectory t;
      const auto n = std::size_t(s.integer(0));
      t.coordinateNames = stringsFromJson(s.text(3));
      t.velocityNames = stringsFromJson(s.text(4));
      if (t.coordinateNames.size() != std::size_t(s.integer(1)) ||
          t.velocityNames.size() != std::size_t(s.integer(2)))
        throw std::invalid_argument("trajectory coordinate names do not match nq / nv");
      t.times = detail::decodeDoubles(s.blob(5));
      t.configurations = decodeSamples(s.blob(6), n, t.coordinateNames.size(), "configurations");
      t.velocities = decodeSamples(s.blob(7), n, t.velocityNames.size(), "velocities");
      t.parameters = detail::decodeDoubles(s.blob(8));
      t.segments = detail::decodeInt32s(s.blob(9));
      t.transitions = detail::decodeInt32s(s.blob(10));
      t.stops = detail::decodeInt32s(s.blob(11));
      t.duration = s.real(12);
      t.slowdown = s.real(13);
      Statement labels(
          c, "SELECT name FROM run_trajectory_labels WHERE run_id = ? ORDER BY position", context);
      labels.bind(1, run);
      while (labels.step()) t.transitionNames.push_back(labels.text(0));
      Statement events(c,
                       "SELECT time, duration, gripper, handle, kind FROM run_gripper_events "
                       "WHERE run_id = ? ORDER BY position",
                       context);
      events.bind(1, run);
      while (events.step())
        t.events.push_back(
            {events.real(0), events.real(1), events.text(2), events.text(3),
             events.text(4) == "open" ? GripperEvent::Kind::Open : GripperEvent::Kind::Close});
      checkRunTrajectory(t);
      r.trajectory = std::move(t);
    }
  } catch (const std::invalid_argument& e) {
    throw impl_->damaged("run " + std::to_string(run) + ": " + e.what());
  }
  return r;
}

}  // namespace afford::storage
