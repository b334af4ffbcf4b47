// Projection onto a 6-DoF grasp of a free-flying box by a UR5 (explicit and implicit), the same
// implicit constraint projected by OMPL's ompl::base::Constraint::project, and progressive
// projection of straight paths on the grasp manifold.
#include <benchmark/benchmark.h>

#include <chrono>

#include "afford/constraints/continuity.hpp"
#include "afford/model/configuration.hpp"
#include "ur5_model.hpp"

#ifdef AFFORD_HAVE_OMPL
#include <ompl/base/Constraint.h>
#endif

namespace afford {
namespace {

constexpr int kSamples = 2000;

// Google Benchmark's CSV reporter needs the same counters in every run: all start at 0.
void declareCounters(benchmark::State& state) {
  for (const char* c : {"success", "newton_it", "ompl_over_afford", "certified", "paths",
                        "samples_per_path", "us_per_path", "M"})
    state.counters[c] = 0.0;
}

const std::shared_ptr<const Model>& model() {
  static const auto m = test::ur5BoxTableModel();
  return m;
}

const std::vector<Vector>& randomConfigurations() {
  static const std::vector<Vector> qs = [] {
    std::mt19937_64 rng(2024);
    std::vector<Vector> out;
    for (int i = 0; i < kSamples; ++i) out.push_back(randomConfiguration(*model(), rng));
    return out;
  }();
  return qs;
}

void projectGrasp(benchmark::State& state, bool implicit) {
  const Solver solver(model(), grasp(*model(), "ur5/gripper", "box/handle", implicit));
  SolverData data(solver);
  const auto& qs = randomConfigurations();
  std::size_t i = 0;
  long ok = 0, n = 0;
  long iterations = 0;
  for (auto _ : state) {
    Vector q = qs[i++ % qs.size()];
    const SolverResult r = solver.solve(data, q);
    benchmark::DoNotOptimize(q.data());
    ok += r.converged();
    iterations += r.iterations;
    ++n;
  }
  declareCounters(state);
  state.counters["success"] = static_cast<double>(ok) / n;
  state.counters["newton_it"] = static_cast<double>(iterations) / n;
}

void BM_GraspProjectionExplicit(benchmark::State& state) {
  projectGrasp(state, false);
}
void BM_GraspProjectionImplicit(benchmark::State& state) {
  projectGrasp(state, true);
}
BENCHMARK(BM_GraspProjectionExplicit)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_GraspProjectionImplicit)->Unit(benchmark::kMicrosecond);

#ifdef AFFORD_HAVE_OMPL
// The implicit grasp as an OMPL constraint on R^12: six joint angles, the box position and its
// orientation as a rotation vector r (R = exp3(r)). The Jacobian is Afford's tangent Jacobian
// mapped to these coordinates: d p = R v, ω = Jexp3(r) dr with Jexp3 = Jlog3(r)⁻¹.
class OmplGrasp : public ompl::base::Constraint {
 public:
  explicit OmplGrasp(const Solver& solver)
      : ompl::base::Constraint(12, 6), solver_(solver), data_(solver) {}

  Vector toConfiguration(const Eigen::Ref<const Eigen::VectorXd>& x) const {
    Vector q(13);
    q.head<6>() = x.head<6>();
    q.segment<3>(6) = x.segment<3>(6);
    const Quaternion quat(exp3(x.segment<3>(9)));
    q.segment<4>(9) << quat.x(), quat.y(), quat.z(), quat.w();
    return q;
  }
  static Eigen::VectorXd fromConfiguration(const Vector& q) {
    Eigen::VectorXd x(12);
    x.head<9>() = q.head<9>();
    x.segment<3>(9) = log3(Quaternion(q[12], q[9], q[10], q[11]).toRotationMatrix());
    return x;
  }
  void function(const Eigen::Ref<const Eigen::VectorXd>& x,
                Eigen::Ref<Eigen::VectorXd> out) const override {
    const Vector q = toConfiguration(x);
    forwardKinematics(solver_.model(), data_.kinematics, q);
    Vector e;
    solver_.implicitError(data_, q, e);
    out = e;
  }
  void jacobian(const Eigen::Ref<const Eigen::VectorXd>& x,
                Eigen::Ref<Eigen::MatrixXd> out) const override {
    const Vector q = toConfiguration(x);
    forwardKinematics(solver_.model(), data_.kinematics, q);
    Vector e;
    Matrix J;
    solver_.reducedJacobian(data_, q, e, J);
    const Matrix3 R = exp3(x.segment<3>(9));
    out.leftCols<6>() = J.leftCols<6>();
    out.middleCols<3>(6) = J.middleCols<3>(6) * R.transpose();
    out.rightCols<3>() = J.rightCols<3>() * Jlog3(x.segment<3>(9)).inverse();
  }

 private:
  const Solver& solver_;
  mutable SolverData data_;
};

void BM_GraspProjectionImplicitOmpl(benchmark::State& state) {
  const Solver solver(model(), grasp(*model(), "ur5/gripper", "box/handle", true));
  OmplGrasp constraint(solver);
  constraint.setTolerance(solver.options().errorThreshold);
  constraint.setMaxIterations(solver.options().maxIterations);
  const auto& qs = randomConfigurations();
  std::vector<Eigen::VectorXd> xs;
  for (const Vector& q : qs) xs.push_back(OmplGrasp::fromConfiguration(q));
  std::size_t i = 0;
  long ok = 0, n = 0;
  const auto t0 = std::chrono::steady_clock::now();
  for (auto _ : state) {
    Eigen::VectorXd x = xs[i++ % xs.size()];
    ok += constraint.project(x);
    benchmark::DoNotOptimize(x.data());
    ++n;
  }
  const double omplTime =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() / n;
  // Afford's implicit solver on the same samples, in the same run.
  SolverData data(solver);
  const int m = static_cast<int>(qs.size());
  const auto t1 = std::chrono::steady_clock::now();
  for (int k = 0; k < m; ++k) {
    Vector q = qs[k];
    solver.solve(data, q);
    benchmark::DoNotOptimize(q.data());
  }
  const double affordTime =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count() / m;
  declareCounters(state);
  state.counters["success"] = static_cast<double>(ok) / n;
  state.counters["ompl_over_afford"] = omplTime / affordTime;
}
BENCHMARK(BM_GraspProjectionImplicitOmpl)->Unit(benchmark::kMicrosecond);
#endif

// 1,000 straight paths between grasp configurations a tangent step of norm `length` apart
// (state.range(0) / 10), progressive projection onto the implicit grasp.
void progressivePaths(benchmark::State& state, ProgressiveMode mode) {
  const Solver solver(model(), grasp(*model(), "ur5/gripper", "box/handle", true));
  SolverData data(solver);
  std::mt19937_64 rng(7);
  HessianBoundOptions ho;
  ho.samples = 100;
  ProjectorOptions o;
  o.mode = mode;
  o.hessianBound = estimateHessianBound(solver, data, rng, ho);
  const double length = state.range(0) / 10.0;
  std::vector<std::pair<Vector, Vector>> pairs;
  std::normal_distribution<double> normal(0.0, 1.0);
  const Model& m = *model();
  while (pairs.size() < 1000) {
    Vector q0 = randomConfiguration(m, rng);
    if (!solver.solve(data, q0).converged()) continue;
    Vector v(m.nv);
    for (int k = 0; k < m.nv; ++k) v[k] = normal(rng);
    Vector q1 = integrate(m, q0, length / v.norm() * v);
    if (!solver.solve(data, q1).converged()) continue;
    pairs.emplace_back(q0, q1);
  }
  long complete = 0, n = 0, samples = 0;
  const auto t0 = std::chrono::steady_clock::now();
  for (auto _ : state) {
    for (const auto& [q0, q1] : pairs) {
      const ProjectedPath p = projectProgressive(solver, data, q0, q1, o);
      complete += p.complete();
      samples += static_cast<long>(p.configurations.size());
      ++n;
    }
  }
  declareCounters(state);
  state.counters["paths"] = static_cast<double>(pairs.size());
  state.counters["certified"] = static_cast<double>(complete) / n;
  state.counters["samples_per_path"] = static_cast<double>(samples) / n;
  state.counters["M"] = o.hessianBound;
  state.counters["us_per_path"] =
      1e6 * std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() / n;
}

void BM_ProgressiveGraspPathsTowardsEnd(benchmark::State& state) {
  progressivePaths(state, ProgressiveMode::TowardsEnd);
}
void BM_ProgressiveGraspPathsFollowPath(benchmark::State& state) {
  progressivePaths(state, ProgressiveMode::FollowPath);
}
BENCHMARK(BM_ProgressiveGraspPathsTowardsEnd)
    ->Arg(5)
    ->Arg(20)
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ProgressiveGraspPathsFollowPath)
    ->Arg(5)
    ->Arg(20)
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace afford

BENCHMARK_MAIN();
