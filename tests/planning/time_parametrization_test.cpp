#include "afford/planning/time_parametrization.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "afford/cell/examples.hpp"
#include "afford/graph/graph.hpp"
#include "afford/model/builder.hpp"
#include "afford/model/configuration.hpp"
#include "afford/planning/path.hpp"
#include "afford/planning/problem_builder.hpp"
#include "test_support.hpp"

namespace afford {
namespace {

// One prismatic joint along x with the given limits (acceleration +inf: none given).
std::shared_ptr<const Model> slider(double vmax, double amax) {
  RobotDescription r =
      test::serialChain("slider", {JointType::Prismatic}, {SE3()}, {Vector3::UnitX()});
  r.joints[0].limits.lower = {-1.0};
  r.joints[0].limits.upper = {1.0};
  r.joints[0].limits.velocity = vmax;
  r.joints[0].limits.acceleration = amax;
  return ModelBuilder().add("s", r).build();
}

Vector q1(double x) {
  return Vector::Constant(1, x);
}

// Rest-to-rest minimum time over distance d: trapezoid when d ≥ v²/a, else triangle.
double analyticDuration(double d, double v, double a) {
  return d >= v * v / a ? d / v + v / a : 2.0 * std::sqrt(d / a);
}

// |v| ≤ vmax at every sample and |Δv / Δt| ≤ amax between samples with distinct times.
void expectWithinLimits(const Model& model, const Trajectory& tr,
                        const TimeParametrizationOptions& o) {
  Vector vmax, amax;
  effectiveLimits(model, o, vmax, amax);
  for (std::size_t k = 0; k < tr.size(); ++k) {
    for (int j = 0; j < model.nv; ++j) {
      if (std::isfinite(vmax[j])) {
        ASSERT_LE(std::abs(tr.velocities[k][j]), vmax[j] * (1 + 1e-9)) << "sample " << k;
      }
    }
    if (k == 0) continue;
    ASSERT_GE(tr.times[k], tr.times[k - 1]) << "time goes back at " << k;
    const double dt = tr.times[k] - tr.times[k - 1];
    if (dt <= 0) continue;
    for (int j = 0; j < model.nv; ++j) {
      if (std::isfinite(amax[j])) {
        ASSERT_LE(std::abs(tr.velocities[k][j] - tr.velocities[k - 1][j]) / dt,
                  amax[j] * (1 + 1e-9))
            << "interval " << k << ", coordinate " << j;
      }
    }
  }
}

TEST(TimeParametrization, StraightPrismaticMatchesTheAnalyticTrapezoidAndTriangle) {
  const double vmax = 0.5, amax = 2.0;
  const auto model = slider(vmax, amax);
  for (double d : {0.8, 0.1}) {  // 0.8 ≥ v²/a = 0.125: trapezoid; 0.1: triangle
    SCOPED_TRACE(d);
    const auto path = PathVector::create({StraightPath::create(model, q1(-0.4), q1(-0.4 + d))});
    const double expected = analyticDuration(d, vmax, amax);
    double previousError = std::numeric_limits<double>::infinity();
    for (double step : {0.01, 0.001}) {
      TimeParametrizationOptions o;
      o.step = step;
      const Trajectory tr = timeParametrize(*path, nullptr, o);
      expectWithinLimits(*model, tr, o);
      const double error = tr.duration - expected;
      std::cout << "d " << d << " step " << step << ": " << tr.duration << " s (analytic "
                << expected << ")\n";
      // Never faster than the optimum; the discrete profile loses O(step) near the switch.
      EXPECT_GE(error, -1e-9);
      EXPECT_LT(error, 4.0 * step / vmax);
      EXPECT_LE(error, previousError + 1e-9);
      previousError = error;
      EXPECT_EQ(tr.slowdown, 1.0);
      EXPECT_DOUBLE_EQ(tr.velocities.front()[0], 0.0);
      EXPECT_DOUBLE_EQ(tr.velocities.back()[0], 0.0);
      EXPECT_NEAR(tr.configurations.back()[0], -0.4 + d, 1e-12);
    }
  }
}

TEST(TimeParametrization, MissingAccelerationUsesTheDefault) {
  const auto model = slider(0.5, std::numeric_limits<double>::infinity());
  const auto path = PathVector::create({StraightPath::create(model, q1(-0.4), q1(0.4))});
  TimeParametrizationOptions o;
  o.step = 0.001;
  o.defaultAcceleration = 1.0;
  const Trajectory tr = timeParametrize(*path, nullptr, o);
  expectWithinLimits(*model, tr, o);
  EXPECT_NEAR(tr.duration, analyticDuration(0.8, 0.5, 1.0), 4.0 * o.step / 0.5);
}

// The task's speed scaling (TaskModel::velocityScaling, timeParametrizationOptions): on a path
// the velocity limit decides (acceleration 10^4), velocity scaling s makes it last d / (s·v); with
// the acceleration scaled by s² the whole profile is the unscaled one slowed down by s.
TEST(TimeParametrization, SpeedScalingSlowsTheTrajectoryWithinTheScaledLimits) {
  const double d = 0.8;
  for (const auto& [amax, squared] : {std::pair{1e4, false}, std::pair{2.0, true}}) {
    SCOPED_TRACE(amax);
    const auto model = slider(0.5, amax);
    const auto path = PathVector::create({StraightPath::create(model, q1(-0.4), q1(-0.4 + d))});
    TimeParametrizationOptions full;
    full.step = 0.001;
    const double unscaled = timeParametrize(*path, nullptr, full).duration;
    for (double s : {0.5, 0.2}) {
      SCOPED_TRACE(s);
      TaskModel task;
      task.velocityScaling = s;
      task.accelerationScaling = squared ? s * s : 1.0;
      TimeParametrizationOptions o = timeParametrizationOptions(task);
      o.step = full.step;
      const Trajectory tr = timeParametrize(*path, nullptr, o);
      for (std::size_t k = 0; k < tr.size(); ++k)
        ASSERT_LE(std::abs(tr.velocities[k][0]), s * 0.5 * (1 + 1e-9)) << "sample " << k;
      expectWithinLimits(*model, tr, o);
      EXPECT_GT(tr.duration, unscaled);
      if (squared) {
        EXPECT_GE(tr.duration, unscaled / s * (1 - 1e-9));
      }
      if (squared) {
        EXPECT_NEAR(tr.duration, unscaled / s, 1e-6 * unscaled / s);
      } else {
        // Velocity-limited: the cruise at s·v, d / (s·v), within the profile's discretization
        // near the stops (which does not scale with 1/s: 3 % of the unscaled duration).
        EXPECT_NEAR(tr.duration, d / (s * 0.5), 0.02 * d / (s * 0.5));
      }
    }
  }
}

TEST(TimeParametrization, BadOptionsAreRefused) {
  const auto model = slider(0.5, 1.0);
  const auto path = PathVector::create({StraightPath::create(model, q1(0), q1(0.2))});
  TimeParametrizationOptions o;
  o.step = 0;
  EXPECT_THROW(timeParametrize(*path, nullptr, o), std::invalid_argument);
  o = TimeParametrizationOptions();
  o.gripperCloseDuration = -1;
  EXPECT_THROW(timeParametrize(*path, nullptr, o), std::invalid_argument);
}

// A labelled path through the pick-place graph: transit, the grasp chain, transfer, the
// release chain, transit. Straight arm motions (time parametrization reads labels only).
class EventsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ProblemOptions po;
    po.computeAcm = false;
    // A gripper without finger joints: its dwells hold the whole configuration, two samples
    // each (the fingers' motion in the dwells is trajectory_export_test's).
    CellDescription cell = exampleCell("pick-place");
    cell.parts[0].annotations = annotationsOf(cell.parts[0]);
    for (GripperAnnotation& gripper : cell.parts[0].annotations->grippers) gripper.fingers.clear();
    problem_ = buildProblem(cell, ImportOptions(), po);
    const Graph& g = *problem_->graph;
    for (const WaypointChain& c : g.chains())
      if (c.kind == TransitionKind::Grasp && c.edges.size() >= 3 && grasp_ < 0)
        grasp_ = static_cast<int>(&c - g.chains().data());
    ASSERT_GE(grasp_, 0);
    const WaypointChain& grasp = g.chain(grasp_);
    for (const WaypointChain& c : g.chains())
      if (c.kind == TransitionKind::Release && c.grasp == grasp.grasp && c.from == grasp.to)
        release_ = static_cast<int>(&c - g.chains().data());
    ASSERT_GE(release_, 0);
    std::vector<int> labels{*g.findTransition("loop | f")};
    for (int e : grasp.edges) labels.push_back(e);
    for (const Transition& t : g.transitions())
      if (t.kind == TransitionKind::Transfer && t.from == grasp.to && t.to == grasp.to)
        labels.push_back(static_cast<int>(&t - g.transitions().data()));
    ASSERT_EQ(labels.size(), grasp.edges.size() + 2);
    for (int e : g.chain(release_).edges) labels.push_back(e);
    labels.push_back(labels.front());
    labels_ = labels;

    const Model& m = *problem_->model;
    const int pan = m.joints[m.jointIndex("arm/shoulder_pan_joint")].idxQ;
    const int lift = m.joints[m.jointIndex("arm/shoulder_lift_joint")].idxQ;
    std::vector<PathPtr> segments;
    Vector q = problem_->initial;
    for (std::size_t k = 0; k < labels.size(); ++k) {
      Vector next = q;
      next[pan] += (k % 2 ? -0.3 : 0.4);
      next[lift] += 0.05 * (k % 3 == 0 ? 1 : -1);
      segments.push_back(StraightPath::create(problem_->model, q, next, Vector(), labels[k]));
      q = next;
    }
    path_ = PathVector::create(segments);
  }
  std::shared_ptr<const Problem> problem_;
  int grasp_ = -1, release_ = -1;
  std::vector<int> labels_;
  PathVector::Ptr path_;
};

TEST_F(EventsTest, StopsAtEventsAddsOneDwellPerEventAndKeepsLimits) {
  const Graph& g = *problem_->graph;
  TimeParametrizationOptions o;
  o.step = 0.01;
  o.gripperCloseDuration = 0.7;
  o.gripperOpenDuration = 0.3;
  const Trajectory tr = timeParametrize(*path_, problem_->graph.get(), o);
  expectWithinLimits(*problem_->model, tr, o);
  EXPECT_EQ(tr.slowdown, 1.0);

  // Exactly one close (grasp chain) and one open (release chain), of the chain's grasp.
  ASSERT_EQ(tr.events.size(), 2u);
  EXPECT_EQ(tr.events[0].kind, GripperEvent::Kind::Close);
  EXPECT_EQ(tr.events[1].kind, GripperEvent::Kind::Open);
  for (const GripperEvent& e : tr.events) {
    EXPECT_EQ(e.gripper, g.chain(grasp_).grasp.gripper);
    EXPECT_EQ(e.handle, g.chain(grasp_).grasp.handle);
  }
  EXPECT_DOUBLE_EQ(tr.events[0].duration, 0.7);
  EXPECT_DOUBLE_EQ(tr.events[1].duration, 0.3);

  // Zero velocity at every boundary where the kind or the held grasps change, and at the ends.
  std::vector<std::size_t> expectedStops;
  for (std::size_t i = 1; i < labels_.size(); ++i) {
    const Transition& a = g.transition(labels_[i - 1]);
    const Transition& b = g.transition(labels_[i]);
    if (a.kind != b.kind ||
        g.state(a.containingState).assignment != g.state(b.containingState).assignment)
      expectedStops.push_back(i);
  }
  for (std::size_t k = 0; k < tr.size(); ++k) {
    const bool boundary = k == 0 || k + 1 == tr.size() || tr.segments[k] != tr.segments[k - 1] ||
                          (k + 1 < tr.size() && tr.segments[k + 1] != tr.segments[k]);
    const bool isStop = std::binary_search(tr.stops.begin(), tr.stops.end(), k);
    if (isStop) {
      EXPECT_EQ(tr.velocities[k].norm(), 0.0) << k;
    }
    if (!boundary) {
      EXPECT_FALSE(isStop) << k;
    }
  }
  std::size_t stopBoundaries = 0;
  for (std::size_t k = 1; k < tr.size(); ++k)
    if (tr.segments[k] != tr.segments[k - 1] && tr.velocities[k].norm() == 0.0 &&
        tr.velocities[k - 1].norm() == 0.0) {
      ++stopBoundaries;
      EXPECT_TRUE(std::find(expectedStops.begin(), expectedStops.end(),
                            static_cast<std::size_t>(tr.segments[k])) != expectedStops.end());
      EXPECT_TRUE(tr.configurations[k].isApprox(tr.configurations[k - 1], 1e-12));
    }
  EXPECT_EQ(stopBoundaries, expectedStops.size());
  // A motion continues (no stop) inside a run of one kind with the same grasps.
  EXPECT_LT(expectedStops.size(), labels_.size() - 1);

  // The dwell adds exactly its duration; event times are on the trajectory's stops.
  TimeParametrizationOptions none = o;
  none.gripperCloseDuration = none.gripperOpenDuration = 0.0;
  const Trajectory fast = timeParametrize(*path_, problem_->graph.get(), none);
  EXPECT_NEAR(tr.duration - fast.duration, 1.0, 1e-9);
  for (const GripperEvent& e : tr.events) {
    const auto it = std::find_if(tr.times.begin(), tr.times.end(),
                                 [&](double t) { return std::abs(t - e.time) < 1e-12; });
    ASSERT_NE(it, tr.times.end());
    const std::size_t k = static_cast<std::size_t>(it - tr.times.begin());
    EXPECT_EQ(tr.velocities[k].norm(), 0.0);
    ASSERT_LT(k + 1, tr.size());
    EXPECT_NEAR(tr.times[k + 1] - tr.times[k], e.duration, 1e-12);
  }
  EXPECT_DOUBLE_EQ(tr.duration, tr.times.back());
  std::cout << "pick-place labelled path: " << tr.size() << " samples, duration " << tr.duration
            << " s (" << fast.duration << " s without dwell), " << expectedStops.size()
            << " stops inside\n";
}

TEST_F(EventsTest, WithoutAGraphOnlyTheEndsStop) {
  const Trajectory tr = timeParametrize(*path_, nullptr);
  EXPECT_TRUE(tr.events.empty());
  ASSERT_EQ(tr.stops.size(), 2u);
  EXPECT_EQ(tr.stops.front(), 0u);
  EXPECT_EQ(tr.stops.back(), tr.size() - 1);
  for (std::size_t k = 1; k < tr.size(); ++k) EXPECT_GT(tr.times[k], tr.times[k - 1]);
}

TEST(TimeParametrization, CurvedPathOnACircleKeepsLimits) {
  // Two revolute joints; a path of short straight pieces along a circle in joint space.
  RobotDescription r = test::serialChain("arm", {JointType::Revolute, JointType::Revolute},
                                         {SE3(), SE3()}, {Vector3::UnitZ(), Vector3::UnitZ()});
  r.joints[0].limits.velocity = 1.0;
  r.joints[1].limits.velocity = 0.5;
  r.joints[0].limits.acceleration = 2.0;
  r.joints[1].limits.acceleration = 1.0;
  const auto model = ModelBuilder().add("a", r).build();
  std::vector<PathPtr> segments;
  auto point = [](double a) {
    Vector q(2);
    q << std::cos(a), std::sin(a);
    return q;
  };
  for (int k = 0; k < 40; ++k)
    segments.push_back(StraightPath::create(model, point(0.1 * k), point(0.1 * (k + 1))));
  const auto path = PathVector::create(segments);
  TimeParametrizationOptions o;
  o.step = 0.02;
  const Trajectory tr = timeParametrize(*path, nullptr, o);
  expectWithinLimits(*model, tr, o);
  EXPECT_GT(tr.duration, 0.0);
  std::cout << "circle: " << tr.size() << " samples, duration " << tr.duration << " s, slow-down "
            << tr.slowdown << "\n";
}

}  // namespace
}  // namespace afford
