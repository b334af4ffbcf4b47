// afford — the headless command line. Commands live in their own files; this one only wires
// CLI11 and maps exceptions to exit codes at the boundary (the only place errors are caught).
#include <CLI/CLI.hpp>
#include <utility>
#include <vector>

#include <iostream>
#include <system_error>

#include "afford/io/import_error.hpp"
#include "afford/planning/plugin.hpp"
#include "afford/storage/storage_error.hpp"
#include "commands.hpp"
#include "suggest.hpp"

namespace afford::cli {
namespace {
std::vector<std::pair<const CLI::App*, std::function<int()>>>& commands() {
  static std::vector<std::pair<const CLI::App*, std::function<int()>>> all;
  return all;
}
}  // namespace

void registerCommand(const CLI::App* command, std::function<int()> run) {
  commands().emplace_back(command, std::move(run));
}

int runSelected() {
  for (const auto& [command, run] : commands())
    if (command->parsed()) return run();
  throw std::logic_error("no subcommand was selected");
}
}  // namespace afford::cli

int main(int argc, char** argv) {
  CLI::App app{
      "afford — manipulation planning for documented objects (headless).\n"
      "Exit status: 0 success, 2 bad input or file, 3 not solved (solve), 1 internal error.\n"
      "Start: afford example pick-place -o cell.afford && afford solve cell.afford "
      "(docs/cli.md).",
      "afford"};
  app.require_subcommand(1);
  afford::cli::addInspectCommand(app);
  afford::cli::addExampleCommand(app);
  afford::cli::addProjectCommands(app);
  afford::cli::addSolveCommand(app);
  afford::cli::addGraphCommand(app);
  afford::cli::addExportCommands(app);
  afford::cli::addPostProcessorsCommand(app);
  afford::cli::addBenchCommand(app);
  afford::cli::addRenderCommand(app);
  afford::cli::addEditCommand(app);
  afford::cli::addCampaignCommands(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int status = app.exit(e);
    if (status == 0) return 0;
    if (const std::string hint = afford::cli::suggestionFor(app, argc, argv); !hint.empty())
      std::cerr << "afford: " << hint << "\n";
    return 2;
  }
  try {
    return afford::cli::runSelected();
  } catch (const afford::storage::StorageError& e) {
    std::cerr << "afford: " << e.what() << "\n";
    return 2;
  } catch (const afford::PluginError& e) {
    std::cerr << "afford: " << e.what() << "\n";
    return 2;
  } catch (const afford::ImportError& e) {
    std::cerr << "afford: " << e.what() << "\n";
    return 2;
  } catch (const std::invalid_argument& e) {
    std::cerr << "afford: " << e.what() << "\n";
    return 2;
  } catch (const std::out_of_range& e) {
    std::cerr << "afford: " << e.what() << "\n";
    return 2;
  } catch (const std::system_error& e) {
    std::cerr << "afford: " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "afford: internal error: " << e.what() << "\n";
    return 1;
  }
}
