// afford — the headless command line. Commands live in their own files; this one only wires
// CLI11 and maps exceptions to exit codes at the boundary (the only place errors are caught).
#include <CLI/CLI.hpp>

#include <iostream>

#include "afford/io/import_error.hpp"
#include "commands.hpp"

int main(int argc, char** argv) {
  CLI::App app{
      "afford — manipulation planning for documented objects (headless).\n"
      "Exit status: 0 success, 2 bad input or file, 3 not solved (solve), 1 internal error."};
  app.require_subcommand(1);
  afford::cli::addInspectCommand(app);
  afford::cli::addExampleCommand(app);
  afford::cli::addSolveCommand(app);
  afford::cli::addGraphCommand(app);
  afford::cli::addRenderCommand(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  try {
    return afford::cli::runSelected(app);
  } catch (const afford::ImportError& e) {
    std::cerr << "afford: " << e.what() << "\n";
    return 2;
  } catch (const std::invalid_argument& e) {
    std::cerr << "afford: " << e.what() << "\n";
    return 2;
  } catch (const std::out_of_range& e) {
    std::cerr << "afford: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "afford: internal error: " << e.what() << "\n";
    return 1;
  }
}
