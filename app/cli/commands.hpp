// The afford subcommands: each adds itself to the CLI11 app and runs when selected.
#pragma once

#include <CLI/CLI.hpp>

namespace afford::cli {

void addInspectCommand(CLI::App& app);
void addExampleCommand(CLI::App& app);
void addSolveCommand(CLI::App& app);
/// Runs `solve` or `planners` when selected; -1 when neither was.
int runSolveCommands();
/// Runs the selected subcommand; returns the process exit status. Throws on bad input.
int runSelected(const CLI::App& app);

}  // namespace afford::cli
