// The independent solution checker on the pick-place example: a hand-made correct solution
// (transit to the pregrasp of 'top', approach, lift, transfer, lower, retreat) is accepted, and
// hand-made wrong ones are rejected with the right violation kind.
#include "afford/planning/solution_checker.hpp"

#include <gtest/gtest.h>

#include <random>

#include "afford/cell/examples.hpp"
#include "afford/collision/collision.hpp"
#include "afford/graph/graph.hpp"
#include "afford/model/configuration.hpp"
#include "afford/model/kinematics.hpp"
#include "afford/planning/path.hpp"
#include "afford/planning/problem_builder.hpp"
#include "grasp_ik.hpp"

namespace afford {
namespace {

constexpr const char* kGripper = "arm/gripper";
constexpr const char* kHandle = "box/top";
constexpr const char* kHolding = "arm/gripper grasps box/top";

std::optional<Vector> project(const Solver& solver, Vector q) {
  SolverData data(solver);
  if (!solver.solve(data, q).converged()) return std::nullopt;
  return q;
}

class SolutionCheckerTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    ProblemOptions o;
    o.acm.samples = 1000;
    // The arm's gripper without finger joints: its fingers are not locked while planning, so
    // the hand-made paths may move them (as the checker must handle for such grippers).
    CellDescription cell = exampleCell("pick-place");
    for (CellPart& part : cell.parts) {
      part.annotations = annotationsOf(part);
      for (GripperAnnotation& g : part.annotations->grippers) g.fingers.clear();
    }
    problem_ = buildProblem(cell, ImportOptions(), o);
    buildGoodSolution();
  }
  static void TearDownTestSuite() {
    good_.clear();
    problem_.reset();
  }

  static const Model& model() { return *problem_->model; }
  static const Graph& graph() { return *problem_->graph; }

  static TransitionIndex transition(const std::string& name) {
    const auto t = graph().findTransition(name);
    EXPECT_TRUE(t.has_value()) << "no transition '" << name << "'";
    return t.value_or(0);
  }
  static std::string grasp(const char* suffix) {
    return std::string(kGripper) + " > " + kHandle + " | f #" + suffix;
  }
  static std::string release(const char* suffix) {
    return std::string(kGripper) + " < " + kHandle + " | " + kHolding + " #" + suffix;
  }
  static std::string loop(const std::string& state) { return "loop | " + state; }

  // Contacts at q other than the box touching the table (resting, penetration <= 1e-5).
  static bool collides(const Vector& q) {
    CollisionData cdata(*problem_->collision);
    Data data(model());
    CollisionRequest request;
    request.stopAtFirstCollision = false;
    request.enableContact = true;
    CollisionResult result;
    checkCollision(*problem_->collision, cdata, model(), data, q, request, result);
    for (const CollisionContact& c : result.contacts) {
      const bool boxTable =
          (c.bodyName1.rfind("box/", 0) == 0 && c.bodyName2.rfind("table/", 0) == 0) ||
          (c.bodyName2.rfind("box/", 0) == 0 && c.bodyName1.rfind("table/", 0) == 0);
      if (!(boxTable && !c.withinMarginOnly && c.penetrationDepth <= 1e-5)) return true;
    }
    return false;
  }

  // The arm holding the box (handle 'top') with the box's base at `boxPose`: IK for the
  // gripper from q, then the box placed by the holding state's explicit grasp.
  static std::optional<Vector> holdBoxAt(const SE3& boxPose, const Vector& q) {
    const GripperAnnotation& gripper = model().grippers[0];
    const HandleAnnotation* handle = nullptr;
    for (const HandleAnnotation& h : model().handles)
      if (h.name == kHandle) handle = &h;
    if (!handle) return std::nullopt;
    const SE3 target = boxPose * handle->position;  // handle on the box's base link
    const Solver holding = graph().pathSolver(transition(loop(kHolding)));
    std::mt19937_64 rng(7);
    std::optional<Vector> out;
    const auto ik =
        test::solveGraspIk(model(), gripper, target, handle->mask, q, rng, [&](const Vector& x) {
          out = project(holding, x);
          return out && !collides(*out);
        });
    if (!ik) return std::nullopt;
    return out;
  }

  static PathPtr straight(const Vector& a, const Vector& b, const std::string& t) {
    return StraightPath::create(problem_->model, a, b, Vector(), transition(t));
  }
  static PathPtr constrained(const std::vector<Vector>& waypoints, const std::string& t) {
    const TransitionIndex ti = transition(t);
    auto solver = std::make_shared<const Solver>(graph().pathSolver(ti, &waypoints.front()));
    return ConstrainedPath::create(solver, waypoints, false, ti, Vector());
  }

  static void buildGoodSolution() {
    const Vector& q0 = problem_->initial;
    const auto qPre = project(graph().targetSolver(transition(grasp("01")), &q0), q0);
    ASSERT_TRUE(qPre && !collides(*qPre)) << "pregrasp";
    const auto qGrasp = project(graph().targetSolver(transition(grasp("12")), &*qPre), *qPre);
    ASSERT_TRUE(qGrasp && !collides(*qGrasp)) << "grasp";
    const auto qLift = project(graph().targetSolver(transition(grasp("23")), &*qGrasp), *qGrasp);
    ASSERT_TRUE(qLift && !collides(*qLift)) << "lift";

    const Quaternion up = Quaternion::Identity();
    const Quaternion turned(Eigen::AngleAxisd(M_PI / 2, Vector3::UnitZ()));
    const auto qHigh = holdBoxAt(SE3(up, Vector3(0.45, 0.2, 0.56)), *qLift);
    ASSERT_TRUE(qHigh) << "box held high above its start";
    const auto qMiddle = holdBoxAt(SE3(up, Vector3(0.55, 0.0, 0.56)), *qHigh);
    ASSERT_TRUE(qMiddle) << "box held above the middle of the table";
    const auto qGoalHigh = holdBoxAt(SE3(turned, Vector3(0.6, -0.2, 0.53)), *qMiddle);
    ASSERT_TRUE(qGoalHigh) << "box held high above its goal";
    const auto qGoalPre = holdBoxAt(SE3(turned, Vector3(0.6, -0.2, 0.5)), *qGoalHigh);
    ASSERT_TRUE(qGoalPre) << "box held 5 cm above its goal";
    ASSERT_TRUE(graph().contains(
        *graph().findState(std::string("preplace ") + kGripper + " > " + kHandle + " | f"),
        *qGoalPre));
    const auto qGoalGrasp =
        project(graph().targetSolver(transition(release("32")), &*qGoalPre), *qGoalPre);
    ASSERT_TRUE(qGoalGrasp && !collides(*qGoalGrasp)) << "box put down";
    const auto qGoalPreg =
        project(graph().targetSolver(transition(release("21")), &*qGoalGrasp), *qGoalGrasp);
    ASSERT_TRUE(qGoalPreg && !collides(*qGoalPreg)) << "retreat";
    Vector qEnd = q0;  // the arm back home, the box where it was put
    const Joint& root = model().joints[model().jointIndex("box/root_joint")];
    qEnd.segment(root.idxQ, 7) = qGoalPreg->segment(root.idxQ, 7);

    good_ = {
        straight(q0, *qPre, grasp("01")),                             // transit to the pregrasp
        straight(*qPre, *qGrasp, grasp("12")),                        // approach
        constrained({*qGrasp, *qLift}, grasp("23")),                  // lift
        constrained({*qLift, *qHigh}, grasp("34")),                   // up
        constrained({*qHigh, *qMiddle, *qGoalHigh}, loop(kHolding)),  // transfer
        constrained({*qGoalHigh, *qGoalPre}, release("43")),          // down to the preplacement
        constrained({*qGoalPre, *qGoalGrasp}, release("32")),         // put down
        straight(*qGoalGrasp, *qGoalPreg, release("21")),             // open / retreat
        straight(*qGoalPreg, qEnd, release("10")),                    // transit home
    };
    qHigh_ = *qHigh;
    qGoalHigh_ = *qGoalHigh;
  }

  static PathVector::Ptr path(std::vector<PathPtr> segments) {
    return PathVector::create(std::move(segments), 1e-3);
  }

  static std::shared_ptr<const Problem> problem_;
  static std::vector<PathPtr> good_;
  static Vector qHigh_, qGoalHigh_;
};

std::shared_ptr<const Problem> SolutionCheckerTest::problem_;
std::vector<PathPtr> SolutionCheckerTest::good_;
Vector SolutionCheckerTest::qHigh_, SolutionCheckerTest::qGoalHigh_;

TEST_F(SolutionCheckerTest, AcceptsAHandMadePickAndPlace) {
  ASSERT_EQ(good_.size(), 9u);
  const SolutionReport report = checkSolution(*problem_, *path(good_));
  EXPECT_TRUE(report.valid()) << report.toString();
  EXPECT_EQ(report.segments, 9u);
  EXPECT_GT(report.samples, 100u);
}

// An optimizer's shortcut inside one motion cuts it into pieces with one label: still valid.
// A piece cut out of a motion and labelled as the whole is not (it starts inside the motion).
TEST_F(SolutionCheckerTest, AMotionCutIntoPiecesWithOneLabelIsOneMotion) {
  ASSERT_EQ(good_.size(), 9u);
  std::vector<PathPtr> cut;
  for (const PathPtr& segment : good_) {
    const double l = segment->length();
    for (double a : {0.0, 0.25, 0.5})
      cut.push_back(segment->extract(a * l, (a == 0.5 ? 1.0 : a + 0.25) * l));
  }
  const SolutionReport report = checkSolution(*problem_, *path(cut));
  EXPECT_TRUE(report.valid()) << report.toString();
  EXPECT_EQ(report.segments, 27u);

  // A motion stopped half way: its last piece ends outside the target state.
  const double l1 = good_[1]->length();
  const std::vector<PathPtr> halfWay = {good_[0], good_[1]->extract(0.0, 0.25 * l1),
                                        good_[1]->extract(0.25 * l1, 0.5 * l1)};
  SolutionCheckOptions o;
  o.checkGoal = false;
  const SolutionReport stopped = checkSolution(*problem_, *path(halfWay), o);
  ASSERT_EQ(stopped.count(ViolationKind::EndNotInState), 1u) << stopped.toString();
  for (const Violation& v : stopped.violations) {
    if (v.kind == ViolationKind::EndNotInState) {
      EXPECT_EQ(v.segment, 2) << stopped.toString();
    }
  }
}

TEST_F(SolutionCheckerTest, ATeleportingObjectIsRejected) {
  // The approach starts with the box 5 cm away from where the transit left it (the path is
  // built with a loose join tolerance, as a buggy planner could).
  ASSERT_EQ(good_.size(), 9u);
  const Joint& root = model().joints[model().jointIndex("box/root_joint")];
  Vector a = good_[1]->initial(), b = good_[1]->end();
  a[root.idxQ + 1] -= 0.05;
  b[root.idxQ + 1] -= 0.05;
  const PathVector::Ptr teleport = PathVector::create({good_[0], straight(a, b, grasp("12"))}, 1.0);
  SolutionCheckOptions o;
  o.checkGoal = false;
  const SolutionReport report = checkSolution(*problem_, *teleport, o);
  ASSERT_EQ(report.count(ViolationKind::Discontinuity), 1u) << report.toString();
  for (const Violation& v : report.violations) {
    EXPECT_EQ(v.segment, 1) << report.toString();
    if (v.kind == ViolationKind::Discontinuity) {
      EXPECT_NE(v.details.find("box/root_joint"), std::string::npos) << v.details;
    }
  }
}

TEST_F(SolutionCheckerTest, ASlidingObjectIsRejected) {
  // A transit in which the box, held by nothing, slides 10 cm along y.
  const Vector& q0 = problem_->initial;
  Vector q1 = q0;
  q1[model().joints[model().jointIndex("box/root_joint")].idxQ + 1] -= 0.1;
  const SolutionReport report = checkSolution(*problem_, *path({straight(q0, q1, loop("f"))}));
  EXPECT_EQ(report.count(ViolationKind::ObjectMoved), 1u) << report.toString();
  EXPECT_NE(report.toString().find("box/root_joint"), std::string::npos) << report.toString();
}

TEST_F(SolutionCheckerTest, ADriftingGraspIsRejected) {
  // The transfer as a straight path: arm joints and box pose interpolated separately, so the
  // box slides relative to the gripper between the (consistent) ends.
  std::vector<PathPtr> segments(good_.begin(), good_.end());
  ASSERT_EQ(segments.size(), 9u);
  segments[4] = straight(qHigh_, qGoalHigh_, loop(kHolding));
  const SolutionReport report = checkSolution(*problem_, *path(segments));
  EXPECT_EQ(report.count(ViolationKind::GraspDrift), 1u) << report.toString();
  for (const Violation& v : report.violations) EXPECT_EQ(v.segment, 4) << report.toString();
}

TEST_F(SolutionCheckerTest, FingersClosingOnTheHeldObjectAreToleratedOnlyWhenAsked) {
  // The transfer with the fingers closed in the middle: they cut into the box they hold.
  ASSERT_EQ(good_.size(), 9u);
  const auto* transfer = dynamic_cast<const ConstrainedPath*>(good_[4].get());
  ASSERT_NE(transfer, nullptr);
  std::vector<Vector> waypoints = transfer->waypoints();
  ASSERT_EQ(waypoints.size(), 3u);
  waypoints[1][model().joints[model().jointIndex("arm/left_finger_joint")].idxQ] = 0.0;
  std::vector<PathPtr> segments(good_.begin(), good_.end());
  segments[4] = constrained(waypoints, loop(kHolding));
  const auto closing = path(segments);
  EXPECT_TRUE(checkSolution(*problem_, *closing).valid())
      << checkSolution(*problem_, *closing).toString();
  SolutionCheckOptions strict;
  strict.tolerateGripperContacts = false;
  const SolutionReport report = checkSolution(*problem_, *closing, strict);
  EXPECT_GE(report.count(ViolationKind::Collision), 1u) << report.toString();
  EXPECT_NE(report.toString().find("finger_link' / 'box/base_link"), std::string::npos)
      << report.toString();
  for (const Violation& v : report.violations)
    EXPECT_TRUE(v.kind == ViolationKind::Collision && v.segment == 4) << report.toString();
}

TEST_F(SolutionCheckerTest, ACollisionBetweenSamplesIsRejected) {
  // Two collision-free arm configurations whose straight transit between them passes through
  // the table (found among random arm configurations, box where it starts).
  const Vector& q0 = problem_->initial;
  std::mt19937_64 rng(3);
  const Joint& root = model().joints[model().jointIndex("box/root_joint")];
  const auto randomArm = [&] {
    Vector q = randomConfiguration(model(), rng);
    q.segment(root.idxQ, 7) = q0.segment(root.idxQ, 7);
    return q;
  };
  const auto throughTable = [&](const Vector& q) {
    CollisionData cdata(*problem_->collision);
    Data data(model());
    CollisionResult result;
    CollisionRequest request;
    request.stopAtFirstCollision = false;
    checkCollision(*problem_->collision, cdata, model(), data, q, request, result);
    for (const CollisionContact& c : result.contacts)
      if (c.bodyName1.rfind("table/", 0) == 0 || c.bodyName2.rfind("table/", 0) == 0) return true;
    return false;
  };
  PathPtr through;
  for (int i = 0; i < 5000 && !through; ++i) {
    const Vector a = randomArm(), b = randomArm();
    if (collides(a) || collides(b)) continue;
    if (throughTable(interpolate(model(), a, b, 0.5))) through = straight(a, b, loop("f"));
  }
  ASSERT_TRUE(through) << "no pair of configurations found";
  SolutionCheckOptions o;
  o.checkGoal = false;
  const SolutionReport report = checkSolution(*problem_, *path({through}), o);
  EXPECT_EQ(report.count(ViolationKind::Collision), 1u) << report.toString();
  EXPECT_NE(report.toString().find("table/"), std::string::npos) << report.toString();
  // Nothing else but the start (it is not the initial configuration).
  for (const Violation& v : report.violations)
    EXPECT_TRUE(v.kind == ViolationKind::Collision || v.kind == ViolationKind::WrongStart)
        << report.toString();
}

TEST_F(SolutionCheckerTest, AReleaseInMidAirIsRejected) {
  // Up to the transfer's end, then the level-set release with the box 15 cm above the table.
  std::vector<PathPtr> segments(good_.begin(), good_.begin() + 5);
  segments.push_back(
      straight(qGoalHigh_, qGoalHigh_,
               std::string(kGripper) + " < " + kHandle + " | " + kHolding + " | ls"));
  SolutionCheckOptions o;
  o.checkGoal = false;
  const SolutionReport report = checkSolution(*problem_, *path(segments), o);
  EXPECT_EQ(report.count(ViolationKind::UnstableRelease), 1u) << report.toString();
  EXPECT_EQ(report.count(ViolationKind::EndNotInState), 1u) << report.toString();
  for (const Violation& v : report.violations) EXPECT_EQ(v.segment, 5) << report.toString();
}

TEST_F(SolutionCheckerTest, ATransitionThatDoesNotLeaveTheStartStateIsRejected) {
  // The transit to the pregrasp labelled as the transfer loop of the holding state.
  std::vector<PathPtr> segments(good_.begin(), good_.end());
  segments[0] = straight(problem_->initial, good_[0]->end(), loop(kHolding));
  const SolutionReport report = checkSolution(*problem_, *path(segments));
  EXPECT_GE(report.count(ViolationKind::StartNotInState), 1u) << report.toString();
  EXPECT_EQ(report.count(ViolationKind::StateSequence), 1u) << report.toString();  // then #12
  EXPECT_NE(report.toString().find(kHolding), std::string::npos);
}

TEST_F(SolutionCheckerTest, APathThatStopsBeforeTheGoalIsRejected) {
  const std::vector<PathPtr> segments(good_.begin(), good_.begin() + 3);  // box just lifted
  const SolutionReport report = checkSolution(*problem_, *path(segments));
  ASSERT_EQ(report.violations.size(), 1u) << report.toString();
  EXPECT_EQ(report.violations[0].kind, ViolationKind::GoalNotReached);
  EXPECT_NE(report.violations[0].details.find("box/root_joint"), std::string::npos);
}

TEST_F(SolutionCheckerTest, AnUnlabelledSegmentAndABadStepAreReported) {
  const Vector& q0 = problem_->initial;
  const auto p = PathVector::create({StraightPath::create(problem_->model, q0, q0)});
  SolutionCheckOptions o;
  o.checkGoal = false;
  EXPECT_EQ(checkSolution(*problem_, *p, o).count(ViolationKind::Unlabelled), 1u);
  o.step = 0.0;
  EXPECT_THROW(checkSolution(*problem_, *p, o), std::invalid_argument);
}

}  // namespace
}  // namespace afford
