#include "afford/planning/planner.hpp"

#include <cmath>
#include <stdexcept>

#include "afford/cell/cell.hpp"
#include "afford/collision/collision.hpp"
#include "afford/graph/graph.hpp"
#include "afford/model/configuration.hpp"
#include "afford/planning/path.hpp"

namespace afford {

bool generatesGoals(const Problem& problem) {
  return !problem.goalJointValues.empty() || !problem.goalStates.empty();
}

std::vector<int> goalGenerationStates(const Problem& problem) {
  if (!problem.goalStates.empty()) return problem.goalStates;
  std::vector<int> states;
  for (int s = 0; s < static_cast<int>(problem.graph->states().size()); ++s)
    if (!problem.graph->state(s).isWaypoint() && problem.graph->state(s).numberOfGrasps() == 0)
      states.push_back(s);
  return states;
}

void applyGoalJointValues(const Problem& problem, Vector& q) {
  const Model& m = *problem.model;
  for (const auto* values : {&problem.lockedJointValues, &problem.goalJointValues})
    for (const auto& [joint, v] : *values) setJointConfiguration(m, m.jointIndex(joint), v, q);
}

ConstraintSet goalJointLocks(const Problem& problem) {
  ConstraintSet locks;
  for (const auto* values : {&problem.lockedJointValues, &problem.goalJointValues})
    for (const auto& [joint, v] : *values) locks.merge(lockedJoint(*problem.model, joint));
  return locks;
}

const char* toString(PlannerStatus status) {
  switch (status) {
    case PlannerStatus::Solved:
      return "solved";
    case PlannerStatus::TimeLimit:
      return "no solution within the time limit";
    case PlannerStatus::IterationLimit:
      return "no solution within the iteration limit";
    case PlannerStatus::Cancelled:
      return "cancelled";
    case PlannerStatus::InvalidStart:
      return "invalid start";
    case PlannerStatus::InvalidGoal:
      return "invalid goal";
  }
  return "?";
}

int PhaseProfile::phase(const std::string& name) {
  for (std::size_t k = 0; k < phases_.size(); ++k)
    if (phases_[k].name == name) return int(k);
  phases_.push_back({name, 0.0, 0});
  return int(phases_.size()) - 1;
}

void PhaseProfile::add(int phase, double seconds, std::int64_t calls) {
  ProfilePhase& p = phases_.at(std::size_t(phase));
  p.seconds += seconds;
  p.calls += calls;
}

void PhaseProfile::clear() {
  for (ProfilePhase& p : phases_) p.seconds = 0.0, p.calls = 0;
}

void foliationEstimators(const std::vector<std::size_t>& nodesPerLeaf, double& eDistribution,
                         double& eFoliation) {
  eDistribution = eFoliation = 0.0;
  double total = 0.0;
  for (std::size_t n : nodesPerLeaf) total += static_cast<double>(n);
  if (nodesPerLeaf.empty() || total <= 0.0) return;
  const double nf = static_cast<double>(nodesPerLeaf.size());
  const double mean = 1.0 / nf;  // the fractions n_i / N_T sum to one
  double var = 0.0;
  for (std::size_t n : nodesPerLeaf) {
    const double d = static_cast<double>(n) / total - mean;
    var += d * d;
  }
  eDistribution = var / nf;
  eFoliation = nf / total;
}

StopWatch::StopWatch(const StopCondition& stop)
    : stop_(stop), start_(std::chrono::steady_clock::now()) {}

double StopWatch::elapsed() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

bool StopWatch::shouldStop(std::int64_t iterations, PlannerStatus& why) const {
  if (stop_.cancel && stop_.cancel->load(std::memory_order_relaxed)) {
    why = PlannerStatus::Cancelled;
    return true;
  }
  if (iterations >= stop_.maxIterations) {
    why = PlannerStatus::IterationLimit;
    return true;
  }
  if (std::isfinite(stop_.timeLimit) && elapsed() >= stop_.timeLimit) {
    why = PlannerStatus::TimeLimit;
    return true;
  }
  return false;
}

ParameterSet& Planner::editParameters() {
  if (problem_)
    throw std::logic_error("planner '" + specs_.name +
                           "': parameters cannot change after setup(); call clear() first");
  return parameters_;
}

void Planner::setup(std::shared_ptr<const Problem> problem, std::uint64_t seed) {
  const std::string who = "planner '" + specs_.name + "': ";
  if (!problem) throw std::invalid_argument(who + "no problem given");
  if (!problem->model) throw std::invalid_argument(who + "the problem has no model");
  if (!problem->collision) throw std::invalid_argument(who + "the problem has no collision model");
  if (!problem->graph) throw std::invalid_argument(who + "the problem has no constraint graph");
  const Model& model = *problem->model;
  if (&problem->collision->model() != &model || &problem->graph->model() != &model)
    throw std::invalid_argument(who +
                                "the collision model and the graph must use the problem's model");
  try {
    checkConfiguration(model, problem->initial);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(who + "initial configuration: " + e.what());
  }
  for (std::size_t k = 0; k < problem->goalConfigurations.size(); ++k) {
    try {
      checkConfiguration(model, problem->goalConfigurations[k]);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(who + "goal configuration " + std::to_string(k) + ": " +
                                  e.what());
    }
  }
  if (problem->goalConfigurations.empty() && problem->goalJointValues.empty())
    throw std::invalid_argument(who + "the problem has no goal (no configuration, no constraint)");
  for (const auto& [joint, values] : problem->goalJointValues) {
    if (!model.findJoint(joint))
      throw std::invalid_argument(who + "goal names unknown joint '" + joint + "'");
    for (double v : values)
      if (!std::isfinite(v))
        throw std::invalid_argument(who + "goal value of joint '" + joint + "' is not finite");
  }
  if (problem->distanceWeights.size() != 0 && problem->distanceWeights.size() != model.nv)
    throw std::invalid_argument(who + "distance weights have size " +
                                std::to_string(problem->distanceWeights.size()) + ", expected " +
                                std::to_string(model.nv));
  doClear();
  problem_ = std::move(problem);
  seed_ = seed;
  solution_.reset();
  statistics_ = PlannerStatistics();
  doSetup();
}

PlannerStatus Planner::solve(const StopCondition& stop, const ProgressCallback& progress) {
  if (!problem_)
    throw std::logic_error("planner '" + specs_.name + "': solve() called before setup()");
  if (std::isnan(stop.timeLimit) || stop.timeLimit < 0.0)
    throw std::invalid_argument("planner '" + specs_.name + "': time limit " +
                                std::to_string(stop.timeLimit) + " is not a duration");
  solution_.reset();
  const PlannerStatus status = doSolve(stop, progress);
  if (status == PlannerStatus::Solved && !solution_)
    throw std::logic_error("planner '" + specs_.name + "' reported a solution but set none");
  return status;
}

void Planner::clear() {
  doClear();
  problem_.reset();
  solution_.reset();
  statistics_ = PlannerStatistics();
}

std::shared_ptr<const PathVector> Optimizer::optimize(const Problem& problem,
                                                      const std::shared_ptr<const PathVector>& path,
                                                      std::uint64_t seed,
                                                      const StopCondition& stop) {
  const std::string who = "optimizer '" + specs_.name + "': ";
  if (!path) throw std::invalid_argument(who + "no path given");
  if (!problem.model) throw std::invalid_argument(who + "the problem has no model");
  if (path->numSegments() == 0) throw std::invalid_argument(who + "the path is empty");
  if (difference(*problem.model, problem.initial, path->initial()).norm() > 1e-6)
    throw std::invalid_argument(who + "the path does not start at the initial configuration");
  auto out = doOptimize(problem, path, seed, stop);
  return out ? out : path;
}

}  // namespace afford
