// The real `afford` with user modules that crash or hang while loading (the fixtures of
// tests/crashing-plugins): `afford plugins` and `afford solve` still work, and name each
// refused module with how it failed.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <set>
#include <string>

#include "cli_runner.hpp"

namespace afford {
namespace {

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// One second is far beyond what loading a fixture takes, and bounds the hanging one.
const std::string kEnvironment = std::string("AFFORD_PLUGIN_PATH=") + AFFORD_CRASHING_PLUGIN_DIR +
                                 ":" + AFFORD_TEST_PLUGIN_DIR + " AFFORD_PLUGIN_PROBE_TIMEOUT=1 ";

// The reasons `afford plugins` gives for the three fixtures, by file.
const std::pair<const char*, const char*> kReasons[] = {
    {"afford-test-segfault-constructor.so:",
     "refused: crashed with SIGSEGV (Segmentation fault) while loading (static constructors)"},
    {"afford-test-abort-entry.so:",
     "refused: crashed with SIGABRT (Aborted) while loading "
     "(entry point)"},
    {"afford-test-hang-factory.so:",
     "refused: did not finish loading within 1 s (hung in factory 'test-hang')"},
};

TEST(PluginIsolationCli, PluginsNamesModulesThatCrashOrHangAndListsTheRest) {
  test::CliRun r = test::runCommand(kEnvironment + AFFORD_CLI + " plugins 2>&1");
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_TRUE(contains(r.out, "Refused modules")) << r.out;
  for (const auto& [file, reason] : kReasons)
    EXPECT_TRUE(contains(r.out, std::string(file) + " " + reason)) << file << "\n" << r.out;
  r = test::runCommand(kEnvironment + AFFORD_CLI + " plugins --json 2>/dev/null");
  ASSERT_EQ(r.status, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  std::set<std::string> planners, refused;
  for (const auto& p : j["planners"]) planners.insert(p["name"]);
  for (const auto& m : j["refused"]) refused.insert(std::string(m["reason"]));
  // The built-in planner and the good user module are there; none of the crashing ones.
  EXPECT_TRUE(planners.count("mrrt") && planners.count("test-straight")) << r.out;
  EXPECT_FALSE(planners.count("test-crash") || planners.count("test-hang")) << r.out;
  for (const auto& [file, reason] : kReasons) {
    bool found = false;
    for (const std::string& m : refused)
      found = found || (contains(m, file) && contains(m, reason));
    EXPECT_TRUE(found) << file << "\n" << r.out;
  }
}

TEST(PluginIsolationCli, SolveWarnsOfTheRefusedModulesAndSolves) {
  const test::CliRun r = test::runCommand(
      kEnvironment + AFFORD_CLI +
      " solve --example flip-crossed --seed 3 --acm-samples 300 --optimizer none --planner mrrt "
      "2>&1");
  EXPECT_EQ(r.status, 0) << r.out;
  for (const auto& [file, reason] : kReasons)
    EXPECT_TRUE(contains(r.out, std::string("afford: warning: plugin ") +
                                    AFFORD_CRASHING_PLUGIN_DIR + "/" + file + " " + reason))
        << file << "\n"
        << r.out;
}

TEST(PluginIsolationCli, ABadProbeTimeoutIsNamedAndTheDefaultKept) {
  const test::CliRun r = test::runCommand(std::string("AFFORD_PLUGIN_PROBE_TIMEOUT=soon ") +
                                          AFFORD_CLI + " plugins 2>&1");
  EXPECT_EQ(r.status, 0) << r.out;
  EXPECT_TRUE(contains(r.out,
                       "afford: warning: AFFORD_PLUGIN_PROBE_TIMEOUT is 'soon'; give the "
                       "seconds a module may take to load"))
      << r.out;
  EXPECT_TRUE(contains(r.out, "; using 10 s")) << r.out;
  EXPECT_TRUE(contains(r.out, "mrrt")) << r.out;
}

}  // namespace
}  // namespace afford
