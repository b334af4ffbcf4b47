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
      if (s.text(0) != "ok") findings.push_back({"sqlite", s.text(0)});
  }
  {
    Statement s(c, "PRAGMA foreign_key_check", context);
    while (s.step())
      findings.push_back(
          {"table " + s.text(0), "row " + s.text(1) + " refers to a missing row of " + s.text(2)});
  }
  ReadTransaction snapshot(c, context);
  {
    Statement s(c, "SELECT hash, size, bytes FROM meshes", context);
    while (s.step()) {
      const std::string bytes = s.blob(2);
      if (sha256Hex(bytes) != s.text(0))
        findings.push_back({"mesh " + s.text(0), "its bytes do not hash to its key"});
      if (std::int64_t(bytes.size()) != s.integer(1))
        findings.push_back({"mesh " + s.text(0), "its size is recorded as " +
                                                     std::to_string(s.integer(1)) + " but it has " +
                                                     std::to_string(bytes.size()) + " bytes"});
    }
  }
  {
    Statement s(c,
                "SELECT p.prefix, pm.uri, pm.hash FROM part_meshes pm JOIN parts p ON p.id = "
                "pm.part_id WHERE pm.hash NOT IN (SELECT hash FROM meshes)",
                context);
    while (s.step())
      findings.push_back(
          {"part " + s.text(0), "mesh '" + s.text(1) + "' refers to missing bytes " + s.text(2)});
  }
  auto blobSize = [&](const std::string& sql, std::size_t bytes, const std::string& what) {
    Statement s(c, sql, context);
    while (s.step())
      if (std::size_t(s.integer(1)) != bytes)
        findings.push_back({what + " " + s.text(0), "has a value of " +
                                                        std::to_string(s.integer(1)) +
                                                        " bytes, not " + std::to_string(bytes)});
  };
  blobSize("SELECT prefix, length(base_pose) FROM parts", 96, "base pose of part");
  blobSize("SELECT prefix, length(root_lower) FROM parts", 24, "root lower bound of part");
  blobSize("SELECT prefix, length(root_upper) FROM parts", 24, "root upper bound of part");
  blobSize("SELECT name, length(pose) FROM grippers", 96, "pose of gripper");
  blobSize("SELECT name, length(pose) FROM handles", 96, "pose of handle");
  {
    Statement s(c, "SELECT id, status, ended_at, schema_at_start FROM runs", context);
    Statement trajectory(c, "SELECT 1 FROM run_trajectories WHERE run_id = ?", context);
    while (s.step()) {
      const std::string run = "run " + std::to_string(s.integer(0));
      const auto status = runStatusFromString(s.text(1));
      if (!status) {
        findings.push_back({run, "has the unknown status '" + s.text(1) + "'"});
        continue;
      }
      const bool completed = *status != RunStatus::Running && *status != RunStatus::Interrupted;
      if (completed && s.isNull(2)) findings.push_back({run, "is completed but has no end time"});
      if (!completed && !s.isNull(2))
        findings.push_back({run, std::string("is ") + toString(*status) + " but has an end time"});
      trajectory.bind(1, s.integer(0));
      const bool hasTrajectory = trajectory.step();
      trajectory.reset();
      if (*status == RunStatus::Solved && !s.isNull(3) && s.integer(3) >= 3 && !hasTrajectory)
        findings.push_back({run, "is solved but has no trajectory"});
      if (*status != RunStatus::Solved && hasTrajectory)
        findings.push_back({run, std::string("is ") + toString(*status) + " but has a trajectory"});
    }
  }
  {
    Statement s(c,
                "SELECT run_id, sample_count, nq, nv, coordinate_names, velocity_names, "
                "length(times), length(configurations), length(velocities), length(parameters), "
                "length(segments), length(transitions), length(stops), "
                "(SELECT count(*) FROM run_trajectory_labels l WHERE l.run_id = t.run_id) "
                "FROM run_trajectories t",
                context);
    while (s.step()) {
      const std::string run = "trajectory of run " + std::to_string(s.integer(0));
      const std::int64_t n = s.integer(1), nq = s.integer(2), nv = s.integer(3);
      auto expect = [&](std::int64_t actual, std::int64_t wanted, const char* what) {
        if (actual != wanted)
          findings.push_back({run, std::string(what) + " has " + std::to_string(actual) +
                                       " bytes for " + std::to_string(n) + " samples (expected " +
                                       std::to_string(wanted) + ")"});
      };
      expect(s.integer(6), 8 * n, "times");
      expect(s.integer(7), 8 * n * nq, "configurations");
      expect(s.integer(8), 8 * n * nv, "velocities");
      expect(s.integer(9), 8 * n, "parameters");
      expect(s.integer(10), 4 * n, "segments");
      expect(s.integer(11), 4 * n, "transitions");
      if (s.integer(12) % 4 != 0) findings.push_back({run, "stops are not 32-bit integers"});
      try {
        if (std::int64_t(stringsFromJson(s.text(4)).size()) != nq ||
            std::int64_t(stringsFromJson(s.text(5)).size()) != nv)
          findings.push_back({run, "coordinate names do not match nq / nv"});
      } catch (const std::invalid_argument& e) {
        findings.push_back({run, std::string("coordinate names are not ") + e.what()});
      }
    }
  }
  return findings;
}

}  // namespace afford::storage
