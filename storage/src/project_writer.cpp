#include "afford/storage/project_writer.hpp"

#include <unistd.h>

#include <atomic>
#include <stdexcept>
#include <string>
#include <system_error>

#include "afford/io/urdf.hpp"
#include "afford/storage/project_database.hpp"
#include "sqlite.hpp"

namespace afford::storage {
namespace {

constexpr int kReplaceBusyTimeoutMs = 5000;

void removeWithJournals(const std::string& path) {
  std::error_code e;
  for (const char* suffix : {"", "-wal", "-shm"}) std::filesystem::remove(path + suffix, e);
}

/// A name beside `output` no other writer uses at the same time.
std::string temporaryNameBeside(const std::filesystem::path& output) {
  static std::atomic<unsigned> counter{0};
  return output.string() + ".partial-" + std::to_string(::getpid()) + "-" +
         std::to_string(counter++);
}

/// Copies every page of `source` into `target` in one write transaction of the target's own
/// connection. False when the target is not an SQLite database SQLite can write (the caller
/// then replaces the file itself); throws StorageError when it is locked or cannot be written.
bool replaceContent(const std::string& source, const std::string& target) {
  detail::Connection to(target, SQLITE_OPEN_READWRITE, kReplaceBusyTimeoutMs);
  detail::Connection from(source, SQLITE_OPEN_READONLY, kReplaceBusyTimeoutMs);
  // Reading the header recovers or checkpoints the target's journal as its own, and tells a
  // file that is no database.
  const int probe = to.tryExecute("SELECT count(*) FROM sqlite_schema");
  if ((probe & 0xff) == SQLITE_NOTADB || (probe & 0xff) == SQLITE_CORRUPT) return false;
  to.check(probe, "reading the project to replace");
  const int rc = to.backupFrom(from);
  if (rc == SQLITE_DONE) return true;
  // A page size the target's WAL mode cannot change, or a damaged target.
  if ((rc & 0xff) == SQLITE_READONLY || (rc & 0xff) == SQLITE_CORRUPT ||
      (rc & 0xff) == SQLITE_NOTADB)
    return false;
  throw to.error(rc, "replacing the project");
}

}  // namespace

void writeProject(const CellDescription& cell, const SolveSettings& settings,
                  const std::filesystem::path& output, bool overwrite) {
  CellDescription stored = cell;
  for (CellPart& part : stored.parts)
    if (part.source.meshes.empty()) embedMeshes(part.source, ImportOptions());
  validate(settings);
  std::error_code ec;
  const bool exists = std::filesystem::exists(output, ec);
  if (exists && !overwrite)
    throw std::invalid_argument("'" + output.string() + "' exists; give --force to overwrite it");
  const std::string partial = temporaryNameBeside(output);
  struct RemoveOnExit {
    std::string path;
    ~RemoveOnExit() { removeWithJournals(path); }
  } guard{partial};
  {
    OpenOptions o;
    o.overwrite = true;
    auto db = ProjectDatabase::create(partial, o);
    db.saveCell(stored);
    db.saveSettings(settings);
  }  // closed: its journal is checkpointed into it and removed
  if (exists && std::filesystem::is_regular_file(output, ec) &&
      replaceContent(partial, output.string()))
    return;
  // No project there (or none SQLite can open): journals beside it belong to no live file
  // and would be replayed onto the new one.
  if (exists && std::filesystem::is_directory(output, ec))
    throw std::invalid_argument("cannot write '" + output.string() + "': it is a folder");
  for (const char* suffix : {"-wal", "-shm"}) std::filesystem::remove(output.string() + suffix, ec);
  std::filesystem::rename(partial, output, ec);
  if (ec) throw std::invalid_argument("cannot write '" + output.string() + "': " + ec.message());
}

}  // namespace afford::storage
