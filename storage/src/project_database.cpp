#include "afford/storage/project_database.hpp"

#include <unistd.h>

#include <cassert>
#include <cctype>
#include <set>

#include "afford/storage/sha256.hpp"
#include "project_database_impl.hpp"
#include "schema.hpp"
#include "sqlite.hpp"
#include "table_codecs.hpp"

namespace afford::storage {

namespace {

/// A "file:" URI of `path` (absolute, percent-encoded) with `query`.
std::string fileUri(const std::filesystem::path& path, const std::string& query) {
  std::error_code ec;
  const std::string absolute = std::filesystem::absolute(path, ec).string();
  std::string out = "file:";
  static const char hex[] = "0123456789ABCDEF";
  for (unsigned char ch : absolute.empty() ? path.string() : absolute) {
    if (std::isalnum(ch) || ch == '/' || ch == '-' || ch == '_' || ch == '.' || ch == '~') {
      out += char(ch);
    } else {
      out += '%';
      out += hex[ch >> 4];
      out += hex[ch & 15];
    }
  }
  return out + "?" + query;
}

bool writable(const std::filesystem::path& path) {
  return ::access(path.c_str(), W_OK) == 0;
}

std::filesystem::path folderOf(const std::filesystem::path& path) {
  const auto parent = path.parent_path();
  return parent.empty() ? std::filesystem::path(".") : parent;
}

/// The (type, name) of every object a file of schema `version` holds, from the schema's own
/// SQL run on an empty in-memory database.
std::set<std::pair<std::string, std::string>> schemaObjects(int version) {
  Connection reference(":memory:", SQLITE_OPEN_READWRITE | SQLITE_OPEN_MEMORY, 0);
  reference.execute(detail::kCreateVersion1, "building the reference schema");
  for (int v = 1; v < version; ++v)
    reference.execute(detail::migrations().at(std::size_t(v - 1)), "building the reference schema");
  std::set<std::pair<std::string, std::string>> out;
  Statement s(reference, "SELECT type, name FROM sqlite_schema", "building the reference schema");
  while (s.step()) out.emplace(s.text("type"), s.text("name"));
  return out;
}

}  // namespace

void ProjectDatabase::Impl::migrate() {
  WriteTransaction tx(connection, "upgrading the schema");
  // Read again under the write lock: another process may have upgraded it meanwhile.
  int current = int(pragmaInteger("user_version"));
  const std::string from = std::to_string(current);
  for (; current < kSchemaVersion; ++current)
    connection.execute(detail::migrations().at(std::size_t(current - 1)),
                       "upgrading the schema from version " + from);
  connection.execute("PRAGMA user_version = " + std::to_string(kSchemaVersion),
                     "upgrading the schema");
  tx.commit();
  version = kSchemaVersion;
}

void ProjectDatabase::Impl::refuseForeignObjects() {
  const auto own = schemaObjects(version);
  Statement s(connection, "SELECT type, name FROM sqlite_schema", "reading the schema");
  while (s.step()) {
    const std::string type = s.text("type"), name = s.text("name");
    if (own.count({type, name})) continue;
    // SQLite's own bookkeeping tables and the indexes it makes for UNIQUE constraints.
    if (name.rfind("sqlite_", 0) == 0 && (type == "table" || type == "index")) continue;
    throw StorageError(path.string(), "holds " + std::string(type == "index" ? "an " : "a ") +
                                          type + " '" + name +
                                          "', which Afford projects never contain; it was "
                                          "refused (a trigger or view would run or be read by "
                                          "every command). Export what you need with the sqlite3 "
                                          "tool and import the models again");
  }
}

void ProjectDatabase::Impl::markInterruptedRuns() {
  const std::string host = hostName();
  std::vector<RunId> dead;
  {
    Statement s(connection,
                "SELECT id, writer_pid, writer_process_start FROM runs "
                "WHERE status = 'running' AND writer_host = :host",
                "looking for interrupted runs");
    s.bind(":host", host);
    while (s.step())
      if (!writerAlive(s.integer("writer_pid"), s.text("writer_process_start")))
        dead.push_back(s.integer("id"));
  }
  if (dead.empty()) return;
  // Best effort: when another writer holds the lock, the runs stay running until the next
  // read-write open; opening must not fail for that.
  if (connection.tryExecute("BEGIN IMMEDIATE") != SQLITE_OK) return;
  try {
    Statement s(connection,
                "UPDATE runs SET status = 'interrupted' WHERE id = :id AND status = 'running'",
                "marking interrupted runs");
    for (RunId id : dead) {
      s.bind(":id", id);
      s.run();
    }
    connection.execute("COMMIT", "marking interrupted runs");
  } catch (...) {
    connection.tryExecute("ROLLBACK");
    throw;
  }
}

ProjectDatabase::ProjectDatabase(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
ProjectDatabase::ProjectDatabase(ProjectDatabase&&) noexcept = default;
ProjectDatabase& ProjectDatabase::operator=(ProjectDatabase&&) noexcept = default;
ProjectDatabase::~ProjectDatabase() {
  if (!impl_ || !impl_->removeReaderJournals) return;
  const std::filesystem::path path = impl_->path;
  impl_.reset();
  // SQLite removes the -wal and -shm when the last connection closes, but only a connection
  // that may write does; ours could not. One read-write handle that reads the header only
  // closes as that last connection when there is no other.
  try {
    Connection cleaner(path.string(), SQLITE_OPEN_READWRITE, 100);
    cleaner.execute("PRAGMA query_only = ON; SELECT count(*) FROM sqlite_schema",
                    "removing the journals of a read-only connection");
  } catch (const std::exception&) {
    // Another process holds the file or it vanished: its journals are not ours to remove.
  }
}

const std::filesystem::path& ProjectDatabase::path() const {
  return impl_->path;
}
bool ProjectDatabase::readOnly() const {
  return impl_->options.readOnly;
}
int ProjectDatabase::schemaVersion() const {
  return impl_->version;
}

ProjectDatabase ProjectDatabase::create(const std::filesystem::path& path,
                                        const OpenOptions& options) {
  std::error_code ec;
  if (std::filesystem::exists(path, ec)) {
    if (!options.overwrite)
      throw StorageError(path.string(), "already exists; choose another name or overwrite it");
    for (const char* suffix : {"", "-wal", "-shm"})
      std::filesystem::remove(path.string() + suffix, ec);
  }
  OpenOptions o = options;
  o.readOnly = false;
  auto impl = std::make_unique<Impl>(path, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE, o);
  impl->setConnectionPragmas();
  impl->useWal();
  {
    // Fresh files take the same path as old ones: version 1, then every migration.
    WriteTransaction tx(impl->connection, "creating the project");
    impl->connection.execute(detail::kCreateVersion1, "creating the project");
    impl->connection.execute("PRAGMA application_id = " + std::to_string(detail::kApplicationId),
                             "creating the project");
    for (const char* step : detail::migrations())
      impl->connection.execute(step, "creating the project");
    impl->connection.execute("PRAGMA user_version = " + std::to_string(kSchemaVersion),
                             "creating the project");
    impl->connection.execute("INSERT INTO cell (id, name, summary) VALUES (1, '', '')",
                             "creating the project");
    tx.commit();
  }
  impl->version = kSchemaVersion;
  ProjectDatabase db(std::move(impl));
  db.saveSettings(SolveSettings());
  return db;
}

ProjectDatabase ProjectDatabase::open(const std::filesystem::path& path,
                                      const OpenOptions& options) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw StorageError(path.string(), "does not exist or is not a file");
  const int flags = options.readOnly ? SQLITE_OPEN_READONLY : SQLITE_OPEN_READWRITE;
  std::string uri;
  bool removeReaderJournals = false;
  if (options.readOnly) {
    const bool wal = std::filesystem::exists(path.string() + "-wal", ec);
    const bool shm = std::filesystem::exists(path.string() + "-shm", ec);
    const bool folderWritable = writable(folderOf(path));
    // Without a -wal the file holds every commit, and in a folder that cannot be written no
    // writer can start one: the file cannot change while it is read.
    if (!wal && !folderWritable) uri = fileUri(path, "mode=ro&immutable=1");
    removeReaderJournals = !wal && !shm && folderWritable && writable(path);
  }
  auto impl = std::make_unique<Impl>(path, flags, options, uri);
  impl->removeReaderJournals = removeReaderJournals;
  impl->setConnectionPragmas();
  const std::int64_t applicationId = impl->pragmaInteger("application_id");
  const int version = int(impl->pragmaInteger("user_version"));
  if (applicationId != detail::kApplicationId)
    throw StorageError(path.string(),
                       "is not an Afford project: an SQLite database without Afford's tables "
                       "(application_id " +
                           std::to_string(applicationId) + ")");
  if (version > kSchemaVersion)
    throw StorageError(path.string(), "was written by a newer Afford (schema " +
                                          std::to_string(version) + ", this build reads up to " +
                                          std::to_string(kSchemaVersion) + "); upgrade Afford");
  if (version < 1)
    throw StorageError(path.string(), "is not an Afford project: its schema version is " +
                                          std::to_string(version));
  impl->version = version;
  for (const std::string& table : detail::requiredTables(version))
    if (!impl->hasTable(table)) throw impl->damaged("table '" + table + "' is missing");
  impl->refuseForeignObjects();
  if (version < kSchemaVersion) {
    if (options.readOnly)
      throw StorageError(path.string(),
                         "has schema " + std::to_string(version) + " and must be upgraded to " +
                             std::to_string(kSchemaVersion) + "; open it read-write once");
    impl->migrate();
  }
  if (!options.readOnly) {
    impl->useWal();
    impl->markInterruptedRuns();
  }
  return ProjectDatabase(std::move(impl));
}

void ProjectDatabase::writeLocked(const std::function<void()>& body) {
  if (impl_->options.readOnly)
    throw std::logic_error("writeLocked on a read-only connection to " + impl_->path.string());
  assert(!impl_->connection.inTransaction());
  WriteTransaction tx(impl_->connection, "editing the project");
  body();
  tx.commit();
}

void ProjectDatabase::saveProject(const CellDescription& cell, const SolveSettings& settings,
                                  const std::vector<CommandLogEntry>& commandLog,
                                  const std::map<std::string, std::string>& logMeshes) {
  validate(settings);
  for (std::size_t k = 1; k < commandLog.size(); ++k)
    if (commandLog[k - 1].undone && !commandLog[k].undone)
      throw std::invalid_argument("command log entry " + std::to_string(k) +
                                  " is not undone but follows an undone entry");
  const char* context = "saving the project";
  WriteTransaction tx(impl_->connection, context);
  impl_->writeCell(cell);
  impl_->writeSettings(settings);
  impl_->connection.execute("DELETE FROM command_log", context);
  Statement s(impl_->connection, kCommandLogColumns.insertInto("command_log", {"position"}),
              context);
  for (std::size_t k = 0; k < commandLog.size(); ++k) {
    s.bind(":position", int(k));
    kCommandLogColumns.bind(s, commandLog[k]);
    s.run();
  }
  impl_->connection.execute("DELETE FROM command_log_meshes", context);
  Statement present(impl_->connection, "SELECT 1 FROM meshes WHERE hash = :hash", context);
  Statement bytes(impl_->connection, kMeshColumns.insertInto("meshes"), context);
  Statement listed(impl_->connection, kCommandLogMeshColumns.insertInto("command_log_meshes"),
                   context);
  for (const auto& [hash, data] : logMeshes) {
    present.bind(":hash", hash);
    const bool stored = present.step();
    present.reset();
    // Bytes already stored were checked when stored; new ones must match their key.
    if (!stored) {
      if (sha256Hex(data) != hash)
        throw std::invalid_argument("saveProject: the command log's mesh bytes of " +
                                    std::to_string(data.size()) + " bytes do not hash to " + hash);
      kMeshColumns.bind(bytes, {hash, {data}});
      bytes.run();
    }
    kCommandLogMeshColumns.bind(listed, hash);
    listed.run();
  }
  impl_->dropUnreferencedMeshes(context);
  tx.commit();
}

std::map<std::string, std::string> ProjectDatabase::loadCommandLogMeshes() const {
  std::map<std::string, std::string> out;
  if (impl_->version < 8) return out;
  Statement s(impl_->connection,
              "SELECT l.hash AS hash, m.bytes AS bytes FROM command_log_meshes l "
              "JOIN meshes m ON m.hash = l.hash",
              "loading the command log's meshes");
  while (s.step()) {
    StoredMesh m = kMeshColumns.read(s);
    out.emplace(std::move(m.hash), std::move(m.bytes.bytes));
  }
  return out;
}

std::vector<CommandLogEntry> ProjectDatabase::loadCommandLog() const {
  Statement s(impl_->connection, kCommandLogColumns.selectFrom("command_log", "ORDER BY position"),
              "loading the command log");
  std::vector<CommandLogEntry> out;
  while (s.step()) out.push_back(kCommandLogColumns.read(s));
  return out;
}

// ---------------------------------------------------------------------------------------------
// Settings

void ProjectDatabase::saveSettings(const SolveSettings& settings) {
  validate(settings);
  WriteTransaction tx(impl_->connection, "saving the solve settings");
  impl_->writeSettings(settings);
  tx.commit();
}

void ProjectDatabase::Impl::writeSettings(const SolveSettings& settings) {
  Statement s(connection,
              "INSERT OR REPLACE INTO solve_settings (id, " + kSolveSettingsColumns.names() +
                  ") VALUES (1, " + kSolveSettingsColumns.parameters() + ")",
              "saving the solve settings");
  kSolveSettingsColumns.bind(s, settings);
  s.run();
}

SolveSettings ProjectDatabase::loadSettings() const {
  Statement s(impl_->connection, kSolveSettingsColumns.selectFrom("solve_settings", "WHERE id = 1"),
              "loading the solve settings");
  SolveSettings out;
  if (!s.step()) return out;
  try {
    kSolveSettingsColumns.read(s, out);
  } catch (const std::invalid_argument& e) {
    throw impl_->damaged(std::string("solve settings: ") + e.what());
  }
  try {
    validate(out);
  } catch (const std::invalid_argument& e) {
    throw impl_->damaged(e.what());
  }
  return out;
}

}  // namespace afford::storage
