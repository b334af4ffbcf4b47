/// @file planner.hpp
/// The planner and optimizer extension interfaces (DESIGN §6, §8.4–8.6): a manipulation
/// Problem, a stop condition, progress reports, statistics, and Planner / Optimizer base
/// classes whose public non-virtual entry points check preconditions before calling the
/// implementation's protected do…() hooks (Drake's NVI), with parameters declared by name
/// (OMPL's declareParam). Implementations live in plugins (plugin.hpp).
///
/// Thread safety: a Planner or Optimizer object is used by one thread at a time; the Problem
/// it works on is immutable and may be shared by many planners (e.g. racing threads). A
/// StopCondition's cancel flag may be set from any thread.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "afford/constraints/solver.hpp"
#include "afford/model/model.hpp"
#include "afford/planning/parameters.hpp"

namespace afford {

class CollisionModel;
class Graph;
class PathVector;

/// A manipulation planning problem: the cell, its collision scene and constraint graph, the
/// initial configuration and the goal. Immutable once built; shared by planners.
struct Problem {
  std::shared_ptr<const Model> model;
  std::shared_ptr<const CollisionModel> collision;
  std::shared_ptr<const Graph> graph;
  Vector initial;
  /// Goal configurations (any one will do).
  std::vector<Vector> goalConfigurations;
  /// Goal constraints: values of joints that must be reached (object root poses, articulated
  /// object joints; layout as CellDescription::initialJointValues); every other joint is
  /// free. Planners generate goal configurations from these by projection.
  std::map<std::string, std::vector<double>> goalJointValues;
  /// The grasp states goal configurations are generated in from goalJointValues; empty: the
  /// grasp-free states. A goal state given here makes planners generate goals even without
  /// goal joint values (any configuration of the state is a goal).
  std::vector<int> goalStates;
  /// Joints locked at these values in the goal states (layout as goalJointValues): every
  /// generated goal configuration has them.
  std::map<std::string, std::vector<double>> lockedJointValues;
  /// Newton settings for projections onto states and transitions (the task's error
  /// threshold and iteration cap).
  SolverOptions projection;
  /// How far projecting the initial configuration and the complete goal configuration onto
  /// their states moved the joint values the task gives (TaskModel::projectionTolerance); 0
  /// when nothing was projected.
  double initialProjectionDistance = 0.0, goalProjectionDistance = 0.0;
  /// Weights of the Lie-group distance (size nv, or empty for ones).
  Vector distanceWeights;
  /// Fractions of the velocity and acceleration limits the solution is timed with
  /// (TaskModel::velocityScaling and accelerationScaling), in (0, 1].
  double velocityScaling = 1.0, accelerationScaling = 1.0;
};

/// Whether planners generate goal configurations (goal joint values or goal states given).
bool generatesGoals(const Problem& problem);
/// The grasp states goal configurations are generated in: Problem::goalStates, else every
/// grasp-free grasp state of the graph.
std::vector<int> goalGenerationStates(const Problem& problem);
/// Writes the goal joint values and the locked joint values into q.
void applyGoalJointValues(const Problem& problem, Vector& q);
/// Locked-joint constraints holding the joints applyGoalJointValues writes, for projecting a
/// sample onto a goal state without moving them.
ConstraintSet goalJointLocks(const Problem& problem);

/// When a solve must stop: the first of a wall-clock time limit, an iteration cap and a
/// cancel flag another thread may set.
struct StopCondition {
  double timeLimit = std::numeric_limits<double>::infinity();  ///< seconds
  std::int64_t maxIterations = std::numeric_limits<std::int64_t>::max();
  const std::atomic<bool>* cancel = nullptr;
};

/// What a planner reports while it runs (at least every 100 ms).
struct Progress {
  std::int64_t iterations = 0;
  std::size_t nodes = 0;
  std::size_t connectedComponents = 0;
  std::size_t statesReached = 0;
  std::size_t leavesReached = 0;
  double elapsed = 0.0;  ///< seconds
};
using ProgressCallback = std::function<void(const Progress&)>;

enum class PlannerStatus {
  Solved,
  TimeLimit,       ///< no solution within the time limit
  IterationLimit,  ///< no solution within the iteration cap
  Cancelled,
  InvalidStart,  ///< the initial configuration collides or is in no state of the graph
  InvalidGoal,   ///< no goal configuration could be generated or validated
};
const char* toString(PlannerStatus status);

/// Per transition of the constraint graph: why extensions along it failed.
struct TransitionStatistics {
  std::string name;
  std::int64_t tries = 0;
  std::int64_t projectionFailures = 0;  ///< the target could not be projected
  std::int64_t continuityFailures = 0;  ///< the path could not be certified continuous
  std::int64_t collisionFailures = 0;   ///< the path collided before any progress
  std::int64_t successes = 0;           ///< a node was added
};

/// One phase of a planner's work and the time it took (PlannerStatistics::profile).
struct ProfilePhase {
  std::string name;  ///< "projection", "continuity", "collision", "nearest-neighbours", …
  double seconds = 0.0;
  std::int64_t calls = 0;
  bool operator==(const ProfilePhase&) const = default;
};

/// Accumulates the wall-clock time of a planner's phases, for `afford solve --profile`: where
/// a node's time goes. A measurement costs two steady_clock reads (tens of ns), small beside
/// the phases measured (projections, certified paths, collision checks: µs to ms).
///
/// Thread safety: one profile per planner (per thread).
class PhaseProfile {
 public:
  /// The index of phase `name`, added (with zero time) the first time it is named.
  int phase(const std::string& name);
  void add(int phase, double seconds, std::int64_t calls = 1);
  /// The phases in the order first named.
  std::vector<ProfilePhase> phases() const { return phases_; }
  void clear();

  /// Adds the time from construction to destruction to one phase.
  class Scope {
   public:
    Scope(PhaseProfile& profile, int phase)
        : profile_(profile), phase_(phase), start_(std::chrono::steady_clock::now()) {}
    ~Scope() {
      profile_.add(
          phase_, std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count());
    }
    Scope(const Scope&) = delete;
    Scope& operator=(const Scope&) = delete;

   private:
    PhaseProfile& profile_;
    int phase_;
    std::chrono::steady_clock::time_point start_;
  };

 private:
  std::vector<ProfilePhase> phases_;
};

/// Everything a solve measured (the KTH thesis §7.2 for the foliation estimators).
struct PlannerStatistics {
  double time = 0.0;
  std::int64_t iterations = 0;
  std::size_t nodes = 0;
  std::size_t connectedComponents = 0;
  std::size_t statesReached = 0;
  std::size_t leaves = 0;        ///< N_f: leaves explored
  double eDistribution = 0.0;    ///< Var(n_i / N_T): lower is better
  double eFoliation = 0.0;       ///< N_f / N_T, in (0, 1]
  double pathLength = 0.0;       ///< of the planner's path
  double optimizedLength = 0.0;  ///< after optimization (0 when not optimized)
  double duration = 0.0;         ///< time-parametrized duration (cycle time), 0 when not timed
  std::vector<TransitionStatistics> transitions;
  /// Where the planning time went, phase by phase, as the planner measured it (phases do not
  /// overlap; the rest of `time` is the planner's own bookkeeping). Empty when it measures none.
  std::vector<ProfilePhase> profile;
  /// The planner's own counts, by name, in the order it reports them (graph-search: sequences
  /// tried, waypoint solves and their failures); empty for planners without any.
  std::vector<std::pair<std::string, std::int64_t>> counters;
};

/// e_distri = Var(n_i / N_T) and e_foliation = N_f / N_T from the node count of each explored
/// leaf (the KTH thesis, eq. 7.1 and 7.2). Both 0 when there is no node.
void foliationEstimators(const std::vector<std::size_t>& nodesPerLeaf, double& eDistribution,
                         double& eFoliation);

/// Checks a StopCondition during a solve.
class StopWatch {
 public:
  explicit StopWatch(const StopCondition& stop);
  /// Seconds since construction.
  double elapsed() const;
  /// Why to stop after `iterations`, or nullopt-like Solved meaning "go on".
  bool shouldStop(std::int64_t iterations, PlannerStatus& why) const;

 private:
  StopCondition stop_;
  std::chrono::steady_clock::time_point start_;
};

struct PlannerSpecs {
  std::string name;
  std::string description;
  /// Handles the crossed-foliation case (level-set transitions).
  bool crossedFoliation = false;
  /// Same seed, same build, same problem: same path.
  bool deterministic = true;
};

class Planner {
 public:
  virtual ~Planner() = default;
  Planner(const Planner&) = delete;
  Planner& operator=(const Planner&) = delete;

  const PlannerSpecs& specs() const { return specs_; }
  const ParameterSet& parameters() const { return parameters_; }
  /// Declared parameters are set here (checked against their declaration); allowed only
  /// before setup() or after clear() (throws std::logic_error otherwise). A separate name from
  /// parameters() so that implementations reading their parameters during a solve always get
  /// the const view.
  ParameterSet& editParameters();

  /// Checks the problem (non-null parts built on the same model, an initial configuration of
  /// size nq that is finite and normalized, a goal given) and prepares the planner. Throws
  /// std::invalid_argument naming what is wrong. Resets any previous solve.
  void setup(std::shared_ptr<const Problem> problem, std::uint64_t seed);
  bool isSetup() const { return problem_ != nullptr; }
  /// Runs until solved or stopped. Precondition: setup() (throws std::logic_error otherwise).
  /// Never throws for expected outcomes: see PlannerStatus.
  PlannerStatus solve(const StopCondition& stop, const ProgressCallback& progress = {});
  /// Forgets the problem, the roadmap and the solution.
  void clear();

  /// The solution of the last Solved solve (null otherwise): every segment labelled with the
  /// transition it follows.
  const std::shared_ptr<const PathVector>& solution() const { return solution_; }
  const PlannerStatistics& statistics() const { return statistics_; }

 protected:
  explicit Planner(PlannerSpecs specs) : specs_(std::move(specs)) {}
  /// Called by declare in the implementation's constructor.
  void declareParameter(ParameterSpec spec) { parameters_.declare(std::move(spec)); }
  const Problem& problem() const { return *problem_; }
  const std::shared_ptr<const Problem>& sharedProblem() const { return problem_; }
  std::uint64_t seed() const { return seed_; }
  void setSolution(std::shared_ptr<const PathVector> path) { solution_ = std::move(path); }
  PlannerStatistics& mutableStatistics() { return statistics_; }

  virtual void doSetup() = 0;
  virtual PlannerStatus doSolve(const StopCondition& stop, const ProgressCallback& progress) = 0;
  virtual void doClear() = 0;

 private:
  PlannerSpecs specs_;
  ParameterSet parameters_;
  std::shared_ptr<const Problem> problem_;
  std::uint64_t seed_ = 0;
  std::shared_ptr<const PathVector> solution_;
  PlannerStatistics statistics_;
};

struct OptimizerSpecs {
  std::string name;
  std::string description;
};

/// Improves a solution path without changing its manipulation semantics.
class Optimizer {
 public:
  virtual ~Optimizer() = default;
  Optimizer(const Optimizer&) = delete;
  Optimizer& operator=(const Optimizer&) = delete;

  const OptimizerSpecs& specs() const { return specs_; }
  const ParameterSet& parameters() const { return parameters_; }
  ParameterSet& editParameters() { return parameters_; }

  /// Checks that the path is non-null, non-empty and starts at the problem's initial
  /// configuration (throws std::invalid_argument), then optimizes. Returns a path at least as
  /// good (never null); the input is returned when nothing improved.
  std::shared_ptr<const PathVector> optimize(const Problem& problem,
                                             const std::shared_ptr<const PathVector>& path,
                                             std::uint64_t seed, const StopCondition& stop);

 protected:
  explicit Optimizer(OptimizerSpecs specs) : specs_(std::move(specs)) {}
  void declareParameter(ParameterSpec spec) { parameters_.declare(std::move(spec)); }
  virtual std::shared_ptr<const PathVector> doOptimize(
      const Problem& problem, const std::shared_ptr<const PathVector>& path, std::uint64_t seed,
      const StopCondition& stop) = 0;

 private:
  OptimizerSpecs specs_;
  ParameterSet parameters_;
};

}  // namespace afford
