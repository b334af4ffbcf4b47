// Test fixture modules that crash or hang while loading, which the registry must refuse in its
// probe's child process while the process loading them goes on. AFFORD_CRASHING_PLUGIN_KIND
// chooses: 1 a segmentation fault in a static constructor, 2 abort() in the entry point, 3 a
// factory that never returns.
#include <unistd.h>

#include <cstdint>
#include <cstdlib>

#include "afford/planning/plugin.hpp"

namespace {

#if AFFORD_CRASHING_PLUGIN_KIND == 3
afford::Planner* create() {
  for (;;) ::pause();
}
#define AFFORD_CRASHING_NAME "test-hang"
#else
afford::Planner* create() {
  return nullptr;
}
#define AFFORD_CRASHING_NAME "test-crash"
#endif

const AffordPluginFactory factories[] = {{AFFORD_CRASHING_NAME, AFFORD_PLUGIN_PLANNER, "1.0",
                                          "crashes while loading", &create, nullptr}};

#if AFFORD_CRASHING_PLUGIN_KIND == 1
// Read at run time, so the compiler cannot see the store goes to address 0 (it would turn a
// provable null store into a trap instruction, SIGILL).
volatile std::uintptr_t nowhere = 0;
struct CrashesWhenConstructed {
  // A real SIGSEGV also in sanitizer builds: UBSan would report the null store and exit first,
  // which is not the crash the registry's tests expect (docs/sanitizers.md).
  __attribute__((no_sanitize("undefined"))) CrashesWhenConstructed() {
    *reinterpret_cast<volatile int*>(nowhere) = 1;
  }
} crashes;
#endif

}  // namespace

#if AFFORD_CRASHING_PLUGIN_KIND == 2
extern "C" __attribute__((visibility("default"))) const AffordPluginTable* afford_plugin_entry() {
  std::abort();
}
#else
AFFORD_DEFINE_PLUGIN("crashing", factories)
#endif
