// A test fixture module: the "test-straight" planner tries the single straight transit path
// from the start to the first goal configuration, along the start state's loop transition.
// It exercises the plugin machinery end to end (loading, NVI checks, solving, statistics)
// without depending on the real planners.
#include "afford/graph/graph.hpp"
#include "afford/planning/collision_filter.hpp"
#include "afford/planning/path.hpp"
#include "afford/planning/plugin.hpp"
#include "afford/planning/validation.hpp"

namespace {

class StraightPlanner : public afford::Planner {
 public:
  StraightPlanner()
      : Planner({"test-straight", "straight transit from start to the first goal", false, true}) {
    declareParameter({"validation_step",
                      afford::ParameterType::Double,
                      0.01,
                      1e-4,
                      1.0,
                      {},
                      "discretization of the straight path's collision check"});
  }

 protected:
  void doSetup() override {}
  void doClear() override {}
  afford::PlannerStatus doSolve(const afford::StopCondition& stop,
                                const afford::ProgressCallback& progress) override {
    const afford::Problem& p = problem();
    afford::StopWatch watch(stop);
    afford::PlannerStatus why;
    if (watch.shouldStop(0, why)) return why;
    if (p.goalConfigurations.empty()) return afford::PlannerStatus::InvalidGoal;
    const auto state = p.graph->stateOf(p.initial, 1e-6, false);
    if (!state) return afford::PlannerStatus::InvalidStart;
    int loop = -1;
    for (int t : p.graph->outgoing(*state))
      if (p.graph->transition(t).isLoop()) loop = t;
    if (loop < 0) return afford::PlannerStatus::InvalidStart;
    auto path = afford::StraightPath::create(p.model, p.initial, p.goalConfigurations.front(),
                                             afford::Vector(), loop);
    afford::ValidationModel vm(p.collision);
    afford::ValidationData vd(vm);
    afford::PathValidationRequest request;
    request.method = afford::ValidationMethod::Discretized;
    request.step = parameters().getDouble("validation_step");
    // The objects standing on the table touch it: skip what the transition keeps fixed.
    const afford::CollisionFilters filters(*p.graph, *p.collision);
    request.ignoredPairs = &filters.transition(loop);
    afford::PathValidationResult result;
    afford::validatePath(vm, vd, *path, request, result);
    auto& stats = mutableStatistics();
    stats.iterations = 1;
    stats.nodes = 2;
    stats.time = watch.elapsed();
    if (progress) progress({1, 2, 1, 1, 1, watch.elapsed()});
    if (!result.valid()) return afford::PlannerStatus::IterationLimit;
    setSolution(afford::PathVector::create({path}));
    return afford::PlannerStatus::Solved;
  }
};

afford::Planner* create() {
  return new StraightPlanner();
}

const AffordPluginFactory factories[] = {{"test-straight", AFFORD_PLUGIN_PLANNER, "1.0",
                                          "straight transit (test fixture)", &create, nullptr}};

}  // namespace

AFFORD_DEFINE_PLUGIN("afford-test-straight", factories)
