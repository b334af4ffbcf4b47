#include "afford/planning/solve_settings.hpp"

#include <cmath>
#include <stdexcept>

namespace afford {

void validate(const SolveSettings& s) {
  if (s.planner.empty()) throw std::invalid_argument("solve settings: the planner name is empty");
  if (s.optimizer.empty())
    throw std::invalid_argument("solve settings: the optimizer name is empty (use 'none')");
  if (!(s.timeLimit > 0.0) || std::isinf(s.timeLimit))
    throw std::invalid_argument("solve settings: time limit " + std::to_string(s.timeLimit) +
                                " s must be positive and finite");
  if (s.threads < 1)
    throw std::invalid_argument("solve settings: threads " + std::to_string(s.threads) +
                                " must be at least 1");
  if (s.maxIterations < -1)
    throw std::invalid_argument("solve settings: max iterations " +
                                std::to_string(s.maxIterations) + " must be -1 (none) or >= 0");
  for (const auto* list : {&s.plannerParameters, &s.optimizerParameters})
    for (const std::string& a : *list)
      if (a.find('=') == std::string::npos || a.front() == '=')
        throw std::invalid_argument("solve settings: parameter '" + a +
                                    "' is not of the form KEY=VALUE");
}

}  // namespace afford
