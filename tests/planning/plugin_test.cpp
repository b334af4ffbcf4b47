// The plugin registry against real modules: the straight-planner fixture and modules it must
// refuse (wrong ABI, wrong Afford version, no entry point, duplicate name).
#include <gtest/gtest.h>

#include <cstdlib>

#include "afford/planning/plugin.hpp"

namespace afford {
namespace {

const std::filesystem::path kFixtures = AFFORD_TEST_PLUGIN_DIR;

std::string refusal(PluginRegistry& r, const std::string& file) {
  try {
    r.loadModule(kFixtures / file);
  } catch (const PluginError& e) {
    EXPECT_EQ(e.file(), kFixtures / file);
    return e.what();
  }
  return "";
}

TEST(PluginRegistry, LoadsAModuleAndCreatesItsPlanner) {
  PluginRegistry r;
  r.loadModule(kFixtures / "afford-test-straight.so");
  ASSERT_EQ(r.planners().size(), 1u);
  EXPECT_EQ(r.planners()[0].name, "test-straight");
  EXPECT_EQ(r.planners()[0].file, kFixtures / "afford-test-straight.so");
  EXPECT_TRUE(r.hasPlanner("test-straight"));
  const auto p = r.createPlanner("test-straight");
  ASSERT_TRUE(p);
  EXPECT_EQ(p->specs().name, "test-straight");
  EXPECT_TRUE(p->parameters().has("validation_step"));
}

TEST(PluginRegistry, RefusesBadModulesNamingTheFile) {
  PluginRegistry r;
  r.loadModule(kFixtures / "afford-test-straight.so");
  std::string m = refusal(r, "afford-test-wrong-abi.so");
  EXPECT_NE(m.find("afford-test-wrong-abi.so"), std::string::npos) << m;
  EXPECT_NE(m.find("ABI"), std::string::npos) << m;
  m = refusal(r, "afford-test-wrong-version.so");
  EXPECT_NE(m.find("0.0.0-other"), std::string::npos) << m;
  m = refusal(r, "afford-test-no-entry.so");
  EXPECT_NE(m.find("afford_plugin_entry"), std::string::npos) << m;
  m = refusal(r, "afford-test-duplicate.so");
  EXPECT_NE(m.find("test-straight"), std::string::npos) << m;
  EXPECT_NE(m.find("already loaded"), std::string::npos) << m;
  m = refusal(r, "no-such-module.so");
  EXPECT_NE(m.find("cannot be opened"), std::string::npos) << m;
  // Nothing of a refused module was registered.
  EXPECT_EQ(r.planners().size(), 1u);
}

TEST(PluginRegistry, LoadFoldersReportsRefusalsAndGoesOn) {
  PluginRegistry r;
  std::vector<std::string> errors;
  const std::size_t loaded = r.loadFolders({kFixtures}, &errors);
  // Modules load in name order: the duplicate ("afford-test-duplicate") comes first and wins
  // the name; the straight planner is then refused as the duplicate.
  EXPECT_EQ(loaded, 1u);
  EXPECT_EQ(errors.size(), 4u);
  for (const auto& e : errors) EXPECT_NE(e.find(kFixtures.string()), std::string::npos) << e;
}

TEST(PluginRegistry, UnknownNameListsTheLoadedOnes) {
  PluginRegistry r;
  r.loadModule(kFixtures / "afford-test-straight.so");
  try {
    r.createPlanner("nope");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("test-straight"), std::string::npos) << e.what();
  }
  EXPECT_THROW(r.createOptimizer("nope"), std::invalid_argument);
}

TEST(PluginRegistry, SearchPathStartsWithTheEnvironmentVariable) {
  ::setenv("AFFORD_PLUGIN_PATH", (kFixtures.string() + ":/nonexistent").c_str(), 1);
  const auto path = PluginRegistry::defaultSearchPath();
  ::unsetenv("AFFORD_PLUGIN_PATH");
  ASSERT_FALSE(path.empty());
  EXPECT_EQ(path.front(), std::filesystem::weakly_canonical(kFixtures));
  for (const auto& p : path) EXPECT_NE(p, "/nonexistent");
}

TEST(PluginRegistry, CreatedPlannersKeepTheirModuleLoaded) {
  std::shared_ptr<Planner> planner;
  {
    PluginRegistry r;
    r.loadModule(kFixtures / "afford-test-straight.so");
    planner = r.createPlanner("test-straight");
  }
  // The registry is gone; the planner's code must still be there.
  EXPECT_EQ(planner->specs().name, "test-straight");
  planner.reset();
}

}  // namespace
}  // namespace afford
