// The `joint-trajectory` post-processor: a ROS trajectory_msgs/JointTrajectory message as YAML
// (what `ros2 topic pub` and FollowJointTrajectory action clients read), every sample a point
// with positions, velocities, accelerations and time_from_start; JointTrajectory has no I/O, so
// the gripper commands and sync points go to a second file, <program>.io.yaml, in time order.
#include <cmath>
#include <sstream>

#include "afford/planning/plugin.hpp"
#include "afford/planning/program_steps.hpp"

namespace {

using afford::ProgramStep;

constexpr int kDecimals = 9;  // 1e-9 rad: below any controller's resolution

std::string timeFromStart(double t) {
  const double sec = std::floor(t + 0.5e-9);
  const auto nanosec = static_cast<long long>(std::llround((t - sec) * 1e9));
  std::ostringstream os;
  os << "{sec: " << static_cast<long long>(sec) << ", nanosec: " << std::min(nanosec, 999999999LL)
     << "}";
  return os.str();
}

class JointTrajectoryPostProcessor : public afford::PostProcessor {
 public:
  JointTrajectoryPostProcessor()
      : PostProcessor({"joint-trajectory",
                       "ROS trajectory_msgs/JointTrajectory (YAML) and its gripper commands",
                       "ROS 2 (trajectory_msgs/JointTrajectory)", 1,
                       std::numeric_limits<std::size_t>::max(), ""}) {
    declareParameter({"joint_prefix",
                      afford::ParameterType::Text,
                      std::string(),
                      0,
                      0,
                      {},
                      "prepended to the URDF joint names (without Afford's part prefix) in "
                      "joint_names, e.g. 'ur5_' for a ros2_control setup with prefixed joints"});
    declareParameter({"gripper_output",
                      afford::ParameterType::Text,
                      std::string("gripper"),
                      0,
                      0,
                      {},
                      "name of the gripper command in <program>.io.yaml (an I/O or an action)"});
    declareParameter({"closed_value",
                      afford::ParameterType::Double,
                      1.0,
                      -1e6,
                      1e6,
                      {},
                      "value commanded to close the gripper"});
    declareParameter({"open_value",
                      afford::ParameterType::Double,
                      0.0,
                      -1e6,
                      1e6,
                      {},
                      "value commanded to open the gripper"});
  }

 protected:
  std::vector<afford::ProgramFile> doWrite(const afford::RobotTrajectory& t) const override {
    const std::string program = programName(t.robot);
    std::ostringstream y;
    for (const std::string& line : afford::programHeaderLines(t, specs(), program, false))
      y << "# " << line << "\n";
    y << "header: {stamp: {sec: 0, nanosec: 0}, frame_id: ''}\n";
    y << "joint_names: [";
    for (std::size_t j = 0; j < t.joints.size(); ++j)
      y << (j ? ", " : "") << parameters().getText("joint_prefix")
        << afford::localName(t.joints[j].name);
    y << "]\npoints:\n";
    auto row = [&](const std::vector<double>& values, bool bounded) {
      std::string s = "[";
      for (std::size_t j = 0; j < values.size(); ++j)
        s += (j ? ", " : "") + (bounded ? afford::formatWithin(values[j], kDecimals,
                                                               t.joints[j].lower, t.joints[j].upper)
                                        : afford::formatFixed(values[j], kDecimals));
      return s + "]";
    };
    double lastTime = -1.0;
    for (std::size_t k = 0; k < t.size(); ++k) {
      // JointTrajectory points need strictly increasing times.
      if (t.times[k] <= lastTime) continue;
      lastTime = t.times[k];
      const std::size_t a = k == 0 ? 0 : k - 1, b = std::min(k + 1, t.size() - 1);
      std::vector<double> acceleration(t.joints.size(), 0.0);
      if (t.times[b] > t.times[a])
        for (std::size_t j = 0; j < t.joints.size(); ++j)
          acceleration[j] = (t.velocities[b][j] - t.velocities[a][j]) / (t.times[b] - t.times[a]);
      y << "  - positions: " << row(t.positions[k], true) << "\n"
        << "    velocities: " << row(t.velocities[k], false) << "\n"
        << "    accelerations: " << row(acceleration, false) << "\n"
        << "    time_from_start: " << timeFromStart(t.times[k]) << "\n";
    }

    std::ostringstream io;
    io << "# Gripper commands and synchronization points of " << program
       << ".yaml, in time order\n# (outputs: signal the other robot; waits: until it signals)\n";
    io << "robot: " << t.robot << "\nsteps:\n";
    bool any = false;
    for (const ProgramStep& s : afford::programSteps(t)) {
      if (s.kind == ProgramStep::Kind::Move) continue;
      const afford::ProgramEvent& e = t.events[std::size_t(s.event)];
      any = true;
      io << "  - {time_from_start: " << afford::formatFixed(e.time, kDecimals) << ", ";
      switch (s.kind) {
        case ProgramStep::Kind::Gripper: {
          const bool close = e.kind == afford::GripperEvent::Kind::Close;
          io << "command: " << parameters().getText("gripper_output") << ", value: "
             << afford::formatParameterValue(
                    parameters().getDouble(close ? "closed_value" : "open_value"))
             << ", kind: " << (close ? "close" : "open") << ", handle: " << e.handle
             << ", duration: " << afford::formatFixed(e.duration, kDecimals) << "}\n";
          break;
        }
        case ProgramStep::Kind::Signal:
          io << "signal: " << t.syncNames[std::size_t(e.sync)] << "}\n";
          break;
        case ProgramStep::Kind::Wait:
          io << "wait: " << t.syncNames[std::size_t(e.sync)] << "}\n";
          break;
        default:
          io << "hold: " << afford::formatFixed(e.duration, kDecimals) << "}\n";
          break;
      }
    }
    if (!any) io << "  []\n";
    return {{program + ".yaml", y.str()}, {program + ".io.yaml", io.str()}};
  }
};

afford::PostProcessor* create() {
  return new JointTrajectoryPostProcessor();
}
const AffordPluginFactory factories[] = {
    {"joint-trajectory", AFFORD_PLUGIN_POST_PROCESSOR, "1.0",
     "ROS trajectory_msgs/JointTrajectory YAML with a gripper command file", nullptr, nullptr,
     &create}};

}  // namespace

AFFORD_DEFINE_PLUGIN("afford-joint-trajectory", factories)
