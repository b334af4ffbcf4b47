// The afford subcommands: each adds itself to the CLI11 app and runs when selected.
#pragma once

#include <CLI/CLI.hpp>
#include <optional>

namespace afford::cli {

void addInspectCommand(CLI::App& app);
void addExampleCommand(CLI::App& app);
void addSolveCommand(CLI::App& app);
/// Runs `solve` or `planners` when selected; -1 when neither was.
int runSolveCommands();
/// `afford graph --example NAME [--dot FILE]` (graph.cpp).
void addGraphCommand(CLI::App& app);
/// Runs `afford graph` when it was selected (its exit status), nullopt otherwise.
std::optional<int> runGraphIfSelected();
/// `afford render --example NAME [--size WxH] [--view V] -o OUT.png` (render.cpp).
void addRenderCommand(CLI::App& app);
/// Runs `afford render` when it was selected (its exit status), nullopt otherwise.
std::optional<int> runRenderIfSelected();
/// Runs the selected subcommand; returns the process exit status. Throws on bad input.
int runSelected(const CLI::App& app);

}  // namespace afford::cli
