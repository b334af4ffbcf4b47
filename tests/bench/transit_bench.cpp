// Transit planning side by side with OMPL's RRTConnect, on the same arm, cell and collision
// checker: the pick-place example (acm.samples 500); start = the problem's initial
// configuration, goal = the same with the 6 arm joints at another collision-free configuration
// (the first of seeded random samples that is valid in the free state and turns the shoulder
// pan by more than 1.5 rad), the box fixed where it stands and the fingers open.
//  (a) Afford's mrrt with Problem::goalConfigurations = {goal} (goalJointValues cleared);
//  (b) OMPL 1.5 RRTConnect (SimpleSetup) on R^6, the arm joints within their bounds; state
//      validity = afford::validateConfiguration of the full configuration (box fixed) with the
//      free state's CollisionFilters mask; DiscreteMotionValidator every ~0.01 rad.
// 20 seeds each, 10 s per seed; the time of a seed is wall time, setup + solve. Counters: seeds,
// solved, success, median_s and mean_s over solved seeds, and in the OMPL benchmark
// median_ratio_ompl_over_afford (OMPL median / Afford median).
//
// OMPL's seed is process-global and can be set only once (ompl::RNG::setSeed before any RNG
// exists): it is set to kOmplSeed at the start of the OMPL benchmark, and the 20 OMPL runs are
// sequential draws from that one seed (not 20 independent seeds 1..20 as for mrrt).
#include <benchmark/benchmark.h>
#include "bench_support.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "afford/cell/examples.hpp"
#include "afford/graph/graph.hpp"
#include "afford/planning/collision_filter.hpp"
#include "afford/planning/plugin.hpp"
#include "afford/planning/problem_builder.hpp"
#include "afford/planning/validation.hpp"

#ifdef AFFORD_HAVE_OMPL
#include <ompl/base/DiscreteMotionValidator.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>
#endif

namespace afford {
namespace {

using bench::mean;
using bench::median;
using bench::registry;

using Clock = std::chrono::steady_clock;

constexpr int kSeeds = 20;
constexpr double kSeedTimeLimit = 10.0;     // seconds
constexpr double kResolution = 0.01;        // rad, motion validation step
constexpr std::uint32_t kGoalSeed = 12345;  // samples of the goal configuration
[[maybe_unused]] constexpr std::uint32_t kOmplSeed = 1;

double secondsSince(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

// Google Benchmark's CSV reporter needs the same counters in every run: all start at 0.
void declareCounters(benchmark::State& state) {
  for (const char* c :
       {"seeds", "solved", "success", "median_s", "mean_s", "median_ratio_ompl_over_afford"})
    state.counters[c] = 0.0;
}

void report(benchmark::State& state, int seeds, const std::vector<double>& seconds) {
  state.counters["seeds"] = seeds;
  state.counters["solved"] = static_cast<double>(seconds.size());
  state.counters["success"] = seeds > 0 ? static_cast<double>(seconds.size()) / seeds : 0.0;
  state.counters["median_s"] = median(seconds);
  state.counters["mean_s"] = mean(seconds);
}

// Everything both planners share: the problem, the validation model, the free state's mask,
// the arm's configuration coordinates and bounds, the start and the goal.
struct Transit {
  std::shared_ptr<const Problem> pickPlace;  // as built
  std::shared_ptr<const Problem> problem;    // goal = {goal}, no goal joint values
  std::shared_ptr<const ValidationModel> validation;
  std::shared_ptr<const CollisionFilters> filters;
  StateIndex freeState = 0;
  std::vector<int> armQ;  // configuration coordinates of the 6 arm joints
  std::vector<double> lower, upper;
  Vector start, goal;
  bool ok = false;
  std::string error;
};

const Transit& transit() {
  static const Transit t = [] {
    Transit t;
    ProblemOptions o;
    o.acm.samples = 500;
    t.pickPlace = buildProblem(exampleCell("pick-place"), ImportOptions(), o);
    const Problem& p = *t.pickPlace;
    const Model& model = *p.model;
    const auto free = p.graph->stateOf(p.initial);
    if (!free) {
      t.error = "the initial configuration is in no state";
      return t;
    }
    t.freeState = *free;
    t.validation = std::make_shared<ValidationModel>(p.collision);
    t.filters = std::make_shared<CollisionFilters>(*p.graph, *p.collision);
    // The six arm joints; the fingers stay at their initial (open) value, like the box.
    for (const char* name : {"shoulder_pan_joint", "shoulder_lift_joint", "elbow_joint",
                             "wrist_1_joint", "wrist_2_joint", "wrist_3_joint"}) {
      const auto j = model.findJoint(std::string("arm/") + name);
      if (!j || model.joints[*j].nq != 1) continue;
      const int iq = model.joints[*j].idxQ;
      t.armQ.push_back(iq);
      t.lower.push_back(model.lowerPositionLimit[iq]);
      t.upper.push_back(model.upperPositionLimit[iq]);
    }
    if (t.armQ.size() != 6) {
      t.error = "expected 6 arm joints, found " + std::to_string(t.armQ.size());
      return t;
    }
    for (std::size_t i = 0; i < 6; ++i) {
      if (!std::isfinite(t.lower[i]) || !std::isfinite(t.upper[i])) {
        t.error = "unbounded arm joint " + model.describeQIndex(t.armQ[i]);
        return t;
      }
    }
    t.start = p.initial;
    // The goal: seeded random arm configurations, the first valid one whose shoulder pan
    // (the first arm joint) is more than 1.5 rad from the start's.
    ValidationData data(*t.validation);
    ConfigurationValidationResult result;
    const std::vector<char>& mask = t.filters->state(t.freeState);
    std::mt19937 rng(kGoalSeed);
    bool found = false;
    for (int k = 0; k < 100000 && !found; ++k) {
      Vector q = p.initial;
      for (std::size_t i = 0; i < 6; ++i)
        q[t.armQ[i]] = std::uniform_real_distribution<double>(t.lower[i], t.upper[i])(rng);
      if (std::abs(q[t.armQ[0]] - p.initial[t.armQ[0]]) <= 1.5) continue;
      if (!validateConfiguration(*t.validation, data, q, result, 1e-9, &mask)) continue;
      if (!p.graph->contains(t.freeState, q)) continue;
      t.goal = q;
      found = true;
    }
    if (!found) {
      t.error = "no valid goal configuration found";
      return t;
    }
    auto transitProblem = std::make_shared<Problem>(p);
    transitProblem->goalConfigurations = {t.goal};
    transitProblem->goalJointValues.clear();
    t.problem = transitProblem;
    std::cerr << "transit: start arm =";
    for (int i : t.armQ) std::cerr << " " << t.start[i];
    std::cerr << "\ntransit: goal arm  =";
    for (int i : t.armQ) std::cerr << " " << t.goal[i];
    std::cerr << "\n";
    t.ok = true;
    return t;
  }();
  return t;
}

double affordMedian = 0.0;  // median_s of the mrrt benchmark, for the ratio (0: not run)

void BM_TransitMrrt(benchmark::State& state) {
  declareCounters(state);
  if (!registry().hasPlanner("mrrt")) {
    state.SkipWithError("the mrrt plugin is not loaded");
    return;
  }
  const Transit& t = transit();  // outside the timed region
  if (!t.ok) {
    state.SkipWithError(t.error.c_str());
    return;
  }
  int seeds = 0;
  std::vector<double> seconds;
  for (auto _ : state) {
    for (int seed = 1; seed <= kSeeds; ++seed) {
      auto planner = registry().createPlanner("mrrt");
      StopCondition stop;
      stop.timeLimit = kSeedTimeLimit;
      const Clock::time_point ts = Clock::now();
      planner->setup(t.problem, static_cast<std::uint64_t>(seed));
      const PlannerStatus status = planner->solve(stop);
      const double dt = secondsSince(ts);
      ++seeds;
      if (status == PlannerStatus::Solved) seconds.push_back(dt);
    }
  }
  report(state, seeds, seconds);
  affordMedian = median(seconds);
}
BENCHMARK(BM_TransitMrrt)->Iterations(1)->UseRealTime()->Unit(benchmark::kSecond);

#ifdef AFFORD_HAVE_OMPL
namespace ob = ompl::base;
namespace og = ompl::geometric;

// Afford's collision check of the full configuration: the arm joints from the OMPL state, every
// other coordinate (the box) from the start; the free state's pairs mask.
class AffordValidity : public ob::StateValidityChecker {
 public:
  AffordValidity(const ob::SpaceInformationPtr& si, const Transit& t)
      : ob::StateValidityChecker(si),
        t_(t),
        data_(*t.validation),
        q_(t.start),
        mask_(t.filters->state(t.freeState)) {}

  bool isValid(const ob::State* s) const override {
    const auto* x = s->as<ob::RealVectorStateSpace::StateType>();
    for (std::size_t i = 0; i < t_.armQ.size(); ++i) q_[t_.armQ[i]] = x->values[i];
    return validateConfiguration(*t_.validation, data_, q_, result_, 1e-9, &mask_);
  }

 private:
  const Transit& t_;
  mutable ValidationData data_;
  mutable Vector q_;
  mutable ConfigurationValidationResult result_;
  const std::vector<char>& mask_;
};

void BM_TransitOmplRRTConnect(benchmark::State& state) {
  declareCounters(state);
  // Once per process, before any OMPL RNG exists: the runs below are sequential from it.
  ompl::RNG::setSeed(kOmplSeed);
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  const Transit& t = transit();
  if (!t.ok) {
    state.SkipWithError(t.error.c_str());
    return;
  }
  int seeds = 0;
  std::vector<double> seconds;
  for (auto _ : state) {
    for (int seed = 1; seed <= kSeeds; ++seed) {
      const Clock::time_point ts = Clock::now();
      auto space = std::make_shared<ob::RealVectorStateSpace>(6);
      ob::RealVectorBounds bounds(6);
      for (std::size_t i = 0; i < 6; ++i) {
        bounds.setLow(i, t.lower[i]);
        bounds.setHigh(i, t.upper[i]);
      }
      space->setBounds(bounds);
      og::SimpleSetup ss(space);
      const ob::SpaceInformationPtr& si = ss.getSpaceInformation();
      ss.setStateValidityChecker(std::make_shared<AffordValidity>(si, t));
      si->setMotionValidator(std::make_shared<ob::DiscreteMotionValidator>(si));
      // A fraction of the space's extent: segments checked every ~kResolution rad.
      si->setStateValidityCheckingResolution(kResolution / space->getMaximumExtent());
      ob::ScopedState<ob::RealVectorStateSpace> start(space), goal(space);
      for (std::size_t i = 0; i < 6; ++i) {
        start[i] = t.start[t.armQ[i]];
        goal[i] = t.goal[t.armQ[i]];
      }
      ss.setStartAndGoalStates(start, goal);
      ss.setPlanner(std::make_shared<og::RRTConnect>(si));
      ss.setup();
      const ob::PlannerStatus status = ss.solve(kSeedTimeLimit);
      const double dt = secondsSince(ts);
      ++seeds;
      if (status == ob::PlannerStatus::EXACT_SOLUTION) seconds.push_back(dt);
    }
  }
  report(state, seeds, seconds);
  const double m = median(seconds);
  if (affordMedian > 0.0 && m > 0.0)
    state.counters["median_ratio_ompl_over_afford"] = m / affordMedian;
}
BENCHMARK(BM_TransitOmplRRTConnect)->Iterations(1)->UseRealTime()->Unit(benchmark::kSecond);
#endif

}  // namespace
}  // namespace afford

BENCHMARK_MAIN();
