#include "afford/planning/plugin.hpp"

#include <dlfcn.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <sstream>
#include <string_view>

#include "afford/planning/portfolio.hpp"
#include "plugin_probe.hpp"
#include "plugin_validation.hpp"

namespace afford {

const char* version() {
  return AFFORD_VERSION_STRING;
}

PluginError::PluginError(std::filesystem::path file, const std::string& reason)
    : std::runtime_error("plugin " + file.string() + ": " + reason),
      file_(std::move(file)),
      reason_(reason) {}

ProbeSettings ProbeSettings::fromEnvironment() {
  ProbeSettings settings;
  const char* env = std::getenv("AFFORD_PLUGIN_PROBE_TIMEOUT");
  if (!env || !*env) return settings;
  char* end = nullptr;
  errno = 0;
  const double s = std::strtod(env, &end);
  if (errno != 0 || end == env || *end != '\0' || !(s > 0.0) || s > 86400.0)
    throw std::invalid_argument(std::string("AFFORD_PLUGIN_PROBE_TIMEOUT is '") + env +
                                "'; give the seconds a module may take to load, a number in "
                                "(0, 86400]");
  settings.timeout = std::max(std::chrono::milliseconds(1),
                              std::chrono::milliseconds(static_cast<long long>(s * 1000.0)));
  return settings;
}

struct PluginRegistry::Module {
  std::filesystem::path file;
  void* handle = nullptr;
  ~Module() {
    if (handle) dlclose(handle);
  }
};

struct PluginRegistry::Entry {
  PluginInfo info;
  const AffordPluginFactory* factory = nullptr;
  std::shared_ptr<Module> module;
  ModuleOrigin origin = ModuleOrigin::User;
};

PluginRegistry::PluginRegistry() = default;
PluginRegistry::~PluginRegistry() = default;

void PluginRegistry::setProbeSettings(const ProbeSettings& settings) {
  if (settings.timeout.count() <= 0)
    throw std::invalid_argument("plugin probe timeout of " +
                                std::to_string(settings.timeout.count()) +
                                " ms; give a positive time");
  probe_ = settings;
}

namespace {
void addFolder(std::vector<std::filesystem::path>& out, const std::filesystem::path& p) {
  std::error_code ec;
  if (p.empty() || !std::filesystem::is_directory(p, ec)) return;
  const auto c = std::filesystem::weakly_canonical(p, ec);
  if (std::find(out.begin(), out.end(), c) == out.end()) out.push_back(c);
}
}  // namespace

std::vector<std::filesystem::path> PluginRegistry::builtInSearchPath() {
  std::vector<std::filesystem::path> out;
  std::error_code ec;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) addFolder(out, exe.parent_path() / ".." / "lib" / "afford" / "plugins");
  addFolder(out, AFFORD_INSTALL_PLUGIN_DIR);
  return out;
}

std::vector<std::filesystem::path> PluginRegistry::defaultSearchPath() {
  std::vector<std::filesystem::path> out;
  if (const char* env = std::getenv("AFFORD_PLUGIN_PATH"); env && *env) {
    std::stringstream ss(env);
    std::string dir;
    while (std::getline(ss, dir, ':')) addFolder(out, dir);
  }
  for (const auto& p : builtInSearchPath()) addFolder(out, p);
  return out;
}

void PluginRegistry::loadModule(const std::filesystem::path& file, ModuleOrigin origin) {
  try {
    loadChecked(file, origin);
  } catch (const PluginError& e) {
    refused_.push_back({file, e.what()});
    throw;
  }
}

namespace {
// Opens `file` into `handle` and returns its checked table, naming each step to `stage` first.
const AffordPluginTable* openModule(const std::filesystem::path& file, void*& handle,
                                    const detail::LoadStage& stage) {
  stage("static constructors");
  // RTLD_LOCAL: a plugin's own symbols stay private; afford_core is shared by NEEDED.
  handle = dlopen(file.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!handle) {
    const char* err = dlerror();
    throw PluginError(file, std::string("cannot be opened: ") + (err ? err : "unknown error"));
  }
  dlerror();
  void* symbol = dlsym(handle, AFFORD_PLUGIN_ENTRY_SYMBOL);
  if (!symbol)
    throw PluginError(file, "has no symbol '" AFFORD_PLUGIN_ENTRY_SYMBOL
                            "': it is not an Afford plugin (see docs/plugins.md)");
  const detail::ModuleImage image = detail::ModuleImage::of(handle, file);
  detail::checkEntrySymbol(image, symbol, file);
  stage("entry point");
  const AffordPluginTable* table = reinterpret_cast<AffordPluginEntry>(symbol)();
  detail::checkPluginTable(image, table, file);
  return table;
}

}  // namespace

std::vector<PluginRegistry::Entry> PluginRegistry::newEntries(
    const std::filesystem::path& file, ModuleOrigin origin, const AffordPluginTable* table,
    const std::shared_ptr<Module>& module,
    const std::function<void(const std::string&)>& stage) const {
  std::vector<Entry> added;
  for (std::uint32_t i = 0; i < table->count; ++i) {
    const AffordPluginFactory& f = table->factories[i];
    auto clash = [&](const Entry& e) { return e.info.name == f.name && e.info.kind == f.kind; };
    if (auto it = std::find_if(entries_.begin(), entries_.end(), clash); it != entries_.end()) {
      if (origin == ModuleOrigin::User && it->origin == ModuleOrigin::BuiltIn)
        throw PluginError(file, std::string("declares '") + f.name +
                                    "', which would shadow the built-in plugin of that name (" +
                                    it->info.file.string() + "); rename it");
      throw PluginError(file, std::string("declares '") + f.name + "', already loaded from " +
                                  it->info.file.string());
    }
    if (f.kind == AFFORD_PLUGIN_PLANNER &&
        (std::string_view(f.name) == kPortfolioAuto ||
         std::string_view(f.name).find(',') != std::string_view::npos))
      throw PluginError(file, std::string("declares planner '") + f.name +
                                  "': 'auto' and names with commas are planner portfolios "
                                  "(docs/planner.md); rename it");
    if (std::find_if(added.begin(), added.end(), clash) != added.end())
      throw PluginError(file, std::string("declares '") + f.name + "' twice");
    stage(std::string("factory '") + f.name + "'");
    detail::probeFactory(f, file);
    Entry e;
    e.info = {f.name, f.kind, f.version ? f.version : "", f.description ? f.description : "",
              file,   origin};
    e.factory = &f;
    e.module = module;
    e.origin = origin;
    added.push_back(std::move(e));
  }
  return added;
}

void PluginRegistry::loadChecked(const std::filesystem::path& file, ModuleOrigin origin) {
  // Before dlopen: opening runs the module's constructors.
  if (origin == ModuleOrigin::User) detail::checkUserModuleFile(file);
  const auto open = [&](const detail::LoadStage& stage) {
    auto module = std::make_shared<Module>();
    module->file = file;
    const AffordPluginTable* table = openModule(file, module->handle, stage);
    return std::pair{module, newEntries(file, origin, table, module, stage)};
  };
  // The child does all the parent does below, then closes the module so that its static
  // destructors run too.
  if (origin == ModuleOrigin::User ? probe_.userModules : probe_.builtInModules)
    detail::probeInChild(file, probe_.timeout, [&](const detail::LoadStage& stage) {
      auto opened = open(stage);
      opened.second.clear();
      stage("static destructors");
      opened.first.reset();
    });
  auto [module, added] = open([](const std::string&) {});
  for (auto& e : added) entries_.push_back(std::move(e));
  modules_.push_back(std::move(module));
}

std::size_t PluginRegistry::loadFolders(const std::vector<std::filesystem::path>& folders,
                                        std::vector<std::string>* errors, ModuleOrigin origin) {
  std::size_t loaded = 0;
  for (const auto& dir : folders) {
    std::error_code ec;
    std::vector<std::filesystem::path> files;
    for (const auto& e : std::filesystem::directory_iterator(dir, ec))
      if (e.is_regular_file() && e.path().extension() == ".so") files.push_back(e.path());
    std::sort(files.begin(), files.end());
    for (const auto& f : files) {
      try {
        loadModule(f, origin);
        ++loaded;
      } catch (const PluginError& e) {
        if (errors) errors->push_back(e.what());
      }
    }
  }
  return loaded;
}

std::size_t PluginRegistry::loadDefault(std::vector<std::string>* errors) {
  try {
    probe_.timeout = ProbeSettings::fromEnvironment().timeout;
  } catch (const std::invalid_argument& e) {
    // A warning, not a refusal to load anything: the default limit still protects this process.
    if (errors)
      errors->push_back(std::string(e.what()) + "; using " + detail::secondsText(probe_.timeout) +
                        " s");
  }
  const auto builtIn = builtInSearchPath();
  std::size_t loaded = loadFolders(builtIn, errors, ModuleOrigin::BuiltIn);
  std::vector<std::filesystem::path> user;
  for (const auto& folder : defaultSearchPath())
    if (std::find(builtIn.begin(), builtIn.end(), folder) == builtIn.end()) user.push_back(folder);
  return loaded + loadFolders(user, errors, ModuleOrigin::User);
}

namespace {
template <class Entries>
std::vector<PluginInfo> infosOf(const Entries& entries, AffordPluginKind kind) {
  std::vector<PluginInfo> out;
  for (const auto& e : entries)
    if (e.info.kind == kind) out.push_back(e.info);
  return out;
}

template <class Entries>
std::string knownNames(const Entries& entries, AffordPluginKind kind) {
  std::string s;
  for (const auto& e : entries)
    if (e.info.kind == kind) s += (s.empty() ? "" : ", ") + e.info.name;
  return s.empty() ? "none loaded: check AFFORD_PLUGIN_PATH" : s;
}
}  // namespace

std::vector<PluginInfo> PluginRegistry::planners() const {
  return infosOf(entries_, AFFORD_PLUGIN_PLANNER);
}
std::vector<PluginInfo> PluginRegistry::optimizers() const {
  return infosOf(entries_, AFFORD_PLUGIN_OPTIMIZER);
}
std::vector<PluginInfo> PluginRegistry::postProcessors() const {
  return infosOf(entries_, AFFORD_PLUGIN_POST_PROCESSOR);
}

bool PluginRegistry::hasPlanner(const std::string& name) const {
  for (const auto& e : entries_)
    if (e.info.kind == AFFORD_PLUGIN_PLANNER && e.info.name == name) return true;
  return false;
}

std::shared_ptr<Planner> PluginRegistry::createPlanner(const std::string& name) const {
  for (const auto& e : entries_) {
    if (e.info.kind != AFFORD_PLUGIN_PLANNER || e.info.name != name) continue;
    auto module = e.module;
    Planner* created = e.factory->createPlanner();
    if (!created) throw PluginError(e.info.file, "factory '" + name + "' returned no planner");
    // The deleter keeps the module loaded while the object lives (its vtable is there).
    return std::shared_ptr<Planner>(created, [module](Planner* p) { delete p; });
  }
  throw std::invalid_argument("no planner named '" + name +
                              "' (known: " + knownNames(entries_, AFFORD_PLUGIN_PLANNER) + ")");
}

std::shared_ptr<Optimizer> PluginRegistry::createOptimizer(const std::string& name) const {
  for (const auto& e : entries_) {
    if (e.info.kind != AFFORD_PLUGIN_OPTIMIZER || e.info.name != name) continue;
    auto module = e.module;
    Optimizer* created = e.factory->createOptimizer();
    if (!created) throw PluginError(e.info.file, "factory '" + name + "' returned no optimizer");
    return std::shared_ptr<Optimizer>(created, [module](Optimizer* p) { delete p; });
  }
  throw std::invalid_argument("no optimizer named '" + name +
                              "' (known: " + knownNames(entries_, AFFORD_PLUGIN_OPTIMIZER) + ")");
}

std::shared_ptr<PostProcessor> PluginRegistry::createPostProcessor(const std::string& name) const {
  for (const auto& e : entries_) {
    if (e.info.kind != AFFORD_PLUGIN_POST_PROCESSOR || e.info.name != name) continue;
    auto module = e.module;
    return std::shared_ptr<PostProcessor>(e.factory->createPostProcessor(),
                                          [module](PostProcessor* p) { delete p; });
  }
  throw std::invalid_argument("no post-processor named '" + name + "' (known: " +
                              knownNames(entries_, AFFORD_PLUGIN_POST_PROCESSOR) + ")");
}

}  // namespace afford
