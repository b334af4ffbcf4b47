// The real `afford` executable run as a process by the CLI test suites (AFFORD_CLI is the
// executable's path, a compile definition of afford_cli_tests).
#pragma once

#include <string>

#include "test_support.hpp"

namespace afford::test {

using CliRun = CommandRun;

/// Runs `afford ARGS` through the shell, stdout and stderr together.
inline CliRun runAfford(const std::string& args) {
  return runCommand(std::string(AFFORD_CLI) + " " + args + " 2>&1");
}

}  // namespace afford::test
