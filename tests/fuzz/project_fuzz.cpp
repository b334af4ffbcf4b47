// libFuzzer target: a project file (an SQLite database) opened read-only and read the way
// `afford info`, `check` and `solve` read it: cell, settings, command log, runs, the
// integrity check, and the cell built from what was stored.
#include "afford/cell/cell.hpp"
#include "afford/editor/project.hpp"
#include "afford/io/urdf.hpp"
#include "afford/storage/project_database.hpp"
#include "afford/storage/storage_error.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto file = afford::fuzz::writeScratch(
      "fuzz.afford", std::string(reinterpret_cast<const char*>(data), size));
  afford::fuzz::expectOnlyBadInput([&] {
    try {
      afford::storage::OpenOptions options;
      options.readOnly = true;
      options.busyTimeoutMs = 100;
      const auto db = afford::storage::ProjectDatabase::open(file, options);
      db.check();
      db.loadSettings();
      for (const auto& run : db.listRuns()) db.loadRun(run.id);
      afford::editor::Project::load(db);
      afford::ImportOptions import;
      import.useRosPackagePath = false;
      afford::buildCell(db.loadCell(), import);
    } catch (const afford::storage::StorageError&) {
    }
  });
  return 0;
}
