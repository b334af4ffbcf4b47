// ProjectDatabase::check: what `afford check` reports about a project file.
#include <nlohmann/json.hpp>

#include "afford/storage/cell_hash.hpp"
#include "afford/storage/project_database.hpp"
#include "afford/storage/sha256.hpp"
#include "project_database_impl.hpp"
#include "schema.hpp"

namespace afford::storage {

// ---------------------------------------------------------------------------------------------
// Check

std::vector<CheckFinding> ProjectDatabase::check() const {
  Connection& c = impl_->connection;
  const char* context = "checking the project";
  std::vector<CheckFinding> findings;
  {
    Statement s(c, "PRAGMA integrity_check", context);
    while (s.step())
      if (s.text("integrity_check") != "ok")
        findings.push_back({"sqlite", s.text("integrity_check")});
  }
  {
    Statement s(c, "PRAGMA foreign_key_check", context);
    while (s.step())
      findings.push_back(
          {"table " + s.text("table"),
           "row " + s.text("rowid") + " refers to a missing row of " + s.text("parent")});
  }
  ReadTransaction snapshot(c, context);
  {
    Statement s(c, "SELECT hash, size, bytes FROM meshes", context);
    while (s.step()) {
      const std::string hash = s.text("hash"), bytes = s.blob("bytes");
      if (sha256Hex(bytes) != hash)
        findings.push_back({"mesh " + hash, "its bytes do not hash to its key"});
      if (std::int64_t(bytes.size()) != s.integer("size"))
        findings.push_back({"mesh " + hash, "its size is recorded as " +
                                                std::to_string(s.integer("size")) + " but it has " +
                                                std::to_string(bytes.size()) + " bytes"});
    }
  }
  {
    Statement s(c,
                "SELECT p.prefix AS prefix, pm.uri AS uri, pm.hash AS hash FROM part_meshes pm "
                "JOIN parts p ON p.id = pm.part_id WHERE pm.hash NOT IN (SELECT hash FROM meshes)",
                context);
    while (s.step())
      findings.push_back(
          {"part " + s.text("prefix"),
           "mesh '" + s.text("uri") + "' refers to missing bytes " + s.text("hash")});
  }
  auto blobSize = [&](const std::string& table, const std::string& name, const std::string& blob,
                      std::size_t bytes, const std::string& what) {
    Statement s(c, "SELECT " + name + " AS name, length(" + blob + ") AS bytes FROM " + table,
                context);
    while (s.step())
      if (std::size_t(s.integer("bytes")) != bytes)
        findings.push_back(
            {what + " " + s.text("name"), "has a value of " + std::to_string(s.integer("bytes")) +
                                              " bytes, not " + std::to_string(bytes)});
  };
  blobSize("parts", "prefix", "base_pose", 96, "base pose of part");
  blobSize("parts", "prefix", "root_lower", 24, "root lower bound of part");
  blobSize("parts", "prefix", "root_upper", 24, "root upper bound of part");
  blobSize("grippers", "name", "pose", 96, "pose of gripper");
  blobSize("handles", "name", "pose", 96, "pose of handle");
  {
    Statement s(c, "SELECT id, status, ended_at, schema_at_start FROM runs", context);
    Statement trajectory(c, "SELECT 1 FROM run_trajectories WHERE run_id = :id", context);
    while (s.step()) {
      const std::string run = "run " + std::to_string(s.integer("id"));
      const auto status = runStatusFromString(s.text("status"));
      if (!status) {
        findings.push_back({run, "has the unknown status '" + s.text("status") + "'"});
        continue;
      }
      const bool completed = *status != RunStatus::Running && *status != RunStatus::Interrupted;
      const bool ended = !s.isNull("ended_at");
      if (completed && !ended) findings.push_back({run, "is completed but has no end time"});
      if (!completed && ended)
        findings.push_back({run, std::string("is ") + toString(*status) + " but has an end time"});
      trajectory.bind(":id", s.integer("id"));
      const bool hasTrajectory = trajectory.step();
      trajectory.reset();
      if (*status == RunStatus::Solved && !s.isNull("schema_at_start") &&
          s.integer("schema_at_start") >= 3 && !hasTrajectory)
        findings.push_back({run, "is solved but has no trajectory"});
      if (*status != RunStatus::Solved && hasTrajectory)
        findings.push_back({run, std::string("is ") + toString(*status) + " but has a trajectory"});
    }
  }
  {
    Statement s(c,
                "SELECT run_id, sample_count, nq, nv, coordinate_names, velocity_names, "
                "length(times) AS times, length(configurations) AS configurations, "
                "length(velocities) AS velocities, length(parameters) AS parameters, "
                "length(segments) AS segments, length(transitions) AS transitions, "
                "length(stops) AS stops FROM run_trajectories t",
                context);
    while (s.step()) {
      const std::string run = "trajectory of run " + std::to_string(s.integer("run_id"));
      const std::int64_t n = s.integer("sample_count"), nq = s.integer("nq"), nv = s.integer("nv");
      auto expect = [&](std::int64_t actual, std::int64_t wanted, const char* what) {
        if (actual != wanted)
          findings.push_back({run, std::string(what) + " has " + std::to_string(actual) +
                                       " bytes for " + std::to_string(n) + " samples (expected " +
                                       std::to_string(wanted) + ")"});
      };
      expect(s.integer("times"), 8 * n, "times");
      expect(s.integer("configurations"), 8 * n * nq, "configurations");
      expect(s.integer("velocities"), 8 * n * nv, "velocities");
      expect(s.integer("parameters"), 8 * n, "parameters");
      expect(s.integer("segments"), 4 * n, "segments");
      expect(s.integer("transitions"), 4 * n, "transitions");
      if (s.integer("stops") % 4 != 0) findings.push_back({run, "stops are not 32-bit integers"});
      try {
        if (std::int64_t(stringsFromJson(s.text("coordinate_names")).size()) != nq ||
            std::int64_t(stringsFromJson(s.text("velocity_names")).size()) != nv)
          findings.push_back({run, "coordinate names do not match nq / nv"});
      } catch (const std::invalid_argument& e) {
        findings.push_back({run, std::string("coordinate names are not ") + e.what()});
      }
    }
  }
  return findings;
}

}  // namespace afford::storage
