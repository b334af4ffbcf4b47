// Test fixture modules that the registry must refuse. Which one is built is chosen by
// AFFORD_BAD_PLUGIN_KIND: 1 wrong ABI, 2 wrong Afford version, 3 no entry point, 4 a name
// already declared by the straight planner module.
#include "afford/planning/plugin.hpp"

namespace {
afford::Planner* create() {
  return nullptr;
}
const AffordPluginFactory factories[] = {
    {AFFORD_BAD_PLUGIN_KIND == 4 ? "test-straight" : "test-bad", AFFORD_PLUGIN_PLANNER, "1.0",
     "refused", &create, nullptr}};
}  // namespace

#if AFFORD_BAD_PLUGIN_KIND == 1
extern "C" __attribute__((visibility("default"))) const AffordPluginTable* afford_plugin_entry() {
  static const AffordPluginTable table{AFFORD_PLUGIN_ABI_VERSION + 100, AFFORD_VERSION_STRING,
                                       "wrong-abi", 1, factories};
  return &table;
}
#elif AFFORD_BAD_PLUGIN_KIND == 2
extern "C" __attribute__((visibility("default"))) const AffordPluginTable* afford_plugin_entry() {
  static const AffordPluginTable table{AFFORD_PLUGIN_ABI_VERSION, "0.0.0-other", "wrong-version", 1,
                                       factories};
  return &table;
}
#elif AFFORD_BAD_PLUGIN_KIND == 3
extern "C" __attribute__((visibility("default"))) int not_an_afford_plugin() {
  return static_cast<int>(sizeof(factories));
}
#else
AFFORD_DEFINE_PLUGIN("duplicate", factories)
#endif
