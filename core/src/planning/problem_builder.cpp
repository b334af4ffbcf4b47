#include "afford/planning/problem_builder.hpp"

#include <algorithm>

#include "afford/graph/graph.hpp"

namespace afford {

std::shared_ptr<const Problem> buildProblem(const Cell& cell, const CellDescription& description,
                                            const ProblemOptions& options) {
  auto problem = std::make_shared<Problem>();
  problem->model = cell.model;
  problem->initial = cell.initialConfiguration;
  const Model& model = *cell.model;

  CollisionOptions co;
  co.margins = options.margins;
  if (options.computeAcm) {
    const CollisionModel unfiltered(cell.model, co);
    AcmOptions acm = options.acm;
    if (!acm.start) acm.start = cell.initialConfiguration;
    co.acm = computeAllowedCollisionMatrix(model, unfiltered, acm);
  }
  problem->collision = std::make_shared<CollisionModel>(cell.model, co);

  GraphOptions go = options.graph;
  go.rules.insert(go.rules.end(), description.graphRules.begin(), description.graphRules.end());
  // The cell's weights override options of the same name: they are what the user set.
  for (const auto& [name, weight] : description.graphWeights) go.weights[name] = weight;
  problem->graph = buildGraph(cell.model, go);

  for (const auto& [joint, values] : description.goalJointValues) {
    if (!model.findJoint(joint))
      throw std::invalid_argument("cell '" + description.name + "': goal names unknown joint '" +
                                  joint + "'");
    problem->goalJointValues[joint] = values;
  }
  if (options.goalConfigurationFromInitial && !description.goalJointValues.empty()) {
    Vector q = cell.initialConfiguration;
    for (const auto& [joint, values] : description.goalJointValues)
      setJointConfiguration(model, model.jointIndex(joint), values, q);
    problem->goalConfigurations.push_back(q);
  }
  return problem;
}

std::shared_ptr<const Problem> buildProblem(const CellDescription& description,
                                            const ImportOptions& importOptions,
                                            const ProblemOptions& options) {
  return buildProblem(buildCell(description, importOptions), description, options);
}

std::shared_ptr<const Problem> buildSolveProblem(const CellDescription& cell, int acmSamples,
                                                 std::uint64_t seed) {
  ProblemOptions po;
  po.computeAcm = acmSamples > 0;
  po.acm.samples = std::max(acmSamples, 1);
  po.acm.seed = seed;
  return buildProblem(cell, ImportOptions(), po);
}

}  // namespace afford
