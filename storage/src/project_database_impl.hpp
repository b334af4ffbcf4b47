/// @file project_database_impl.hpp
/// ProjectDatabase's state (one SQLite connection and what was learnt opening it), shared by
/// the files that implement ProjectDatabase: project_database.cpp (opening, migrations,
/// settings, command log), project_cell.cpp (cell and task), project_runs.cpp (runs and
/// exports) and project_check.cpp.
#pragma once

#include <cstddef>
#include <filesystem>
#include <set>
#include <string>

#include "afford/storage/project_database.hpp"
#include "afford/storage/storage_error.hpp"
#include "column_codecs.hpp"
#include "sqlite.hpp"
#include "writer_identity.hpp"

namespace afford::storage {

namespace detail {
/// How many times saving has parsed a part's URDF (with its embedded meshes) in this process:
/// what the tests count to show a save parses each part's sources at most once.
std::size_t storedUrdfParseCount();
}  // namespace detail

// The files implementing ProjectDatabase use storage's private helpers unqualified.
using detail::BlobView;
using detail::Connection;
using detail::ReadTransaction;
using detail::Statement;
using detail::WriteTransaction;
using namespace detail;  // column codecs and the writer's identity

struct ProjectDatabase::Impl {
  Impl(const std::filesystem::path& file, int flags, const OpenOptions& o, std::string uri = {})
      : path(file), options(o), connection(file.string(), flags, o.busyTimeoutMs, std::move(uri)) {}

  std::filesystem::path path;
  OpenOptions options;
  Connection connection;
  int version = 0;
  /// A read-only connection that found no journal beside the file: those SQLite creates for
  /// it are removed when it closes.
  bool removeReaderJournals = false;

  StorageError damaged(const std::string& what) const {
    return StorageError(path.string(), "is damaged: " + what);
  }
  std::int64_t pragmaInteger(const char* pragma) {
    Statement s(connection, std::string("PRAGMA ") + pragma, "reading the header");
    return s.step() ? s.integer(pragma) : 0;
  }
  bool hasTable(const std::string& table) {
    Statement s(connection, "SELECT 1 FROM sqlite_schema WHERE type = 'table' AND name = :name",
                "reading the schema");
    s.bind(":name", table);
    return s.step();
  }
  void setConnectionPragmas() {
    connection.execute("PRAGMA trusted_schema = OFF; PRAGMA foreign_keys = ON;",
                       "setting up the connection");
  }
  void useWal() {
    Statement s(connection, "PRAGMA journal_mode = WAL", "switching to WAL");
    s.step();
  }
  void migrate();
  void refuseForeignObjects();
  void markInterruptedRuns();
  void writeCell(const CellDescription& cell);
  void writeTask(const TaskModel& task);
  /// Deletes mesh bytes that neither a part nor (schema 8) the command log refers to.
  void dropUnreferencedMeshes(const std::string& context);
  TaskModel readTask();
  /// The URDF text and mesh bytes of every stored part: they were checked when stored.
  std::set<std::string> checkedSources();
  /// Stores the part at `position`; its URDF is parsed (once) unless its sources are in
  /// `checked` and its annotations do not need the kinematic tree.
  void writePart(const CellPart& part, int position, const std::set<std::string>& checked);
  void writeSettings(const SolveSettings& settings);
};

}  // namespace afford::storage
