// Subcommands of `afford edit` kept in files of their own (edit.cpp holds the rest and runs
// them all through one transaction per invocation).
#pragma once

#include <CLI/CLI.hpp>
#include <functional>

#include "afford/editor/command.hpp"
#include "afford/editor/project.hpp"
#include "commands.hpp"

namespace afford::cli {

/// Applies the command `make` builds from the loaded project to the project file of the
/// `afford edit` invocation, in one write transaction, and prints what it did (edit.cpp).
using ApplyEdit =
    std::function<int(const std::function<editor::CommandPtr(const editor::Project&)>&)>;

/// A subcommand `name` of `afford edit` that runs `run`.
inline CLI::App* editSubcommand(CLI::App* edit, const char* name, const char* help,
                                std::function<int()> run) {
  CLI::App* c = edit->add_subcommand(name, help);
  registerCommand(c, std::move(run));
  return c;
}

/// edit_collision.cpp: set-margin, remove-margin, disable-collision, enable-collision,
/// set-preplacement, remove-preplacement.
void addEditCollisionCommands(CLI::App* edit, const ApplyEdit& apply);

/// edit_limits.cpp: set-joint-limits, clear-joint-limits, set-speed-scaling.
void addLimitEditCommands(CLI::App* edit, const ApplyEdit& apply);

}  // namespace afford::cli
