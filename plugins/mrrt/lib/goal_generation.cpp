#include "goal_generation.hpp"

#include "afford/constraints/solver.hpp"
#include "afford/model/configuration.hpp"

namespace afford::mrrt {

namespace {
constexpr double kStateTolerance = 1e-6;
}

GoalGenerator::GoalGenerator(const Problem& problem) : problem_(&problem) {
  if (problem.goalJointValues.empty()) return;
  for (const auto& [joint, values] : problem.goalJointValues)
    locks_.merge(lockedJoint(*problem.model, joint));
  const Graph& graph = *problem.graph;
  for (int s = 0; s < static_cast<int>(graph.states().size()); ++s)
    if (!graph.state(s).isWaypoint() && graph.state(s).numberOfGrasps() == 0)
      freeStates_.push_back(s);
}

std::optional<GoalConfiguration> GoalGenerator::generate(
    std::mt19937_64& rng, const std::function<bool(const Vector&, StateIndex)>& isValid,
    int attempts) const {
  if (freeStates_.empty()) return std::nullopt;
  const Problem& p = *problem_;
  const Model& m = *p.model;
  const Graph& graph = *p.graph;
  for (int attempt = 0; attempt < attempts; ++attempt) {
    const StateIndex s =
        freeStates_[std::uniform_int_distribution<std::size_t>(0, freeStates_.size() - 1)(rng)];
    Vector q = randomConfiguration(m, rng);
    for (const auto& [joint, values] : p.goalJointValues)
      setJointConfiguration(m, m.jointIndex(joint), values, q);
    Solver solver(p.model, ConstraintSet::merged(graph.state(s).constraints, locks_));
    solver.setRightHandSideFromConfiguration(q);
    SolverData data(solver);
    if (!solver.solve(data, q).converged()) continue;
    if (graph.stateOf(q, kStateTolerance) != s) continue;
    if (!isValid(q, s)) continue;
    return GoalConfiguration{q, s};
  }
  return std::nullopt;
}

}  // namespace afford::mrrt
