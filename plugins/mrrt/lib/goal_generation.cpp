#include "goal_generation.hpp"

#include "afford/constraints/solver.hpp"
#include "afford/graph/membership.hpp"
#include "afford/model/configuration.hpp"

namespace afford::mrrt {

namespace {}

GoalGenerator::GoalGenerator(const Problem& problem) : problem_(&problem) {
  if (!generatesGoals(problem)) return;
  locks_ = goalJointLocks(problem);
  freeStates_ = goalGenerationStates(problem);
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
    applyGoalJointValues(p, q);
    Solver solver(p.model, ConstraintSet::merged(graph.state(s).constraints, locks_),
                  graph.projection());
    solver.setRightHandSideFromConfiguration(q);
    SolverData data(solver);
    if (!solver.solve(data, q).converged()) continue;
    if (graph.stateOf(q, membershipTolerance(graph)) != s) continue;
    if (!isValid(q, s)) continue;
    return GoalConfiguration{q, s};
  }
  return std::nullopt;
}

}  // namespace afford::mrrt
