#include "plugin_validation.hpp"

#include <dlfcn.h>
#include <elf.h>
#include <link.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <sstream>

namespace afford::detail {
namespace {

struct ImageSearch {
  std::uintptr_t loadBias;
  const char* name;
  std::vector<std::pair<std::pair<std::uintptr_t, std::uintptr_t>, unsigned>> segments;
  bool found = false;
};

int collectSegments(dl_phdr_info* info, std::size_t, void* data) {
  auto* search = static_cast<ImageSearch*>(data);
  if (info->dlpi_addr != search->loadBias || !info->dlpi_name ||
      std::strcmp(info->dlpi_name, search->name) != 0)
    return 0;
  search->found = true;
  for (int k = 0; k < info->dlpi_phnum; ++k) {
    const ElfW(Phdr)& ph = info->dlpi_phdr[k];
    if (ph.p_type != PT_LOAD || !(ph.p_flags & PF_R)) continue;
    const std::uintptr_t begin = info->dlpi_addr + ph.p_vaddr;
    search->segments.push_back({{begin, begin + ph.p_memsz}, ph.p_flags});
  }
  return 1;
}

unsigned symbolType(const void* entry) {
  return ELF64_ST_TYPE(static_cast<const ElfW(Sym)*>(entry)->st_info);
}

std::string octalMode(mode_t mode) {
  std::ostringstream os;
  os << std::oct << (mode & 07777);
  return "0" + os.str();
}

// Whether `text` is well-formed UTF-8 (no overlong forms, surrogates or values above U+10FFFF).
bool validUtf8(std::string_view text) {
  std::size_t i = 0;
  while (i < text.size()) {
    const auto c = static_cast<unsigned char>(text[i]);
    std::size_t extra = 0;
    std::uint32_t value = 0;
    if (c < 0x80) {
      ++i;
      continue;
    } else if ((c & 0xe0) == 0xc0) {
      extra = 1, value = c & 0x1f;
    } else if ((c & 0xf0) == 0xe0) {
      extra = 2, value = c & 0x0f;
    } else if ((c & 0xf8) == 0xf0) {
      extra = 3, value = c & 0x07;
    } else {
      return false;
    }
    if (i + extra >= text.size()) return false;
    for (std::size_t k = 1; k <= extra; ++k) {
      const auto d = static_cast<unsigned char>(text[i + k]);
      if ((d & 0xc0) != 0x80) return false;
      value = (value << 6) | (d & 0x3f);
    }
    static const std::uint32_t smallest[] = {0, 0x80, 0x800, 0x10000};
    if (value < smallest[extra] || value > 0x10ffff || (value >= 0xd800 && value <= 0xdfff))
      return false;
    i += extra + 1;
  }
  return true;
}

}  // namespace

ModuleImage ModuleImage::of(void* handle, const std::filesystem::path& file) {
  link_map* map = nullptr;
  if (dlinfo(handle, RTLD_DI_LINKMAP, &map) != 0 || !map)
    throw PluginError(file, "is not known to the dynamic loader after opening it");
  ImageSearch search{map->l_addr, map->l_name, {}};
  dl_iterate_phdr(collectSegments, &search);
  if (!search.found || search.segments.empty())
    throw PluginError(file, "has no loaded segment the dynamic loader reports");
  ModuleImage image;
  for (const auto& [range, flags] : search.segments)
    image.segments_.push_back({range.first, range.second, (flags & PF_X) != 0});
  return image;
}

bool ModuleImage::holds(const void* p, std::size_t bytes, bool executable) const {
  const auto begin = reinterpret_cast<std::uintptr_t>(p);
  if (!p || begin + bytes < begin) return false;
  for (const Segment& s : segments_)
    if (begin >= s.begin && begin + bytes <= s.end && (!executable || s.executable)) return true;
  return false;
}

std::string ModuleImage::textProblem(const char* p, std::size_t maxLength) const {
  if (!p) return "is missing (a null pointer)";
  if (!holds(p, 1)) return "does not point into the module";
  std::size_t length = 0;
  // Byte by byte, each checked to lie in the image before it is read.
  while (true) {
    if (!holds(p + length, 1)) return "runs off the module's data without an end";
    if (p[length] == '\0') break;
    if (++length > maxLength) return "is longer than " + std::to_string(maxLength) + " bytes";
  }
  const std::string_view text(p, length);
  if (!validUtf8(text)) return "is not valid UTF-8";
  for (unsigned char c : text)
    if (c < 0x20 || c == 0x7f) return "holds a control character";
  return "";
}

void checkUserModuleFile(const std::filesystem::path& file) {
  const uid_t me = ::geteuid();
  const auto check = [&](const std::filesystem::path& path, const char* what) {
    struct stat st {};
    if (::stat(path.c_str(), &st) != 0)
      throw PluginError(file, std::string("cannot be opened: its ") + what + " " + path.string() +
                                  ": " + std::strerror(errno));
    if (st.st_mode & S_IWOTH)
      throw PluginError(file, std::string("was refused: its ") + what + " " + path.string() +
                                  " can be written by anyone (mode " + octalMode(st.st_mode) +
                                  "), so anyone could have put code in it; chmod o-w it");
    if (st.st_uid != me && st.st_uid != 0)
      throw PluginError(file, std::string("was refused: its ") + what + " " + path.string() +
                                  " is owned by user " + std::to_string(st.st_uid) +
                                  ", not by you (" + std::to_string(me) +
                                  ") or root; only load modules you or root installed");
  };
  check(file, "file");
  std::error_code ec;
  const auto folder = std::filesystem::absolute(file, ec).parent_path();
  check(folder.empty() ? std::filesystem::path(".") : folder, "folder");
}

void checkEntrySymbol(const ModuleImage& image, void* symbol, const std::filesystem::path& file) {
  Dl_info info{};
  void* symbolEntry = nullptr;
  if (dladdr1(symbol, &info, &symbolEntry, RTLD_DL_SYMENT) != 0 && symbolEntry &&
      symbolType(symbolEntry) != STT_FUNC && symbolType(symbolEntry) != STT_GNU_IFUNC)
    throw PluginError(file, "exports '" AFFORD_PLUGIN_ENTRY_SYMBOL
                            "' as data, not as a function; it is not an Afford plugin");
  if (!image.holds(symbol, 1, true))
    throw PluginError(file, "exports '" AFFORD_PLUGIN_ENTRY_SYMBOL
                            "' outside its code; it is not an Afford plugin");
}

const void* createFunctionOf(const AffordPluginFactory& f) {
  switch (f.kind) {
    case AFFORD_PLUGIN_PLANNER:
      return reinterpret_cast<const void*>(f.createPlanner);
    case AFFORD_PLUGIN_OPTIMIZER:
      return reinterpret_cast<const void*>(f.createOptimizer);
    case AFFORD_PLUGIN_POST_PROCESSOR:
      return reinterpret_cast<const void*>(f.createPostProcessor);
  }
  return nullptr;
}

void probeFactory(const AffordPluginFactory& f, const std::filesystem::path& file) {
  const std::string who = std::string("factory '") + f.name + "'";
  try {
    switch (f.kind) {
      case AFFORD_PLUGIN_PLANNER: {
        Planner* p = f.createPlanner();
        if (!p) throw PluginError(file, who + " returned no planner");
        delete p;
        return;
      }
      case AFFORD_PLUGIN_OPTIMIZER: {
        Optimizer* p = f.createOptimizer();
        if (!p) throw PluginError(file, who + " returned no optimizer");
        delete p;
        return;
      }
      case AFFORD_PLUGIN_POST_PROCESSOR: {
        PostProcessor* p = f.createPostProcessor();
        if (!p) throw PluginError(file, who + " returned no post-processor");
        delete p;
        return;
      }
    }
  } catch (const PluginError&) {
    throw;
  } catch (const std::exception& e) {
    throw PluginError(file, who + " threw: " + e.what());
  } catch (...) {
    throw PluginError(file, who + " threw an exception that is not a std::exception");
  }
  throw PluginError(file, who + " has an unknown kind");
}

void checkPluginTable(const ModuleImage& image, const AffordPluginTable* table,
                      const std::filesystem::path& file) {
  if (!table) throw PluginError(file, "its entry point returned no table");
  if (!image.holds(table, sizeof(AffordPluginTable)))
    throw PluginError(file,
                      "its entry point returned a pointer outside the module, not its plugin "
                      "table (a corrupt module or one built for something else)");
  if (table->abiVersion != AFFORD_PLUGIN_ABI_VERSION)
    throw PluginError(file, "was built for plugin ABI " + std::to_string(table->abiVersion) +
                                ", this Afford uses ABI " +
                                std::to_string(AFFORD_PLUGIN_ABI_VERSION) + "; rebuild it");
  if (const std::string problem = image.textProblem(table->affordVersion, kMaxPluginNameLength);
      !problem.empty())
    throw PluginError(file, "its Afford version string " + problem);
  if (std::string(table->affordVersion) != version())
    throw PluginError(file, std::string("was built against Afford ") + table->affordVersion +
                                ", this is Afford " + version() + "; rebuild it");
  if (table->moduleName)
    if (const std::string problem = image.textProblem(table->moduleName, kMaxPluginNameLength);
        !problem.empty())
      throw PluginError(file, "its module name " + problem);
  if (table->count == 0 || !table->factories) throw PluginError(file, "declares no factory");
  if (table->count > kMaxPluginFactories)
    throw PluginError(file, "declares " + std::to_string(table->count) + " factories, more than " +
                                std::to_string(kMaxPluginFactories));
  if (!image.holds(table->factories, sizeof(AffordPluginFactory) * table->count))
    throw PluginError(file, "declares " + std::to_string(table->count) +
                                " factories but its factory array does not hold that many "
                                "inside the module");
  for (std::uint32_t i = 0; i < table->count; ++i) {
    const AffordPluginFactory& f = table->factories[i];
    const std::string which = "factory " + std::to_string(i);
    if (const std::string problem = image.textProblem(f.name, kMaxPluginNameLength);
        !problem.empty())
      throw PluginError(file, which + ": its name " + problem);
    if (!*f.name) throw PluginError(file, which + " has no name");
    const std::string who = std::string("factory '") + f.name + "'";
    for (const auto& [text, what] :
         {std::pair{f.version, "version"}, std::pair{f.description, "description"}})
      if (text)
        if (const std::string problem = image.textProblem(text, kMaxPluginTextLength);
            !problem.empty())
          throw PluginError(file, who + ": its " + what + " " + problem);
    const void* create = createFunctionOf(f);
    if (!create)
      throw PluginError(file, who + " has an unknown kind (" + std::to_string(f.kind) +
                                  ") or no create function");
    if (!image.holds(create, 1, true))
      throw PluginError(file, who + ": its create function is not in the module's code");
  }
}

}  // namespace afford::detail
