// The planner contract (DESIGN §8.6): every planner module in the build's plugin folder, and
// the straight-planner fixture, must pass these tests. A new plugin is covered by being built.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>

#include "afford/cell/examples.hpp"
#include "afford/graph/graph.hpp"
#include "afford/model/configuration.hpp"
#include "afford/planning/path.hpp"
#include "afford/planning/plugin.hpp"
#include "afford/planning/problem_builder.hpp"

namespace afford {
namespace {

PluginRegistry& registry() {
  static PluginRegistry* r = [] {
    auto* reg = new PluginRegistry();  // lives as long as the process: planners outlive tests
    reg->loadModule(std::filesystem::path(AFFORD_TEST_PLUGIN_DIR) / "afford-test-straight.so");
    std::vector<std::string> errors;
    reg->loadFolders({AFFORD_BUILD_PLUGIN_DIR}, &errors);
    for (const auto& e : errors) ADD_FAILURE() << e;
    return reg;
  }();
  return *r;
}

std::vector<std::string> plannerNames() {
  std::vector<std::string> names;
  for (const auto& p : registry().planners()) names.push_back(p.name);
  return names;
}

// The easiest manipulation problem there is: pick-place where only the arm moves (a pan of the
// shoulder), given as a goal configuration in the start's leaf.
std::shared_ptr<const Problem> transitProblem() {
  static const std::shared_ptr<const Problem> problem = [] {
    ProblemOptions o;
    o.acm.samples = 300;
    const Cell cell = buildCell(exampleCell("pick-place"), ImportOptions());
    auto p = std::make_shared<Problem>(*buildProblem(cell, exampleCell("pick-place"), o));
    p->goalJointValues.clear();
    Vector goal = p->initial;
    goal[p->model->joints[p->model->jointIndex("arm/shoulder_pan_joint")].idxQ] += 0.3;
    p->goalConfigurations = {goal};
    return std::shared_ptr<const Problem>(p);
  }();
  return problem;
}

class PlannerContract : public ::testing::TestWithParam<std::string> {
 protected:
  std::shared_ptr<Planner> make() { return registry().createPlanner(GetParam()); }
};

TEST_P(PlannerContract, SpecsAndDeclaredParametersAreConsistent) {
  const auto p = make();
  EXPECT_EQ(p->specs().name, GetParam());
  for (const ParameterSpec& s : p->parameters().specs()) {
    SCOPED_TRACE(s.name);
    EXPECT_FALSE(s.help.empty()) << "every parameter needs help text";
    // The written default parses back to itself.
    p->editParameters().setFromString(s.name, formatParameterValue(s.defaultValue));
    EXPECT_EQ(p->parameters().get(s.name), s.defaultValue);
    if (s.type == ParameterType::Double && std::isfinite(s.maximum)) {
      EXPECT_THROW(p->editParameters().set(s.name, s.maximum + 1.0), std::invalid_argument);
    }
    if (s.type == ParameterType::Int && std::isfinite(s.maximum)) {
      EXPECT_THROW(p->editParameters().set(s.name, static_cast<std::int64_t>(s.maximum) + 1),
                   std::invalid_argument);
    }
  }
}

TEST_P(PlannerContract, PreconditionsAreChecked) {
  const auto p = make();
  EXPECT_THROW(p->solve(StopCondition()), std::logic_error);
  EXPECT_THROW(p->setup(nullptr, 1), std::invalid_argument);
  auto bad = std::make_shared<Problem>(*transitProblem());
  bad->initial[0] = std::numeric_limits<double>::quiet_NaN();
  try {
    p->setup(bad, 1);
    FAIL() << "a NaN start was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("q[0]"), std::string::npos) << e.what();
  }
  auto noGoal = std::make_shared<Problem>(*transitProblem());
  noGoal->goalConfigurations.clear();
  EXPECT_THROW(p->setup(noGoal, 1), std::invalid_argument);
  p->setup(transitProblem(), 1);
  EXPECT_THROW(p->editParameters(), std::logic_error);  // frozen while set up
  StopCondition negative;
  negative.timeLimit = -1.0;
  EXPECT_THROW(p->solve(negative), std::invalid_argument);
  p->clear();
  EXPECT_FALSE(p->isSetup());
  EXPECT_NO_THROW(p->editParameters());
}

TEST_P(PlannerContract, SolvesATransitProblemWithALabelledPath) {
  const auto p = make();
  p->setup(transitProblem(), 7);
  StopCondition stop;
  stop.maxIterations = 2000;
  int reports = 0;
  const PlannerStatus s = p->solve(stop, [&](const Progress&) { ++reports; });
  ASSERT_EQ(s, PlannerStatus::Solved) << toString(s);
  const auto& path = p->solution();
  ASSERT_TRUE(path);
  const Model& m = *transitProblem()->model;
  EXPECT_LT(difference(m, path->initial(), transitProblem()->initial).norm(), 1e-6);
  EXPECT_LT(difference(m, path->end(), transitProblem()->goalConfigurations[0]).norm(), 1e-6);
  const int nt = static_cast<int>(transitProblem()->graph->transitions().size());
  const auto flat = path->flatten();
  for (const auto& seg : flat->segments()) {
    EXPECT_GE(seg->transition(), 0);
    EXPECT_LT(seg->transition(), nt);
  }
  EXPECT_GE(p->statistics().iterations, 1);
  EXPECT_GE(reports, 1) << "a solve reports progress at least once";
}

TEST_P(PlannerContract, CancelledBeforeStartReturnsCancelled) {
  const auto p = make();
  p->setup(transitProblem(), 3);
  std::atomic<bool> cancel{true};
  StopCondition stop;
  stop.cancel = &cancel;
  EXPECT_EQ(p->solve(stop), PlannerStatus::Cancelled);
  EXPECT_FALSE(p->solution());
}

TEST_P(PlannerContract, SameSeedSamePath) {
  const auto a = make(), b = make();
  if (!a->specs().deterministic) GTEST_SKIP() << GetParam() << " declares itself non-deterministic";
  StopCondition stop;
  stop.maxIterations = 2000;
  a->setup(transitProblem(), 11);
  b->setup(transitProblem(), 11);
  ASSERT_EQ(a->solve(stop), PlannerStatus::Solved);
  ASSERT_EQ(b->solve(stop), PlannerStatus::Solved);
  ASSERT_EQ(a->solution()->length(), b->solution()->length());
  Vector qa, qb;
  for (int k = 0; k <= 20; ++k) {
    const double s = k / 20.0;
    a->solution()->evalNormalized(s, qa);
    b->solution()->evalNormalized(s, qb);
    EXPECT_EQ(qa, qb) << "at s = " << s;
  }
}

INSTANTIATE_TEST_SUITE_P(AllPlanners, PlannerContract, ::testing::ValuesIn(plannerNames()),
                         [](const auto& info) {
                           std::string n = info.param;
                           for (char& c : n)
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           return n;
                         });

}  // namespace
}  // namespace afford
