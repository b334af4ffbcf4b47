// The task's joint limit overrides (TaskModel::jointLimits, applyJointLimits) on the pick-place
// example: the model's limits become the overridden ones, bad overrides are refused naming the
// joint and the values, and the narrowed bound is what the sampler, the configuration
// validator and the solution checker use; the task's speed scaling reaches the Problem.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "afford/cell/examples.hpp"
#include "afford/graph/graph.hpp"
#include "afford/model/configuration.hpp"
#include "afford/planning/path.hpp"
#include "afford/planning/problem_builder.hpp"
#include "afford/planning/solution_checker.hpp"
#include "afford/planning/validation.hpp"

namespace afford {
namespace {

constexpr const char* kPan = "arm/shoulder_pan_joint";  // URDF: [-3.1416, 3.1416], 2 rad/s

ProblemOptions withoutMatrix() {
  ProblemOptions o;
  o.computeAcm = false;
  return o;
}

TEST(JointLimits, OverridesBecomeTheModelsLimits) {
  CellDescription cell = exampleCell("pick-place");
  cell.task.jointLimits = {{kPan, {-1.0}, {0.5}, {0.8}, {3.0}},
                           {"box/root_joint", {}, {}, {0.2, 0.2, 0.2, 1.0, 1.0, 1.0}, {}}};
  const Cell built = buildCell(cell, ImportOptions());
  const Model& m = *built.model;
  const Joint& pan = m.joints[m.jointIndex(kPan)];
  EXPECT_EQ(m.lowerPositionLimit[pan.idxQ], -1.0);
  EXPECT_EQ(m.upperPositionLimit[pan.idxQ], 0.5);
  EXPECT_EQ(m.velocityLimit[pan.idxV], 0.8);
  EXPECT_EQ(m.accelerationLimit[pan.idxV], 3.0);
  const Joint& box = m.joints[m.jointIndex("box/root_joint")];
  EXPECT_EQ(m.velocityLimit[box.idxV], 0.2);
  EXPECT_EQ(m.velocityLimit[box.idxV + 5], 1.0);
  // The box's translation bounds are still its part's.
  EXPECT_EQ(m.lowerPositionLimit[box.idxQ], 0.0);
  EXPECT_EQ(m.upperPositionLimit[box.idxQ + 2], 1.2);
  // Joints without an override keep the URDF's.
  const Joint& elbow = m.joints[m.jointIndex("arm/elbow_joint")];
  EXPECT_EQ(m.upperPositionLimit[elbow.idxQ], 2.6);
  EXPECT_EQ(m.velocityLimit[elbow.idxV], 2.5);
}

TEST(JointLimits, BadOverridesAreRefusedNamingTheJointAndTheValues) {
  const Cell built = buildCell(exampleCell("pick-place"), ImportOptions());
  struct Bad {
    JointLimitOverride limits;
    std::vector<std::string> said;
  };
  const std::vector<Bad> cases = {
      {{"arm/shoulder_pan_jiont", {-1.0}, {1.0}, {}, {}}, {"did you mean '" + std::string(kPan)}},
      {{"arm/elbow_joint", {1.0}, {-1.0}, {}, {}},
       {"'arm/elbow_joint'", "coordinate 0", "lower 1 is above upper -1"}},
      {{"arm/elbow_joint", {-3.0}, {1.0}, {}, {}}, {"wider than the URDF's limits [-2.6, 2.6]"}},
      {{"arm/elbow_joint", {std::nan("")}, {1.0}, {}, {}}, {"lower[0]", "not a finite number"}},
      {{"arm/elbow_joint", {}, {}, {5.0}, {}}, {"velocity", "above the URDF's 2.5"}},
      {{"arm/elbow_joint", {}, {}, {0.0}, {}}, {"must be > 0"}},
      {{"arm/elbow_joint", {}, {}, {1.0, 1.0}, {}}, {"one per velocity coordinate (1)"}},
      {{"arm/elbow_joint", {}, {}, {}, {-2.0}}, {"acceleration", "must be > 0"}},
      {{"box/root_joint", {0, 0, 0}, {1, 1, 1}, {}, {}}, {"free root's translation bounds"}},
      {{"arm/right_finger_joint", {}, {}, {0.05}, {}}, {"mimic"}},
      {{"arm/elbow_joint", {-1.0}, {}, {}, {}}, {"one lower and one upper"}},
  };
  for (const Bad& c : cases) {
    SCOPED_TRACE(c.limits.joint);
    Model m = *built.model;
    try {
      applyJointLimits(m, {c.limits});
      ADD_FAILURE() << "accepted";
    } catch (const std::invalid_argument& e) {
      for (const std::string& s : c.said)
        EXPECT_NE(std::string(e.what()).find(s), std::string::npos) << e.what();
    }
    // Refused as a whole: a valid override given before the bad one is not applied either.
    Model n = *built.model;
    EXPECT_THROW(applyJointLimits(n, {{kPan, {-1.0}, {1.0}, {}, {}}, c.limits}),
                 std::invalid_argument);
    EXPECT_EQ(n.lowerPositionLimit, built.model->lowerPositionLimit);
    EXPECT_EQ(n.velocityLimit, built.model->velocityLimit);
  }
  Model m = *built.model;
  EXPECT_THROW(applyJointLimits(m, {{kPan, {}, {}, {1.0}, {}}, {kPan, {}, {}, {0.5}, {}}}),
               std::invalid_argument);  // given twice
}

// The narrowed bound is the one sampling, validation and the checker use: the URDF allows
// pan = 1.2, the override [-0.5, 0.5] does not.
TEST(JointLimits, TheSamplerTheValidatorAndTheCheckerUseTheNarrowedBound) {
  CellDescription urdf = exampleCell("pick-place");
  CellDescription narrowed = urdf;
  narrowed.task.jointLimits = {{kPan, {-0.5}, {0.5}, {}, {}}};
  // The box's translation bounds narrowed too (the part's, as the scene's bounds set them).
  narrowed.parts[2].rootLower = Vector3(0.3, -0.3, 0.4);
  narrowed.parts[2].rootUpper = Vector3(0.7, 0.3, 0.6);
  const auto wide = buildProblem(urdf, ImportOptions(), withoutMatrix());
  const auto narrow = buildProblem(narrowed, ImportOptions(), withoutMatrix());
  const Model& m = *narrow->model;
  const int pan = m.joints[m.jointIndex(kPan)].idxQ;
  const int box = m.joints[m.jointIndex("box/root_joint")].idxQ;

  std::mt19937_64 rng(11);
  double widest = 0.0;
  for (int k = 0; k < 2000; ++k) {
    const Vector q = randomConfiguration(m, rng);
    ASSERT_GE(q[pan], -0.5);
    ASSERT_LE(q[pan], 0.5);
    for (int axis = 0; axis < 3; ++axis) {
      ASSERT_GE(q[box + axis], narrowed.parts[2].rootLower[axis]);
      ASSERT_LE(q[box + axis], narrowed.parts[2].rootUpper[axis]);
    }
    widest = std::max(widest, std::abs(randomConfiguration(*wide->model, rng)[pan]));
  }
  EXPECT_GT(widest, 0.5) << "the URDF's bound is wider: the samples above show the override";

  Vector q = narrow->initial;
  q[pan] = 1.2;
  for (const auto& [problem, outOfBounds] : {std::pair{narrow, true}, std::pair{wide, false}}) {
    SCOPED_TRACE(outOfBounds ? "narrowed" : "URDF");
    const ValidationModel validation(problem->collision);
    ValidationData data(validation);
    ConfigurationValidationResult result;
    validateConfiguration(validation, data, q, result);
    EXPECT_EQ(result.status == Validity::OutOfBounds, outOfBounds) << result.message;
    if (outOfBounds) {
      EXPECT_NE(result.message.find(kPan), std::string::npos) << result.message;
    }

    const auto transit = *problem->graph->findTransition("loop | f");
    const auto path = PathVector::create(
        {StraightPath::create(problem->model, problem->initial, q, Vector(), transit)});
    SolutionCheckOptions o;
    o.checkGoal = false;
    const SolutionReport report = checkSolution(*problem, *path, o);
    EXPECT_EQ(report.count(ViolationKind::OutOfBounds) > 0, outOfBounds) << report.toString();
  }
}

TEST(JointLimits, TheTasksSpeedScalingIsTheProblemsAndIsChecked) {
  CellDescription cell = exampleCell("pick-place");
  cell.task.velocityScaling = 0.5;
  cell.task.accelerationScaling = 0.25;
  const auto problem = buildProblem(cell, ImportOptions(), withoutMatrix());
  EXPECT_EQ(problem->velocityScaling, 0.5);
  EXPECT_EQ(problem->accelerationScaling, 0.25);
  const TimeParametrizationOptions timing = timeParametrizationOptions(cell.task);
  EXPECT_EQ(timing.velocityScale, 0.5);
  EXPECT_EQ(timing.accelerationScale, 0.25);
  for (double bad : {0.0, -0.5, 1.5, std::nan("")}) {
    SCOPED_TRACE(bad);
    cell.task.velocityScaling = bad;
    try {
      timeParametrizationOptions(cell.task);
      ADD_FAILURE() << "accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("velocity scaling"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("(0, 1]"), std::string::npos) << e.what();
    }
    EXPECT_THROW(buildProblem(cell, ImportOptions(), withoutMatrix()), std::invalid_argument);
  }
}

}  // namespace
}  // namespace afford
