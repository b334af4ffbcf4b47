// Subcommands of `afford edit` kept in files of their own (edit.cpp holds the rest): each gets
// the function that registers a subcommand and the one that applies an editor command to the
// project the invocation names, in one transaction.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>

#include "afford/editor/command.hpp"
#include "afford/editor/project.hpp"

namespace afford::cli {

/// Adds subcommand `name` to `edit` with `help`, run by `run`.
using EditSubcommand = std::function<CLI::App*(CLI::App* edit, const char* name, const char* help,
                                               std::function<int()> run)>;
/// Applies the command `make` returns (given the project as loaded) and stores the project.
using ApplyEdit =
    std::function<int(const std::function<editor::CommandPtr(const editor::Project&)>& make)>;

/// edit_collision.cpp: set-margin, remove-margin, disable-collision, enable-collision,
/// set-preplacement, remove-preplacement.
void addEditCollisionCommands(CLI::App* edit, const EditSubcommand& sub, const ApplyEdit& apply);

}  // namespace afford::cli
