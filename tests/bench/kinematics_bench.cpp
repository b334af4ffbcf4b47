// Forward kinematics and frame Jacobians of real robots (UR5, PR2 from ../shared/data), and
// the centre of mass with its Jacobian on Romeo (free-flying root, 82 links with inertials).
// Targets (single thread): UR5 forward kinematics <= 0.5 us, frame Jacobian <= 1 us; Romeo
// centre of mass + Jacobian <= 2 us.
#include <benchmark/benchmark.h>

#include "afford/io/import.hpp"
#include "afford/model/builder.hpp"
#include "afford/model/center_of_mass.hpp"
#include "afford/model/configuration.hpp"
#include "afford/model/kinematics.hpp"
#include "test_support.hpp"

namespace afford {
namespace {

struct Robot {
  std::shared_ptr<const Model> model;
  FrameIndex tool = -1;
};

// Loads a robot from ../shared/data; null model when the data are absent.
Robot loadRobot(const std::string& urdf, const std::string& tool,
                JointType root = JointType::Fixed) {
  const auto dir = test::sharedDataDir();
  if (!dir) return {};
  ImportOptions options;
  options.packageRoots = {*dir};
  options.loadVisualMeshes = false;
  const auto part = loadPart(*dir / urdf, std::nullopt, options);
  PartOptions po;
  po.rootJoint = root;
  po.rootLower = Vector3(-1, -1, 0);
  po.rootUpper = Vector3(1, 1, 2);
  ModelBuilder b;
  b.add("robot", part.robot, nullptr, po);
  Robot r;
  r.model = b.build();
  r.tool = r.model->frameIndex("robot/" + tool);
  return r;
}

const Robot& ur5() {
  static const Robot r =
      loadRobot("example-robot-data/robots/ur_description/urdf/ur5_gripper.urdf", "tool0");
  return r;
}
const Robot& pr2() {
  static const Robot r =
      loadRobot("example-robot-data/robots/pr2_description/urdf/pr2.urdf", "r_gripper_tool_frame");
  return r;
}

const Robot& romeo() {
  static const Robot r = loadRobot("example-robot-data/robots/romeo_description/urdf/romeo.urdf",
                                   "l_ankle", JointType::Floating);
  return r;
}

std::vector<Vector> samples(const Model& model, int n) {
  std::mt19937_64 rng(7);
  std::vector<Vector> out;
  for (int i = 0; i < n; ++i) out.push_back(randomConfiguration(model, rng));
  return out;
}

void forwardKinematicsBench(benchmark::State& state, const Robot& robot) {
  if (!robot.model) {
    state.SkipWithError("../shared/data absent");
    return;
  }
  Data data(*robot.model);
  const auto qs = samples(*robot.model, 256);
  std::size_t i = 0;
  for (auto _ : state) {
    forwardKinematics(*robot.model, data, qs[i++ & 255]);
    benchmark::DoNotOptimize(data.oMi.back());
  }
  state.counters["joints"] = static_cast<double>(robot.model->joints.size() - 1);
  state.counters["nv"] = robot.model->nv;
}

void frameJacobianBench(benchmark::State& state, const Robot& robot) {
  if (!robot.model) {
    state.SkipWithError("../shared/data absent");
    return;
  }
  Data data(*robot.model);
  const auto qs = samples(*robot.model, 256);
  Matrix6X J(6, robot.model->nv);
  std::size_t i = 0;
  for (auto _ : state) {
    // A frame Jacobian needs the joint placements at q: measured together, as used.
    forwardKinematics(*robot.model, data, qs[i++ & 255]);
    computeFrameJacobian(*robot.model, data, robot.tool, ReferenceFrame::LocalWorldAligned, J);
    benchmark::DoNotOptimize(J.data());
  }
  state.counters["nv"] = robot.model->nv;
}

// withKinematics: forward kinematics at each sample included (as a solver iteration uses it).
void centerOfMassBench(benchmark::State& state, const Robot& robot, bool withKinematics) {
  if (!robot.model) {
    state.SkipWithError("../shared/data absent");
    return;
  }
  const Model& m = *robot.model;
  const MassSelection all = MassSelection::ofPart(m, 0);
  Data data(m);
  const auto qs = samples(m, 256);
  Matrix3X J(3, m.nv);
  std::size_t i = 0;
  if (!withKinematics) forwardKinematics(m, data, qs[0]);
  for (auto _ : state) {
    if (withKinematics) forwardKinematics(m, data, qs[i++ & 255]);
    benchmark::DoNotOptimize(centerOfMassJacobian(m, data, all, J));
    benchmark::DoNotOptimize(J.data());
  }
  state.counters["joints"] = static_cast<double>(m.joints.size() - 1);
  state.counters["nv"] = m.nv;
}

BENCHMARK_CAPTURE(forwardKinematicsBench, UR5, ur5());
BENCHMARK_CAPTURE(frameJacobianBench, UR5_tool0, ur5());
BENCHMARK_CAPTURE(forwardKinematicsBench, PR2, pr2());
BENCHMARK_CAPTURE(frameJacobianBench, PR2_r_gripper, pr2());
BENCHMARK_CAPTURE(forwardKinematicsBench, Romeo, romeo());
BENCHMARK_CAPTURE(centerOfMassBench, Romeo_com_jacobian, romeo(), false);
BENCHMARK_CAPTURE(centerOfMassBench, Romeo_fk_com_jacobian, romeo(), true);

}  // namespace
}  // namespace afford

BENCHMARK_MAIN();
