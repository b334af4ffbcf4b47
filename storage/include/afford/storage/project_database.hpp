/// @file project_database.hpp
/// The project file (DESIGN §5, docs/project-file.md): one SQLite file (`.afford`) holding a
/// cell with its model sources and mesh bytes, annotations, task, graph rules, solve settings
/// and every run. Schema versioned through `PRAGMA user_version` with forward migrations; WAL
/// journal so readers never wait for the writer; every write is one transaction.
///
/// Errors: every operation throws StorageError (message "project file '<path>' …") when the
/// file cannot serve it: not a project, damaged, newer schema, locked longer than the busy
/// timeout, read-only, or content refused (see each function). Caller mistakes that do not
/// depend on the file (invalid SolveSettings) throw std::invalid_argument.
///
/// Thread safety: a ProjectDatabase is one SQLite connection, used by one thread at a time.
/// Any number of ProjectDatabase objects, in this or other processes, may have the same file
/// open: readers see the last committed state and never block; one writer at a time, the
/// others wait up to the busy timeout.
#pragma once

#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "afford/cell/cell.hpp"
#include "afford/planning/solve_settings.hpp"
#include "afford/storage/run.hpp"
#include "afford/storage/storage_error.hpp"

namespace afford::storage {

/// The schema version this build writes and the newest it reads (1 → 2 → 3 → 4 → 5 → 6 → 7, see
/// docs/project-file.md).
constexpr int kSchemaVersion = 12;

/// One entry of the editor's command log (schema 4): a JSON object naming a command and its
/// parameters (the format is the editor's, see docs/editing.md; storage keeps it verbatim).
/// Undone entries are the redo branch: they follow every entry that is not undone.
struct CommandLogEntry {
  std::string command;  ///< JSON text
  bool undone = false;
  bool operator==(const CommandLogEntry&) const = default;
};

/// A controller program a post-processor wrote from a run (schema 7).
struct ExportRecord {
  std::int64_t id = 0;  ///< set by recordExport
  RunId run = 0;
  std::string postProcessor;            ///< "urscript"
  std::string robot;                    ///< the robot's prefix
  std::vector<std::string> parameters;  ///< "KEY=VALUE" as given
  std::vector<std::string> files;       ///< file names, as written
  std::string outputHash;               ///< SHA-256 (64 hex digits) of the files, see exportProgram
  std::string affordVersion;            ///< set by recordExport
  std::string exportedAt;               ///< set by recordExport, UTC ISO-8601
};

struct OpenOptions {
  /// open(): read-only connections never write, never migrate and never mark runs
  /// interrupted; they refuse a file that needs a migration. They open the file with
  /// SQLITE_OPEN_READONLY, so they work on files and in folders the user cannot write; in a
  /// folder that cannot be written and without a -wal journal the file is opened immutable
  /// (nobody can be writing it). A read-only connection that found no -wal/-shm beside the file
  /// leaves none behind (see ~ProjectDatabase).
  bool readOnly = false;
  /// How long a write waits for another writer's lock before StorageError ("is locked by
  /// another writer for more than N ms"). Also bounds waits of reads on a checkpoint.
  int busyTimeoutMs = 5000;
  /// create(): replace an existing file (and its -wal/-shm) instead of refusing. Only for a
  /// file nobody else has open (a fresh temporary one); to replace a project others may be
  /// reading, use storage::writeProject.
  bool overwrite = false;
};

/// One problem check() found: what it is about and what is wrong.
struct CheckFinding {
  std::string subject;  ///< "sqlite", "mesh 3a7b…", "run 12", "table runs"
  std::string problem;
  bool operator==(const CheckFinding&) const = default;
};

class ProjectDatabase {
 public:
  /// Creates a new project file at the current schema version with an empty cell (name and
  /// summary empty, no parts) and default SolveSettings. Throws StorageError when the file
  /// exists (unless options.overwrite) or cannot be created. options.readOnly is ignored.
  static ProjectDatabase create(const std::filesystem::path& path, const OpenOptions& options = {});

  /// Opens an existing project file. Read-write: migrates a file of an older schema to the
  /// current one (in one transaction) and marks as interrupted every run left running by a
  /// process of this host that no longer exists. Throws StorageError when the file is
  /// missing, not an SQLite database, an SQLite database that is not an Afford project, of a
  /// newer schema ("was written by a newer Afford (schema N, this build reads up to M);
  /// upgrade Afford"), missing one of its tables, damaged, or locked during a migration; and
  /// when it holds anything but the schema's own tables and indexes (a trigger, a view, another
  /// table: "holds a trigger 'x', which Afford projects never contain; it was refused"), since
  /// such objects would run or be read by every later command.
  static ProjectDatabase open(const std::filesystem::path& path, const OpenOptions& options = {});

  ProjectDatabase(ProjectDatabase&&) noexcept;
  ProjectDatabase& operator=(ProjectDatabase&&) noexcept;
  /// Closes the connection. A read-only one that found no -wal/-shm beside the file when it
  /// opened it then lets SQLite remove the two it created, through one read-write handle that
  /// reads nothing and writes nothing; SQLite removes them only when no other connection of
  /// any process has the file open. Never throws.
  ~ProjectDatabase();

  const std::filesystem::path& path() const;
  bool readOnly() const;
  /// The schema version of the open file (kSchemaVersion once opened read-write).
  int schemaVersion() const;

  /// Replaces the stored cell (name, summary, parts with sources, meshes and annotations,
  /// joint values, rules) in one transaction; runs and solve settings are not touched.
  /// Meshes must be embedded: every collision mesh URI of a part's URDF must be a key of its
  /// source.meshes (call embedMeshes first; visual meshes may be absent, as buildCell allows).
  /// Mesh bytes are stored once per SHA-256, shared by every part and by earlier cells; bytes
  /// no part refers to any more are deleted. Annotations are stored as rows: annotationsOf
  /// the part (its own when set, else its SRDF's), so they load back set and equivalent.
  /// Each part's URDF is parsed at most once (the check, whose kinematic tree also gives the
  /// finger joints of grippers from its SRDF), and not at all when its URDF text and mesh
  /// bytes are those of a part already stored (they were checked then) and its annotations do
  /// not need the tree. Throws StorageError naming the part when its meshes are not embedded,
  /// its URDF or SRDF cannot be parsed, or its prefix repeats another's; the file then holds
  /// exactly what it held before.
  void saveCell(const CellDescription& cell);

  /// The stored cell. Parts come back with `annotations` always set (annotationsOf of the
  /// saved part, stored as rows) and `source.meshes` filled, so buildCell needs no file.
  /// The values are checked as strictly as an import checks them (validateStoredCell): a
  /// non-finite or out-of-range number, a rotation that is not one, bounds crossed, a polygon
  /// index outside its points, and a part that refers to a mesh it does not embed (it would
  /// be read from the file system) are StorageError "is damaged: …".
  CellDescription loadCell() const;

  /// cellHash(loadCell()): what check() and the exports compare a run's cell hash with.
  std::string storedCellHash() const;

  /// Runs `body` in one write transaction (BEGIN IMMEDIATE): the lock is taken before `body`
  /// reads anything, so every read inside sees the state its writes replace and no other
  /// writer can commit in between (read-modify-write without lost updates). Another writer
  /// holding the lock is waited for up to the busy timeout, then StorageError "is locked by
  /// another writer for more than N ms". The writes of `body` (saveProject, saveCell, …) join
  /// the transaction; it commits when `body` returns and rolls back when it throws, leaving
  /// the file as it was. Precondition: not read-only, no transaction of this object open.
  void writeLocked(const std::function<void()>& body);

  /// Replaces the cell (as saveCell), the solve settings (as saveSettings) and the command log
  /// with the mesh bytes it refers to by SHA-256 (hex, lower case → bytes) in one transaction:
  /// the editor's save, so that the log always describes the stored cell. Mesh bytes are
  /// stored once by content, shared with the parts' meshes. Throws std::invalid_argument for
  /// invalid settings, a log whose undone entries do not all follow the others or mesh bytes
  /// that do not hash to their key, StorageError as saveCell; the file then holds what it held.
  void saveProject(const CellDescription& cell, const SolveSettings& settings,
                   const std::vector<CommandLogEntry>& commandLog,
                   const std::map<std::string, std::string>& logMeshes = {});

  /// The stored command log, in order (empty for files never edited by the editor).
  std::vector<CommandLogEntry> loadCommandLog() const;
  /// The mesh bytes the stored command log refers to, by SHA-256 (empty before schema 8).
  std::map<std::string, std::string> loadCommandLogMeshes() const;

  /// Replaces the stored solve settings (after validate(), which throws
  /// std::invalid_argument).
  void saveSettings(const SolveSettings& settings);
  SolveSettings loadSettings() const;

  /// Appends a run with status `running`, committed at once, recording the settings (after
  /// validate()), the cell it solves (`cellHash`, storage::cellHash of the cell the problem was
  /// built from; 64 hexadecimal digits, else std::invalid_argument), the start time, this
  /// Afford's version and this process (host name, pid, process start time) so that other
  /// processes can tell whether it is still being written.
  RunId beginRun(const SolveSettings& settings, const std::string& cellHash);

  /// Stores how the run ended in one transaction: status, end time, statistics with
  /// per-transition counts, and the trajectory. Touches only that run, which must be
  /// `running` (StorageError otherwise, e.g. when another process marked it interrupted).
  /// Throws std::invalid_argument when result.status is Running or Interrupted, when a Solved
  /// result has no trajectory or another status has one, or when the trajectory breaks the
  /// RunTrajectory invariants.
  void completeRun(RunId run, const RunResult& result);

  /// Every run, oldest first.
  std::vector<RunSummary> listRuns() const;
  /// Throws StorageError when there is no run `run`.
  RunRecord loadRun(RunId run) const;

  /// Records a program written from run `record.run` in one transaction; returns its id.
  /// Throws StorageError when there is no such run, std::invalid_argument when the hash is not
  /// 64 hexadecimal digits or the post-processor, robot or file list is empty.
  std::int64_t recordExport(const ExportRecord& record);
  /// Every recorded export, oldest first.
  std::vector<ExportRecord> listExports() const;

  /// Runs SQLite's integrity_check and foreign_key_check and Afford's own consistency checks
  /// (mesh bytes hash to their key and have their recorded size, every referenced mesh is
  /// present, run statuses are legal, completed runs have end times, solved runs begun at
  /// schema 3 have a trajectory, sample arrays have consistent lengths, poses and vectors
  /// have their byte sizes). Empty when the file is sound. Throws StorageError only when the
  /// file cannot be read at all.
  std::vector<CheckFinding> check() const;

 private:
  struct Impl;
  explicit ProjectDatabase(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace afford::storage
