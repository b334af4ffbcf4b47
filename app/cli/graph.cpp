// `afford graph`: build the constraint graph of a project or a built-in example and print its
// summary, or write it as Graphviz DOT (render with `dot -Tsvg FILE -o FILE.svg`).
#include <fstream>
#include <iostream>

#include "afford/cell/examples.hpp"
#include "afford/graph/export.hpp"
#include "afford/io/urdf.hpp"
#include "afford/planning/problem_builder.hpp"
#include "commands.hpp"
#include "common.hpp"

namespace afford::cli {
namespace {

struct GraphCommandOptions {
  CellInput input;
  std::string dot;
};

GraphCommandOptions graphOptions;

int runGraph(const GraphCommandOptions& o) {
  // The problem's graph (the cell's rules applied); no collision matrix is needed for it.
  const CellDescription cell = loadCellInput(o.input).cell;
  const auto problem = problemOf(cell, 0, 1);
  const Graph& graph = *problem->graph;
  if (o.dot.empty()) {
    if (!cell.task.stateRules.empty()) {
      std::cout << "the " << cell.task.stateRules.size() << " state rule(s) leave "
                << graph.numberOfGraspStates() << " grasp state(s):\n";
      for (const State& s : graph.states())
        if (!s.isWaypoint()) std::cout << "  " << s.name << "\n";
    }
    std::cout << summary(graph);
    return 0;
  }
  std::ofstream out(o.dot, std::ios::binary);
  if (!out) throw std::invalid_argument("--dot '" + o.dot + "': cannot open the file for writing");
  out << toDot(graph);
  out.close();
  if (!out) throw std::invalid_argument("--dot '" + o.dot + "': writing failed");
  std::cout << "wrote " << o.dot << ": " << graph.states().size() << " states, "
            << graph.transitions().size() << " transitions\n";
  return 0;
}

}  // namespace

void addGraphCommand(CLI::App& app) {
  auto* c = app.add_subcommand("graph", "The constraint graph of a project or a built-in example");
  addCellInput(c, graphOptions.input, "whose graph to show");
  c->add_option("--dot", graphOptions.dot,
                "Write the graph as Graphviz DOT to this file instead of printing its summary");
  registerCommand(c, [] { return runGraph(graphOptions); });
}

}  // namespace afford::cli
