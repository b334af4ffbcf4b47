#include "afford/planning/problem_builder.hpp"

#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>

#include "afford/constraints/balance.hpp"
#include "afford/graph/graph.hpp"
#include "afford/graph/grasp_state.hpp"
#include "afford/io/value_check.hpp"
#include "afford/model/configuration.hpp"

namespace afford {

namespace {

std::string number(double v) {
  std::ostringstream out;
  out << v;
  return out.str();
}

/// Projects q onto the state's constraints (Equality rhs from q itself) and returns how far
/// the coordinates of `given` joints moved (2-norm of the Lie-group difference on their
/// velocity slices). Throws std::invalid_argument naming `what` when the projection fails or
/// moves them more than `tolerance`.
double projectOntoState(const Problem& problem, StateIndex state,
                        const std::set<std::string>& given, double tolerance,
                        const std::string& what, Vector& q) {
  const Graph& graph = *problem.graph;
  const Model& model = *problem.model;
  Solver solver(problem.model, graph.state(state).constraints, problem.projection);
  solver.setRightHandSideFromConfiguration(q);
  SolverData data(solver);
  const Vector before = q;
  const SolverResult result = solver.solve(data, q);
  if (!result.converged())
    throw std::invalid_argument(what + " cannot be projected onto state '" +
                                graph.state(state).name + "' (" + toString(result.status) +
                                ", error " + number(result.error) +
                                "); give values closer to the state's constraints");
  const Vector d = difference(model, before, q);
  double squared = 0.0, worst = -1.0;
  std::string worstJoint;
  for (const std::string& name : given) {
    const Joint& j = model.joints[model.jointIndex(name)];
    const double n = d.segment(j.idxV, j.nv).norm();
    squared += n * n;
    if (n > worst) worst = n, worstJoint = name;
  }
  const double moved = std::sqrt(squared);
  if (moved > tolerance)
    throw std::invalid_argument(what + ": projecting it onto state '" + graph.state(state).name +
                                "' moves the given values by " + number(moved) +
                                " (above the projection tolerance " + number(tolerance) +
                                "; joint '" + worstJoint + "' moves most, by " + number(worst) +
                                "); give values that satisfy the state or raise the tolerance");
  return moved;
}

bool lockedIn(const LockedJoint& lock, const State& state) {
  return lock.states.empty() ||
         std::find(lock.states.begin(), lock.states.end(), state.name) != lock.states.end();
}

}  // namespace

std::vector<LockedJoint> planningLocks(const Model& model, const TaskModel& task) {
  std::vector<LockedJoint> out = task.lockedJoints;
  for (const GripperAnnotation& g : model.grippers)
    for (const FingerJoint& f : g.fingers) {
      const bool given = std::any_of(out.begin(), out.end(),
                                     [&](const LockedJoint& l) { return l.joint == f.joint; });
      if (!given) out.push_back({f.joint, {f.open}, {}});
    }
  return out;
}

SolverOptions projectionOptions(const TaskModel& task) {
  SolverOptions options;
  if (task.errorThreshold) {
    if (!(*task.errorThreshold > 0.0))
      throw std::invalid_argument("error threshold " + number(*task.errorThreshold) +
                                  " (must be > 0)");
    options.errorThreshold = *task.errorThreshold;
  }
  if (task.maxProjectionIterations) {
    if (*task.maxProjectionIterations < 1)
      throw std::invalid_argument("projection iteration cap " +
                                  std::to_string(*task.maxProjectionIterations) +
                                  " (must be >= 1)");
    options.maxIterations = *task.maxProjectionIterations;
  }
  return options;
}

TimeParametrizationOptions timeParametrizationOptions(const TaskModel& task) {
  for (const auto& [scaling, what] :
       {std::pair{task.velocityScaling, "the velocity scaling"},
        std::pair{task.accelerationScaling, "the acceleration scaling"}})
    if (const auto problem = io::scalingProblem(scaling, what))
      throw std::invalid_argument("task: " + *problem);
  TimeParametrizationOptions options;
  options.velocityScale = task.velocityScaling;
  options.accelerationScale = task.accelerationScaling;
  return options;
}

std::shared_ptr<const Problem> buildProblem(const Cell& cell, const CellDescription& description,
                                            const ProblemOptions& options) {
  auto problem = std::make_shared<Problem>();
  problem->model = cell.model;
  problem->initial = cell.initialConfiguration;
  const Model& model = *cell.model;
  const TaskModel& task = description.task;

  CollisionOptions co;
  co.margins = task.pairTypeMargins;
  co.marginOverrides = task.marginOverrides;
  co.disabledPairs = task.disabledPairs;
  // Checked here too, so that the messages name the cell rather than the collision model.
  checkMarginOverrides(model, co.marginOverrides, "cell '" + description.name + "': margins");
  checkDisabledPairs(model, co.disabledPairs,
                     "cell '" + description.name + "': disabled collision pairs");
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
  const std::vector<LockedJoint> locks = planningLocks(model, task);
  for (const LockedJoint& lock : locks) {
    if (!model.findJoint(lock.joint))
      throw std::invalid_argument("cell '" + description.name + "': locked joint '" + lock.joint +
                                  "' is not a joint of the model");
    checkWithinLimits(model, model.jointIndex(lock.joint), lock.values,
                      "locked joint '" + lock.joint + "'");
    go.lockedJoints.push_back({lock.joint, lock.states});
  }
  go.stateRules = task.stateRules;
  go.preplacementDistances = task.preplacementDistances;
  if (!task.balance.empty()) {
    // The reference: the initial configuration with the locked joints at their values.
    Vector reference = cell.initialConfiguration;
    for (const LockedJoint& lock : task.lockedJoints)
      if (lock.states.empty())
        setJointConfiguration(model, model.jointIndex(lock.joint), lock.values, reference);
    std::set<std::string> balanced;
    for (const BalanceConstraint& b : task.balance) {
      if (!balanced.insert(b.robot).second)
        throw std::invalid_argument("cell '" + description.name + "': robot '" + b.robot +
                                    "' is balanced twice; give one balance per robot");
      go.commonConstraints.merge(balanceConstraints(model, b, reference));
    }
  }
  problem->projection = projectionOptions(task);
  const TimeParametrizationOptions timing = timeParametrizationOptions(task);
  problem->velocityScaling = timing.velocityScale;
  problem->accelerationScaling = timing.accelerationScale;
  go.projection = problem->projection;
  problem->graph = buildGraph(cell.model, go);
  const Graph& graph = *problem->graph;

  if (!(task.projectionTolerance >= 0.0))
    throw std::invalid_argument("projection tolerance " + number(task.projectionTolerance) +
                                " (must be >= 0)");

  StateIndex initialState = -1, goalState = -1;
  try {
    initialState = graspStateOf(graph, task.initialGrasps);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument("initial state: " + std::string(e.what()));
  }
  try {
    goalState = graspStateOf(graph, task.goalGrasps);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument("goal state: " + std::string(e.what()));
  }

  std::set<std::string> givenInitial;
  for (const auto& [joint, values] : description.initialJointValues) givenInitial.insert(joint);
  for (const LockedJoint& lock : locks) {
    if (lockedIn(lock, graph.state(initialState))) {
      setJointConfiguration(model, model.jointIndex(lock.joint), lock.values, problem->initial);
      givenInitial.insert(lock.joint);
    }
    if (lockedIn(lock, graph.state(goalState)))
      problem->lockedJointValues[lock.joint] = lock.values;
  }
  if (!task.initialGrasps.empty())
    problem->initialProjectionDistance =
        projectOntoState(*problem, initialState, givenInitial, task.projectionTolerance,
                         "the initial configuration", problem->initial);

  for (const auto& [joint, values] : description.goalJointValues) {
    if (!model.findJoint(joint))
      throw std::invalid_argument("cell '" + description.name + "': goal names unknown joint '" +
                                  joint + "'");
    problem->goalJointValues[joint] = values;
  }
  if (!task.goalGrasps.empty() && task.goalConfiguration.empty()) problem->goalStates = {goalState};
  if (!task.goalConfiguration.empty()) {
    Vector q = problem->initial;
    std::set<std::string> given;
    for (const auto& [joint, values] : task.goalConfiguration) {
      if (!model.findJoint(joint))
        throw std::invalid_argument("cell '" + description.name +
                                    "': goal configuration names unknown joint '" + joint + "'");
      setJointConfiguration(model, model.jointIndex(joint), values, q);
      given.insert(joint);
    }
    for (const auto& [joint, values] : problem->lockedJointValues)
      setJointConfiguration(model, model.jointIndex(joint), values, q);
    problem->goalProjectionDistance = projectOntoState(
        *problem, goalState, given, task.projectionTolerance, "the goal configuration", q);
    problem->goalConfigurations.push_back(q);
    // Goal joint values given as well still generate goals, in the goal state.
    if (!problem->goalJointValues.empty()) problem->goalStates = {goalState};
  }
  if (options.goalConfigurationFromInitial && !description.goalJointValues.empty()) {
    Vector q = problem->initial;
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
