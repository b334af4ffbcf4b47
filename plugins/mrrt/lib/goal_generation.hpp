/// @file goal_generation.hpp
/// Goal configurations from the problem's goal joint values: a random configuration with the
/// goal joints (and locked joints) set, projected onto a goal state's constraints (the problem's
/// goal states, else every grasp-free state) with those joints
/// locked, in that state, and valid.
///
/// Thread safety: one planner thread.
#pragma once

#include <functional>
#include <optional>
#include <random>
#include <vector>

#include "afford/constraints/constraint.hpp"
#include "afford/graph/graph.hpp"
#include "afford/planning/planner.hpp"

namespace afford::mrrt {

struct GoalConfiguration {
  Vector q;
  StateIndex state = -1;
};

class GoalGenerator {
 public:
  /// Precondition: problem.graph and problem.model are set; `problem` outlives this.
  explicit GoalGenerator(const Problem& problem);

  /// Whether goals can be generated (generatesGoals(problem) and goalGenerationStates is not
  /// empty).
  bool enabled() const { return !freeStates_.empty(); }

  /// Up to `attempts` samples drawn from `rng`; the first that projects, lands in the state
  /// it was projected in and that `isValid(q, state)` accepts. nullopt when none does.
  std::optional<GoalConfiguration> generate(
      std::mt19937_64& rng, const std::function<bool(const Vector&, StateIndex)>& isValid,
      int attempts = 20) const;

 private:
  const Problem* problem_;
  ConstraintSet locks_;
  std::vector<StateIndex> freeStates_;
};

}  // namespace afford::mrrt
