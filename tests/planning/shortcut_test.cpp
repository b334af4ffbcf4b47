// The "shortcut" optimizer plugin, loaded through the PluginRegistry (plugins/shortcut).
#include <gtest/gtest.h>

#include <filesystem>
#include <random>

#include "afford/cell/examples.hpp"
#include "afford/graph/graph.hpp"
#include "afford/model/configuration.hpp"
#include "afford/model/kinematics.hpp"
#include "afford/planning/collision_filter.hpp"
#include "afford/planning/path.hpp"
#include "afford/planning/plugin.hpp"
#include "afford/planning/problem_builder.hpp"
#include "afford/planning/solution_checker.hpp"
#include "afford/planning/time_parametrization.hpp"
#include "afford/planning/validation.hpp"
#include "grasp_ik.hpp"

namespace afford {
namespace {

class ShortcutTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    ProblemOptions o;
    o.acm.samples = 300;
    problem_ = buildProblem(exampleCell("pick-place"), ImportOptions(), o);
    registry_ = new PluginRegistry();
    registry_->loadModule(std::filesystem::path(AFFORD_SHORTCUT_DIR) / "afford-shortcut.so");
  }
  static void TearDownTestSuite() {
    delete registry_;
    registry_ = nullptr;
    problem_.reset();
  }

  const Model& model() const { return *problem_->model; }
  std::vector<int> armDofs() const {
    std::vector<int> dofs;
    for (const char* j : {"shoulder_pan_joint", "shoulder_lift_joint", "elbow_joint",
                          "wrist_1_joint", "wrist_2_joint", "wrist_3_joint"})
      dofs.push_back(model().joints[model().jointIndex(std::string("arm/") + j)].idxQ);
    return dofs;
  }

  // Collision-free configurations of the transition's leaf at `from` (the arm perturbed by up
  // to `spread` rad per joint, projected), joined by certified, validated constrained pieces.
  std::vector<PathPtr> zigzag(const Problem& problem, TransitionIndex t, const Vector& from,
                              int pieces, std::mt19937_64& rng, double spread = 0.6) const {
    const Graph& g = *problem_->graph;
    const auto solver = std::make_shared<const Solver>(g.pathSolver(t, &from));
    SolverData sdata(*solver);
    std::mt19937_64 hrng(1);
    ProjectorOptions po;
    po.hessianBound = estimateHessianBound(*solver, sdata, hrng);
    ValidationModel vm(problem.collision);
    ValidationData vd(vm);
    const CollisionFilters filters(g, *problem.collision);
    PathValidationRequest request;
    request.ignoredPairs = &filters.transition(t);
    std::uniform_real_distribution<double> u(-spread, spread);
    std::vector<PathPtr> out;
    Vector q = from;
    for (int attempt = 0; attempt < 2000 && static_cast<int>(out.size()) < pieces; ++attempt) {
      Vector next = q;
      for (int i : armDofs()) next[i] = from[i] + u(rng);
      clampToBounds(model(), next);
      if (!solver->solve(sdata, next).converged()) continue;
      ConfigurationValidationResult cr;
      if (!validateConfiguration(vm, vd, next, cr, 1e-9, &filters.transition(t))) continue;
      const auto straight = ConstrainedPath::create(solver, {q, next}, false, t, Vector());
      if (!straight) continue;
      const CertifyResult cert = certify(*straight, sdata, po);
      if (cert.status != ProjectionStatus::Complete) continue;
      PathValidationResult vr;
      if (!validatePath(vm, vd, *cert.path, request, vr)) continue;
      if (distance(model(), cert.path->end(), next) > 1e-9) continue;
      out.push_back(cert.path);
      q = cert.path->end();
    }
    return out;
  }

  // Labels with consecutive repeats collapsed.
  static std::vector<int> labelSequence(const PathVector& p) {
    std::vector<int> labels;
    const PathVector::Ptr flat = p.flatten();
    for (const PathPtr& s : flat->segments())
      if (labels.empty() || labels.back() != s->transition()) labels.push_back(s->transition());
    return labels;
  }

  // Each segment validated with the pairs its transition keeps fixed skipped.
  static void expectValidAtFineResolution(const Problem& problem, const PathVector& p) {
    ValidationModel vm(problem.collision);
    ValidationData vd(vm);
    const CollisionFilters filters(*problem.graph, *problem.collision);
    const PathVector::Ptr flat = p.flatten();
    for (const PathPtr& seg : flat->segments()) {
      PathValidationRequest request;
      request.chordStep = 0.01;
      if (seg->transition() >= 0) request.ignoredPairs = &filters.transition(seg->transition());
      PathValidationResult vr;
      EXPECT_TRUE(validatePath(vm, vd, *seg, request, vr))
          << toString(vr.status) << " at " << vr.invalidParameter << ": " << vr.message << " "
          << vr.pair.geometryName1 << " / " << vr.pair.geometryName2;
    }
  }

  static std::vector<Vector> samples(const PathVector& p, double step = 0.01) {
    std::vector<Vector> out;
    PathWorkspace ws;
    for (double t = 0; t <= p.length(); t += step) {
      Vector q;
      EXPECT_TRUE(p.eval(t, q, &ws));
      out.push_back(q);
    }
    return out;
  }

  std::shared_ptr<const PathVector> optimize(const Problem& problem, const PathVector::Ptr& path,
                                             std::uint64_t seed) const {
    auto opt = registry_->createOptimizer("shortcut");
    opt->editParameters().set("iterations", std::int64_t{60});
    return opt->optimize(problem, path, seed, StopCondition());
  }

  static std::shared_ptr<const Problem> problem_;
  static PluginRegistry* registry_;
};
std::shared_ptr<const Problem> ShortcutTest::problem_;
PluginRegistry* ShortcutTest::registry_ = nullptr;

TEST_F(ShortcutTest, IsRegisteredWithItsParameters) {
  const auto infos = registry_->optimizers();
  ASSERT_EQ(infos.size(), 1u);
  EXPECT_EQ(infos[0].name, "shortcut");
  auto opt = registry_->createOptimizer("shortcut");
  for (const char* p : {"iterations", "min_improvement", "leaf_tolerance", "validation_tolerance",
                        "chord_step", "hessian_samples", "radius_factor"})
    EXPECT_TRUE(opt->parameters().has(p)) << p;
  EXPECT_THROW(opt->editParameters().set("iterations", std::int64_t{0}), std::invalid_argument);
}

TEST_F(ShortcutTest, RefusesANullPathOrOneNotStartingAtTheInitialConfiguration) {
  auto opt = registry_->createOptimizer("shortcut");
  EXPECT_THROW(opt->optimize(*problem_, nullptr, 1, StopCondition()), std::invalid_argument);
  Vector elsewhere = problem_->initial;
  elsewhere[armDofs()[0]] += 0.2;
  const auto path = PathVector::create(
      {StraightPath::create(problem_->model, elsewhere, problem_->initial, Vector(),
                            *problem_->graph->findTransition("loop | f"))});
  EXPECT_THROW(opt->optimize(*problem_, path, 1, StopCondition()), std::invalid_argument);
}

TEST_F(ShortcutTest, ZigZagTransitGetsShorterAndKeepsItsSemantics) {
  const Graph& g = *problem_->graph;
  const TransitionIndex loop = *g.findTransition("loop | f");
  // The resting box touches the table: validation skips what the transit keeps fixed
  // (CollisionFilters), so the real problem is used as it is.
  const auto problem = problem_;
  const Joint& box = model().joints[model().jointIndex("box/root_joint")];
  std::mt19937_64 rng(7);
  const std::vector<PathPtr> pieces = zigzag(*problem, loop, problem->initial, 6, rng);
  ASSERT_EQ(pieces.size(), 6u) << "could not build the zig-zag transit";
  const auto path = PathVector::create(pieces);

  const auto a = optimize(*problem, path, 42);
  const auto b = optimize(*problem, path, 42);
  std::cout << "transit zig-zag: length " << path->length() << " -> " << a->length() << " ("
            << path->numSegments() << " -> " << a->numSegments() << " segments)\n";
  EXPECT_LE(a->length(), path->length() + 1e-12);
  EXPECT_LT(a->length(), 0.9 * path->length()) << "a zig-zag should shorten noticeably";
  EXPECT_LT(distance(model(), a->initial(), path->initial()), 1e-6);
  EXPECT_LT(distance(model(), a->end(), path->end()), 1e-6);
  EXPECT_EQ(labelSequence(*a), labelSequence(*path));
  expectValidAtFineResolution(*problem, *a);

  // The box is not grasped: its root joint never moves.
  for (const Vector& q : samples(*a))
    EXPECT_LT((q.segment(box.idxQ, box.nq) - problem->initial.segment(box.idxQ, box.nq))
                  .lpNorm<Eigen::Infinity>(),
              1e-9);

  // Same seed, same result.
  ASSERT_EQ(a->numSegments(), b->numSegments());
  EXPECT_EQ(a->length(), b->length());
  const auto sa = samples(*a, 0.05), sb = samples(*b, 0.05);
  ASSERT_EQ(sa.size(), sb.size());
  for (std::size_t k = 0; k < sa.size(); ++k) EXPECT_EQ(sa[k], sb[k]) << k;
}

TEST_F(ShortcutTest, ZigZagTransferGetsShorterKeepsTheGraspAndLeavesUnlabelledPieces) {
  // Start holding the box 10 cm above its place (a grasp found by IK), zig-zag in the
  // transfer loop (the box moves with the gripper), then an unlabelled piece that no shortcut
  // may touch. The optimizer is given a copy of the problem starting at the grasp.
  const Graph& g = *problem_->graph;
  const Model& m = model();
  std::mt19937_64 rng(11);
  Vector lifted = problem_->initial;
  const Joint& box = m.joints[m.jointIndex("box/root_joint")];
  lifted[box.idxQ + 2] += 0.1;
  std::optional<Vector> grasped;
  StateIndex state = -1;
  ValidationModel vm(problem_->collision);
  ValidationData vd(vm);
  for (StateIndex s = 0; s < static_cast<StateIndex>(g.states().size()) && !grasped; ++s) {
    const State& st = g.state(s);
    if (st.isWaypoint() || st.numberOfGrasps() != 1) continue;
    int gripper = -1;
    for (std::size_t k = 0; k < st.assignment.size(); ++k)
      if (st.assignment[k] >= 0) gripper = static_cast<int>(k);
    const HandleAnnotation& handle = m.handles[st.assignment[gripper]];
    Data data(m);
    forwardKinematics(m, data, lifted);
    grasped = test::solveGraspIk(m, m.grippers[gripper], test::handlePlacement(m, data, handle),
                                 handle.mask, lifted, rng, [&](const Vector& q) {
                                   ConfigurationValidationResult r;
                                   return validateConfiguration(vm, vd, q, r);
                                 });
    if (grasped && g.contains(s, *grasped, 1e-6))
      state = s;
    else
      grasped.reset();
  }
  if (!grasped) GTEST_SKIP() << "no collision-free grasp of the lifted box found";
  TransitionIndex transfer = -1;
  for (TransitionIndex t : g.outgoing(state))
    if (g.transition(t).kind == TransitionKind::Transfer && g.transition(t).isLoop()) transfer = t;
  ASSERT_GE(transfer, 0);

  std::vector<PathPtr> pieces = zigzag(*problem_, transfer, *grasped, 5, rng, 0.3);
  ASSERT_EQ(pieces.size(), 5u) << "could not build the zig-zag transfer";
  // An unlabelled detour at the end: never shortcut (no transition to project on).
  const Vector q = pieces.back()->end();
  pieces.push_back(StraightPath::create(problem_->model, q, q, Vector(), -1));
  const auto path = PathVector::create(pieces);
  auto problem = std::make_shared<Problem>(*problem_);
  problem->initial = *grasped;

  const auto a = optimize(*problem, path, 3);
  const auto b = optimize(*problem, path, 3);
  std::cout << "transfer zig-zag: length " << path->length() << " -> " << a->length() << "\n";
  EXPECT_LE(a->length(), path->length() + 1e-12);
  EXPECT_LT(a->length(), path->length());
  EXPECT_LT(distance(m, a->initial(), path->initial()), 1e-6);
  EXPECT_LT(distance(m, a->end(), path->end()), 1e-6);
  EXPECT_EQ(labelSequence(*a), labelSequence(*path));
  EXPECT_EQ(a->segments().back(), path->segments().back()) << "the unlabelled piece was touched";
  expectValidAtFineResolution(*problem, *a);
  // The grasp holds all along (the transfer's path constraints, rhs from the start).
  const Solver solver = g.pathSolver(transfer, &*grasped);
  SolverData sd(solver);
  for (const Vector& x : samples(*a)) EXPECT_LT(solver.errorNorm(sd, x), 1e-6);
  EXPECT_EQ(a->length(), b->length());
}

// The grasp states a path stays in, in order (segment ends classified among grasp states; a
// repeat collapsed), read independently of the optimizer.
std::vector<StateIndex> graspStateSequence(const Graph& g, const PathVector& p) {
  std::vector<StateIndex> out;
  const PathVector::Ptr flat = p.flatten();
  auto add = [&](const Vector& q) {
    const auto s = g.stateOf(q, 1e-6, false);
    EXPECT_TRUE(s.has_value()) << "a segment end in no grasp state";
    if (s && (out.empty() || out.back() != *s)) out.push_back(*s);
  };
  add(flat->segments().front()->initial());
  for (const PathPtr& seg : flat->segments()) add(seg->end());
  return out;
}

// `flat` run backwards, each segment labelled with the transition that makes the same motion
// the other way (from its `to` to its `from` in the same containing state), as a planner
// labels the pieces it reverses.
PathVector::Ptr reversedWithReverseLabels(const Graph& g, const PathVector& flat) {
  std::vector<PathPtr> out;
  const auto& ts = g.transitions();
  for (auto it = flat.segments().rbegin(); it != flat.segments().rend(); ++it) {
    const auto* cp = dynamic_cast<const ConstrainedPath*>(it->get());
    EXPECT_NE(cp, nullptr) << "a segment that is not a constrained path";
    if (!cp) return nullptr;
    const Transition& t = g.transition((*it)->transition());
    int reverse = -1;
    for (int r = 0; r < int(ts.size()) && reverse < 0; ++r)
      if (!ts[r].isLevelSet() && ts[r].from == t.to && ts[r].to == t.from &&
          ts[r].containingState == t.containingState)
        reverse = r;
    EXPECT_GE(reverse, 0) << "no reverse of " << t.name;
    if (reverse < 0) return nullptr;
    std::vector<Vector> w(cp->waypoints().rbegin(), cp->waypoints().rend());
    out.push_back(ConstrainedPath::create(cp->sharedSolver(), std::move(w), cp->certified(),
                                          reverse, cp->weights()));
  }
  return PathVector::create(std::move(out), 1e-6);
}

// A pick-and-place solution followed by its own reverse and by itself again: the box goes to
// the goal, comes back to where it started and goes to the goal again. The detour back is two
// grasps and two releases that achieve nothing; the optimizer drops them, and what remains is
// a valid solution with one grasp and one release.
TEST_F(ShortcutTest, GraspsAndReleasesThatAchieveNothingAreRemoved) {
  // Without level-set transitions, every motion of the graph has a reverse.
  ProblemOptions o;
  o.acm.samples = 300;
  o.graph.levelSets = false;
  const auto problem = buildProblem(exampleCell("pick-place"), ImportOptions(), o);
  PluginRegistry planners;
  planners.loadModule(std::filesystem::path(AFFORD_MRRT_PLUGIN_DIR) / "afford-mrrt.so");
  auto planner = planners.createPlanner("mrrt");
  planner->setup(problem, 7);
  StopCondition stop;
  stop.maxIterations = 3000;
  stop.timeLimit = 60.0;  // a cap only: the iteration count decides
  ASSERT_EQ(planner->solve(stop), PlannerStatus::Solved);
  const PathVector::Ptr solution = planner->solution()->flatten();
  const PathVector::Ptr there = optimize(*problem, solution, 1)->flatten();
  const std::size_t steps = graspStateSequence(*problem->graph, *there).size();
  ASSERT_GE(steps, 3u) << "a pick and place goes through a grasp state and back";

  std::vector<PathPtr> detour = there->segments();
  const PathVector::Ptr back = reversedWithReverseLabels(*problem->graph, *there);
  ASSERT_TRUE(back);
  detour.insert(detour.end(), back->segments().begin(), back->segments().end());
  detour.insert(detour.end(), there->segments().begin(), there->segments().end());
  const PathVector::Ptr long_way = PathVector::create(detour, 1e-6);
  ASSERT_EQ(graspStateSequence(*problem->graph, *long_way).size(), 3 * steps - 2);
  const SolutionReport longReport = checkSolution(*problem, *long_way);
  ASSERT_TRUE(longReport.valid()) << longReport.toString();

  auto opt = registry_->createOptimizer("shortcut");
  opt->editParameters().set("iterations", std::int64_t{1});
  const auto optimized = opt->optimize(*problem, long_way, 1, StopCondition());
  EXPECT_EQ(graspStateSequence(*problem->graph, *optimized).size(), steps);
  const SolutionReport report = checkSolution(*problem, *optimized);
  EXPECT_TRUE(report.valid()) << report.toString();
  EXPECT_LT(optimized->length(), long_way->length());
  const Trajectory before = timeParametrize(*long_way, problem->graph.get());
  const Trajectory after = timeParametrize(*optimized, problem->graph.get());
  EXPECT_EQ(after.events.size(), before.events.size() / 3)
      << "one grasp and one release of the three of each";

  // revisit_attempts = 0 keeps every detour.
  opt->editParameters().set("revisit_attempts", std::int64_t{0});
  const auto kept = opt->optimize(*problem, long_way, 1, StopCondition());
  EXPECT_EQ(graspStateSequence(*problem->graph, *kept).size(), 3 * steps - 2);
}

}  // namespace
}  // namespace afford
