/// @file plugin.hpp
/// Planner, optimizer and post-processor plugins (DESIGN §6): a plugin is a shared module exporting
/// one C symbol, `afford_plugin_entry`, that returns its ABI version, the Afford version it was
/// built against, and a table of factories (name, kind, version, description, create).
///
/// Loading a module runs its code: its static constructors run inside dlopen, before anything
/// of it can be checked, and its entry point and factories are called to check what they
/// return. Load only modules you trust, from the plugin path (never from a path stored in a
/// project, which Afford never does).
///
/// So that a module that crashes or hangs while loading costs only itself, a user module is
/// first loaded in a forked child process (ProbeSettings): the child opens it, calls its entry,
/// checks the table and calls each factory, then reports over a pipe. A module whose child dies
/// from a signal ("crashed with SIGSEGV ... while loading (static constructors)"), exits without
/// a verdict, or gives none within the timeout (it is then killed) is refused, and this process
/// never opens it. Built-in modules skip the probe unless asked (they ship with Afford).
///
/// A module is refused, with a message naming its file, when it cannot be opened, lacks the
/// symbol or it is not a function, was built for another ABI or Afford version, returns a
/// table, factory array or string that does not lie in the module's own loaded data (a lying
/// or corrupt module), declares more than kMaxPluginFactories factories, a name that is empty,
/// longer than kMaxPluginNameLength bytes, not UTF-8 or holding control characters, a create
/// function outside its code or a factory that returns no object (each factory is called once
/// and its object destroyed), or declares a name already loaded. A user module (from
/// AFFORD_PLUGIN_PATH) is also refused before it is opened when it or its folder can be
/// written by anyone or is owned by another user than you or root, and when it declares a name
/// a built-in module declares. One refused module costs only itself: refused() lists it.
///
/// Built-in modules are loaded first, from beside the running executable
/// (../lib/afford/plugins: the build tree and the install) and the install's plugin folder;
/// then the user modules of the folders of AFFORD_PLUGIN_PATH (colon-separated).
///
/// Writing a plugin: see docs/plugins.md and AFFORD_DEFINE_PLUGIN below.
///
/// Thread safety: a PluginRegistry is filled by one thread, then may be queried by many.
/// Objects it creates keep their module loaded until they are destroyed. A probe forks the
/// process; the child only opens the module and calls into it. Should another thread be inside
/// dlopen at that instant, the child would wait for the loader's lock until the timeout and
/// refuse the module: load plugins before starting threads that load libraries.
#pragma once

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "afford/planning/planner.hpp"
#include "afford/planning/post_processor.hpp"

/// Bumped whenever Planner, Optimizer, PostProcessor, Problem or the table below change
/// incompatibly (2: post-processors; 3: PlannerStatistics::profile and counters).
#define AFFORD_PLUGIN_ABI_VERSION 3u
#define AFFORD_PLUGIN_ENTRY_SYMBOL "afford_plugin_entry"

extern "C" {

enum AffordPluginKind : std::uint32_t {
  AFFORD_PLUGIN_PLANNER = 1,
  AFFORD_PLUGIN_OPTIMIZER = 2,
  AFFORD_PLUGIN_POST_PROCESSOR = 3
};

struct AffordPluginFactory {
  const char* name;
  AffordPluginKind kind;
  const char* version;
  const char* description;
  /// Exactly one is non-null, per kind. The caller owns the returned object.
  afford::Planner* (*createPlanner)();
  afford::Optimizer* (*createOptimizer)();
  afford::PostProcessor* (*createPostProcessor)() = nullptr;
};

struct AffordPluginTable {
  std::uint32_t abiVersion;   ///< AFFORD_PLUGIN_ABI_VERSION at build time
  const char* affordVersion;  ///< afford::version() at build time
  const char* moduleName;
  std::uint32_t count;
  const AffordPluginFactory* factories;
};

typedef const AffordPluginTable* (*AffordPluginEntry)();
}

namespace afford {

/// The version string plugins are checked against ("0.1.0").
const char* version();

/// A module could not be loaded; what() names the file and the reason.
class PluginError : public std::runtime_error {
 public:
  PluginError(std::filesystem::path file, const std::string& reason);
  const std::filesystem::path& file() const { return file_; }
  /// The reason alone, without the file.
  const std::string& reason() const { return reason_; }

 private:
  std::filesystem::path file_;
  std::string reason_;
};

/// Bounds on what a module may declare (see the file comment).
constexpr std::uint32_t kMaxPluginFactories = 256;
constexpr std::size_t kMaxPluginNameLength = 128;
constexpr std::size_t kMaxPluginTextLength = 4096;

/// Where a module comes from: built-in modules ship with Afford; user modules come from
/// AFFORD_PLUGIN_PATH and may not shadow a built-in name or live in a folder others can write.
enum class ModuleOrigin { BuiltIn, User };

/// A module that was refused, and why (the PluginError message).
struct RefusedModule {
  std::filesystem::path file;
  std::string reason;
};

/// Which modules are first loaded in a forked child process (see the file comment), and how
/// long the child may take.
struct ProbeSettings {
  bool userModules = true;
  /// Off by default: built-in modules ship with Afford, and a probe costs a fork and a second
  /// load of the module (docs/plugins.md gives the measured cost).
  bool builtInModules = false;
  /// Longer than any honest module takes to load; a child still loading then is killed.
  std::chrono::milliseconds timeout{10000};

  /// The defaults, with the timeout from AFFORD_PLUGIN_PROBE_TIMEOUT (seconds, > 0) when set.
  /// Throws std::invalid_argument naming the variable and its value when that is not a
  /// positive number of seconds.
  static ProbeSettings fromEnvironment();
};

struct PluginInfo {
  std::string name;
  AffordPluginKind kind = AFFORD_PLUGIN_PLANNER;
  std::string version;
  std::string description;
  std::filesystem::path file;
  ModuleOrigin origin = ModuleOrigin::User;
};

class PluginRegistry {
 public:
  PluginRegistry();
  ~PluginRegistry();
  PluginRegistry(const PluginRegistry&) = delete;
  PluginRegistry& operator=(const PluginRegistry&) = delete;

  /// AFFORD_PLUGIN_PATH's folders, then the built-in folders; existing folders only, without
  /// duplicates.
  static std::vector<std::filesystem::path> defaultSearchPath();
  /// <executable>/../lib/afford/plugins, then the install's plugin folder (existing ones).
  static std::vector<std::filesystem::path> builtInSearchPath();

  /// Loads one module. Throws PluginError (naming the file and the reason) when it is refused
  /// (see the file comment); nothing of a refused module is registered, and it is added to
  /// refused().
  void loadModule(const std::filesystem::path& file, ModuleOrigin origin = ModuleOrigin::User);
  /// Loads every "*.so" of the folders, in name order. Refused modules are reported in
  /// `errors` (one message each, naming the file) and skipped. Returns the number loaded.
  std::size_t loadFolders(const std::vector<std::filesystem::path>& folders,
                          std::vector<std::string>* errors = nullptr,
                          ModuleOrigin origin = ModuleOrigin::User);
  /// The built-in folders (builtInSearchPath) as ModuleOrigin::BuiltIn, then the other folders
  /// of defaultSearchPath as ModuleOrigin::User. The probe timeout is first taken from
  /// AFFORD_PLUGIN_PROBE_TIMEOUT when set; a value that is not a number of seconds in
  /// (0, 86400] is reported in `errors` and the timeout kept.
  std::size_t loadDefault(std::vector<std::string>* errors = nullptr);

  /// How later loads probe modules. Throws std::invalid_argument when the timeout is not
  /// positive.
  void setProbeSettings(const ProbeSettings& settings);
  const ProbeSettings& probeSettings() const { return probe_; }

  /// Every module refused so far, in the order tried.
  const std::vector<RefusedModule>& refused() const { return refused_; }

  std::vector<PluginInfo> planners() const;
  std::vector<PluginInfo> optimizers() const;
  std::vector<PluginInfo> postProcessors() const;
  bool hasPlanner(const std::string& name) const;

  /// Throws std::invalid_argument listing the known names when `name` is not loaded,
  /// PluginError when its factory returns no object.
  std::shared_ptr<Planner> createPlanner(const std::string& name) const;
  std::shared_ptr<Optimizer> createOptimizer(const std::string& name) const;
  std::shared_ptr<PostProcessor> createPostProcessor(const std::string& name) const;

 private:
  struct Module;
  struct Entry;
  void loadChecked(const std::filesystem::path& file, ModuleOrigin origin);
  std::vector<Entry> newEntries(const std::filesystem::path& file, ModuleOrigin origin,
                                const AffordPluginTable* table,
                                const std::shared_ptr<Module>& module,
                                const std::function<void(const std::string&)>& stage) const;
  std::vector<std::shared_ptr<Module>> modules_;
  std::vector<Entry> entries_;
  std::vector<RefusedModule> refused_;
  ProbeSettings probe_;
};

}  // namespace afford

/// Defines the entry point of a plugin module from a static array of AffordPluginFactory:
///   static const AffordPluginFactory factories[] = {{"mrrt", AFFORD_PLUGIN_PLANNER, ...}};
///   AFFORD_DEFINE_PLUGIN("afford-mrrt", factories)
#define AFFORD_DEFINE_PLUGIN(module_name, factory_array)                              \
  extern "C" __attribute__((visibility("default"))) const AffordPluginTable*          \
  afford_plugin_entry() {                                                             \
    static const AffordPluginTable table{                                             \
        AFFORD_PLUGIN_ABI_VERSION, AFFORD_VERSION_STRING, module_name,                \
        static_cast<std::uint32_t>(sizeof(factory_array) / sizeof(factory_array[0])), \
        factory_array};                                                               \
    return &table;                                                                    \
  }
