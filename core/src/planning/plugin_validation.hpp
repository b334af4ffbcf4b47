// What the plugin loader checks of a module before it trusts anything the module returned: the
// module's files (user modules), that its entry symbol is a function of its code, and that the
// table, factory array and strings it returns lie in its own loaded image with sane sizes and
// the factories return objects. Generic over plugin kinds: the kind-specific parts are
// createFunctionOf and probeFactory. Private to afford_core.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "afford/planning/plugin.hpp"

namespace afford::detail {

/// The loaded segments (PT_LOAD) of one module, with their protections.
class ModuleImage {
 public:
  /// The image of the module `handle` returned by dlopen. Throws PluginError naming `file`
  /// when the dynamic loader does not know it.
  static ModuleImage of(void* handle, const std::filesystem::path& file);

  /// Whether [p, p + bytes) lies in one readable segment (and an executable one when asked).
  bool holds(const void* p, std::size_t bytes, bool executable = false) const;
  /// Why the C string at `p` cannot be used ("" when it can): not in the image, not
  /// terminated within `maxLength` bytes, not UTF-8, or holding control characters.
  std::string textProblem(const char* p, std::size_t maxLength) const;

 private:
  struct Segment {
    std::uintptr_t begin = 0, end = 0;
    bool executable = false;
  };
  std::vector<Segment> segments_;
};

/// Refuses (PluginError) a user module that someone else could have changed: the file or its
/// folder writable by anyone, or owned by another user than the caller or root.
void checkUserModuleFile(const std::filesystem::path& file);

/// Refuses an entry symbol that is not a function in the module's code (a data symbol called
/// would run its bytes).
void checkEntrySymbol(const ModuleImage& image, void* symbol, const std::filesystem::path& file);

/// Checks the table an entry returned: in the image, the ABI and Afford version, the factory
/// count within kMaxPluginFactories and the array in the image, every factory's strings and
/// create function. Throws PluginError naming the file, the factory and the problem.
void checkPluginTable(const ModuleImage& image, const AffordPluginTable* table,
                      const std::filesystem::path& file);

/// The create function a factory declares for its kind; nullptr for an unknown kind.
const void* createFunctionOf(const AffordPluginFactory& factory);

/// Calls the factory once and destroys what it returned. Throws PluginError when it returns
/// no object or throws.
void probeFactory(const AffordPluginFactory& factory, const std::filesystem::path& file);

}  // namespace afford::detail
