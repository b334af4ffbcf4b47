// The plugin registry against real modules: the straight-planner fixture and modules it must
// refuse (wrong ABI, wrong Afford version, no entry point, duplicate name, lying tables,
// a shadowed built-in name, files others can write, modules that crash or hang while loading).
#include <gtest/gtest.h>

#include <unistd.h>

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
  // Every fixture but the straight planner is refused (the duplicate, loaded first in name
  // order, is refused for its factory returning no planner), and only costs itself.
  EXPECT_EQ(loaded, 1u);
  EXPECT_EQ(errors.size(), 11u);
  for (const auto& e : errors) EXPECT_NE(e.find(kFixtures.string()), std::string::npos) << e;
  EXPECT_TRUE(r.hasPlanner("test-straight"));
  ASSERT_EQ(r.refused().size(), errors.size());
  for (std::size_t k = 0; k < errors.size(); ++k) EXPECT_EQ(r.refused()[k].reason, errors[k]);
}

// Modules that lie about what they return: each refused with its reason, no crash, and a good
// module loaded after them still works.
TEST(PluginRegistry, RefusesEveryLyingModuleWithItsReason) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"afford-test-entry-is-data.so", "as data, not as a function"},
      {"afford-test-wrong-table.so", "pointer outside the module"},
      {"afford-test-count-overflow.so", "more than 256"},
      {"afford-test-short-table.so", "does not hold that many"},
      {"afford-test-null-factory.so", "returned no planner"},
      {"afford-test-bad-name.so", "not valid UTF-8"},
  };
  PluginRegistry r;
  for (const auto& [file, reason] : cases) {
    const std::string m = refusal(r, file);
    EXPECT_NE(m.find(reason), std::string::npos) << file << ": " << m;
    EXPECT_NE(m.find(file), std::string::npos) << m;
  }
  EXPECT_TRUE(r.planners().empty());
  EXPECT_EQ(r.refused().size(), cases.size());
  r.loadModule(kFixtures / "afford-test-straight.so");
  EXPECT_EQ(r.createPlanner("test-straight")->specs().name, "test-straight");
}

TEST(PluginRegistry, AUserModuleMayNotShadowABuiltInPlugin) {
  PluginRegistry r;
  r.loadModule(std::filesystem::path(AFFORD_BUILD_PLUGIN_DIR) / "afford-mrrt.so",
               ModuleOrigin::BuiltIn);
  ASSERT_TRUE(r.hasPlanner("mrrt"));
  const std::string m = refusal(r, "afford-test-shadow.so");
  EXPECT_NE(m.find("shadow the built-in plugin"), std::string::npos) << m;
  EXPECT_NE(m.find("afford-mrrt.so"), std::string::npos) << m;
  EXPECT_TRUE(r.createPlanner("mrrt"));
}

// A user module others could have changed is refused before dlopen runs its constructors.
TEST(PluginRegistry, RefusesUserModulesOthersCanWrite) {
  namespace fs = std::filesystem;
  const fs::path dir =
      fs::temp_directory_path() / ("afford_plugin_permissions-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path module = dir / "afford-test-straight.so";
  fs::copy_file(kFixtures / "afford-test-straight.so", module);
  const auto refusedFor = [&](const char* what) {
    PluginRegistry r;
    std::vector<std::string> errors;
    EXPECT_EQ(r.loadFolders({dir}, &errors), 0u) << what;
    return errors.empty() ? std::string() : errors.front();
  };
  fs::permissions(dir, fs::perms(0777));
  std::string m = refusedFor("world-writable folder");
  EXPECT_NE(m.find("folder"), std::string::npos) << m;
  EXPECT_NE(m.find("can be written by anyone"), std::string::npos) << m;
  fs::permissions(dir, fs::perms(0755));
  fs::permissions(module, fs::perms(0666));
  m = refusedFor("world-writable file");
  EXPECT_NE(m.find("file"), std::string::npos) << m;
  EXPECT_NE(m.find("0666"), std::string::npos) << m;
  fs::permissions(module, fs::perms(0755));
  if (::geteuid() == 0) {
    ASSERT_EQ(::chown(module.c_str(), 65534, 65534), 0);
    m = refusedFor("foreign owner");
    EXPECT_NE(m.find("owned by user 65534"), std::string::npos) << m;
    ASSERT_EQ(::chown(module.c_str(), 0, 0), 0);
  }
  PluginRegistry r;
  EXPECT_EQ(r.loadFolders({dir}), 1u);
  // Built-in modules are not held to it: they come with Afford.
  fs::permissions(module, fs::perms(0777));
  PluginRegistry builtIn;
  EXPECT_EQ(builtIn.loadFolders({dir}, nullptr, ModuleOrigin::BuiltIn), 1u);
  fs::remove_all(dir);
}

// Modules that crash or hang while loading are refused in the probe's child process, each
// naming how and where, and this process goes on loading the others.
TEST(PluginRegistry, AModuleThatCrashesOrHangsWhileLoadingCostsOnlyItself) {
  const std::filesystem::path crashing = AFFORD_CRASHING_PLUGIN_DIR;
  PluginRegistry r;
  ProbeSettings probe;
  probe.timeout = std::chrono::milliseconds(500);
  r.setProbeSettings(probe);
  std::vector<std::string> errors;
  EXPECT_EQ(r.loadFolders({crashing, kFixtures}, &errors), 1u);
  const std::vector<std::pair<std::string, std::string>> expected = {
      {"afford-test-abort-entry.so",
       "refused: crashed with SIGABRT (Aborted) while loading "
       "(entry point)"},
      {"afford-test-hang-factory.so",
       "refused: did not finish loading within 0.5 s (hung in factory 'test-hang'); it was "
       "killed (AFFORD_PLUGIN_PROBE_TIMEOUT sets the limit in seconds)"},
      {"afford-test-segfault-constructor.so",
       "refused: crashed with SIGSEGV (Segmentation fault) while loading (static constructors)"},
  };
  ASSERT_GE(r.refused().size(), expected.size());
  for (std::size_t k = 0; k < expected.size(); ++k) {
    EXPECT_EQ(r.refused()[k].file, crashing / expected[k].first);
    EXPECT_EQ(r.refused()[k].reason,
              "plugin " + (crashing / expected[k].first).string() + ": " + expected[k].second);
  }
  EXPECT_TRUE(r.hasPlanner("test-straight"));
  EXPECT_FALSE(r.hasPlanner("test-crash") || r.hasPlanner("test-hang"));
  EXPECT_EQ(r.createPlanner("test-straight")->specs().name, "test-straight");
}

// The probe's child reports the same refusal the registry gives when it loads the module
// itself, and a built-in module may be probed too.
TEST(PluginRegistry, TheProbeGivesTheRefusalOfTheModuleItself) {
  PluginRegistry probed, unprobed;
  ProbeSettings off;
  off.userModules = false;
  unprobed.setProbeSettings(off);
  for (const char* file : {"afford-test-null-factory.so", "afford-test-short-table.so"})
    EXPECT_EQ(refusal(probed, file), refusal(unprobed, file)) << file;
  ProbeSettings all;
  all.builtInModules = true;
  PluginRegistry builtIn;
  builtIn.setProbeSettings(all);
  builtIn.loadModule(std::filesystem::path(AFFORD_BUILD_PLUGIN_DIR) / "afford-mrrt.so",
                     ModuleOrigin::BuiltIn);
  EXPECT_TRUE(builtIn.createPlanner("mrrt"));
  ProbeSettings none;
  none.timeout = std::chrono::milliseconds(0);
  EXPECT_THROW(builtIn.setProbeSettings(none), std::invalid_argument);
}

TEST(PluginRegistry, TheProbeTimeoutComesFromTheEnvironment) {
  ::setenv("AFFORD_PLUGIN_PROBE_TIMEOUT", "2.5", 1);
  EXPECT_EQ(ProbeSettings::fromEnvironment().timeout, std::chrono::milliseconds(2500));
  for (const char* bad : {"0", "-1", "soon", "1e9", "3s"}) {
    ::setenv("AFFORD_PLUGIN_PROBE_TIMEOUT", bad, 1);
    try {
      ProbeSettings::fromEnvironment();
      ADD_FAILURE() << bad;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(std::string("'") + bad + "'"), std::string::npos)
          << e.what();
    }
  }
  ::unsetenv("AFFORD_PLUGIN_PROBE_TIMEOUT");
  EXPECT_EQ(ProbeSettings::fromEnvironment().timeout, ProbeSettings{}.timeout);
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
