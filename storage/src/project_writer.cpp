#include "afford/storage/project_writer.hpp"

#include <stdexcept>
#include <string>
#include <system_error>

#include "afford/io/urdf.hpp"
#include "afford/storage/project_database.hpp"

namespace afford::storage {

void writeProject(const CellDescription& cell, const SolveSettings& settings,
                  const std::filesystem::path& output, bool overwrite) {
  CellDescription stored = cell;
  for (CellPart& part : stored.parts)
    if (part.source.meshes.empty()) embedMeshes(part.source, ImportOptions());
  validate(settings);
  std::error_code ec;
  if (std::filesystem::exists(output, ec) && !overwrite)
    throw std::invalid_argument("'" + output.string() + "' exists; give --force to overwrite it");
  const std::string partial = output.string() + ".partial";
  struct RemoveOnFailure {
    std::string path;
    bool done = false;
    ~RemoveOnFailure() {
      if (done) return;
      std::error_code e;
      for (const char* suffix : {"", "-wal", "-shm"}) std::filesystem::remove(path + suffix, e);
    }
  } guard{partial};
  {
    OpenOptions o;
    o.overwrite = true;
    auto db = ProjectDatabase::create(partial, o);
    db.saveCell(stored);
    db.saveSettings(settings);
  }
  std::filesystem::rename(partial, output, ec);
  if (ec) throw std::invalid_argument("cannot write '" + output.string() + "': " + ec.message());
  guard.done = true;
}

}  // namespace afford::storage
