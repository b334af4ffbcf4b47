// libFuzzer target: a command log (the editor's JSON, as stored in a project) replayed onto
// an empty project, entry by entry, then undone and redone.
#include <nlohmann/json.hpp>

#include "afford/editor/commands.hpp"
#include "afford/editor/project.hpp"
#include "afford/storage/storage_error.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // What storage hands the editor: JSON text that parsed (nlohmann bounds its nesting by
  // memory only, so the log reader's own depth checks are exercised here too).
  const nlohmann::json log =
      nlohmann::json::parse(data, data + size, nullptr, /*allow_exceptions=*/false);
  if (log.is_discarded()) return 0;
  afford::fuzz::expectOnlyBadInput([&] {
    afford::editor::Project project;
    try {
      project.replay(log);
    } catch (const afford::storage::StorageError&) {
    }
    while (project.canUndo()) project.undo();
    while (project.canRedo()) project.redo();
  });
  return 0;
}
