// Test fixture modules that the registry must refuse. Which one is built is chosen by
// AFFORD_BAD_PLUGIN_KIND: 1 wrong ABI, 2 wrong Afford version, 3 no entry point, 4 a name
// already declared by the straight planner module; modules that lie about what they return:
// 5 an entry symbol that is data, 6 an entry returning a pointer that is no table, 7 a factory
// count beyond the bound, 8 a factory returning no planner, 9 a name that is not UTF-8,
// 10 a name shadowing the built-in planner "mrrt", 11 a count larger than its table.
#include "afford/planning/plugin.hpp"

namespace {
afford::Planner* create() {
  return nullptr;
}
#if AFFORD_BAD_PLUGIN_KIND == 4
#define AFFORD_BAD_NAME "test-straight"
#elif AFFORD_BAD_PLUGIN_KIND == 9
#define AFFORD_BAD_NAME "test-\xff\xfe-bad"
#elif AFFORD_BAD_PLUGIN_KIND == 10
#define AFFORD_BAD_NAME "mrrt"
#else
#define AFFORD_BAD_NAME "test-bad"
#endif
const AffordPluginFactory factories[] = {
    {AFFORD_BAD_NAME, AFFORD_PLUGIN_PLANNER, "1.0", "refused", &create, nullptr}};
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
#elif AFFORD_BAD_PLUGIN_KIND == 5
// Calling this "entry point" would execute the table's bytes.
extern "C" __attribute__((visibility("default"))) const AffordPluginTable afford_plugin_entry{
    AFFORD_PLUGIN_ABI_VERSION, AFFORD_VERSION_STRING, "entry-is-data", 1, factories};
#elif AFFORD_BAD_PLUGIN_KIND == 6
extern "C" __attribute__((visibility("default"))) const AffordPluginTable* afford_plugin_entry() {
  // An address no module maps: what an entry built for another table type might return.
  return reinterpret_cast<const AffordPluginTable*>(std::uintptr_t(0x10));
}
#elif AFFORD_BAD_PLUGIN_KIND == 7
extern "C" __attribute__((visibility("default"))) const AffordPluginTable* afford_plugin_entry() {
  static const AffordPluginTable table{AFFORD_PLUGIN_ABI_VERSION, AFFORD_VERSION_STRING,
                                       "count-overflow", 0x7fffffffu, factories};
  return &table;
}
#elif AFFORD_BAD_PLUGIN_KIND == 11
extern "C" __attribute__((visibility("default"))) const AffordPluginTable* afford_plugin_entry() {
  static const AffordPluginTable table{AFFORD_PLUGIN_ABI_VERSION, AFFORD_VERSION_STRING,
                                       "short-table", 250, factories};
  return &table;
}
#else
AFFORD_DEFINE_PLUGIN("bad", factories)
#endif
