// `afford graph`: build the constraint graph of a built-in example and print its summary, or
// write it as Graphviz DOT (render with `dot -Tsvg FILE -o FILE.svg`).
#include <fstream>
#include <iostream>

#include "afford/cell/examples.hpp"
#include "afford/graph/export.hpp"
#include "afford/io/urdf.hpp"
#include "afford/planning/problem_builder.hpp"
#include "commands.hpp"

namespace afford::cli {
namespace {

struct GraphCommandOptions {
  std::string example;
  std::string dot;
};

GraphCommandOptions graphOptions;

int runGraph(const GraphCommandOptions& o) {
  // The problem's graph (the cell's rules applied); no collision matrix is needed for it.
  ProblemOptions po;
  po.computeAcm = false;
  const auto problem = buildProblem(exampleCell(o.example), ImportOptions(), po);
  const Graph& graph = *problem->graph;
  if (o.dot.empty()) {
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
  auto* c = app.add_subcommand("graph", "The constraint graph of a built-in example");
  c->add_option("--example", graphOptions.example, "Built-in example name (afford example --list)")
      ->required();
  c->add_option("--dot", graphOptions.dot,
                "Write the graph as Graphviz DOT to this file instead of printing its summary");
  registerCommand(c, [] { return runGraph(graphOptions); });
}

}  // namespace afford::cli
