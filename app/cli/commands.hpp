// The afford subcommands. Each add function creates its CLI11 subcommand and registers the code
// that runs it; main() parses and runs the one selected (the only place errors are caught).
#pragma once

#include <CLI/CLI.hpp>
#include <functional>

namespace afford::cli {

/// Remembers `run` as the body of `command` (a subcommand of the app).
void registerCommand(const CLI::App* command, std::function<int()> run);
/// Runs the parsed subcommand; returns the process exit status. Throws on bad input.
int runSelected();

void addInspectCommand(CLI::App& app);   ///< inspect.cpp
void addExampleCommand(CLI::App& app);   ///< project.cpp
void addProjectCommands(CLI::App& app);  ///< project.cpp: info, runs, check
void addSolveCommand(CLI::App& app);     ///< solve.cpp: solve, planners
void addGraphCommand(CLI::App& app);     ///< graph.cpp
void addExportCommands(CLI::App& app);   ///< export.cpp: export, import
/// post_processors.cpp: post-processors
void addPostProcessorsCommand(CLI::App& app);
void addBenchCommand(CLI::App& app);     ///< bench.cpp
void addRenderCommand(CLI::App& app);    ///< render.cpp
void addEditCommand(CLI::App& app);      ///< edit.cpp: edit FILE COMMAND
void addCampaignCommands(CLI::App& app); ///< campaign*.cpp: plan, run, run-task, submit, ...

}  // namespace afford::cli
