// The `urscript` post-processor: one Universal Robots program (`def … end`). Motions are either
// servoj set-points at the controller period (the trajectory resampled, linear in joint space
// between its samples, so timing and path are the run's) or movej waypoints that keep the joint
// path within a tolerance of the run's, timed by the run and blended where the robot does not
// stop. Gripper events drive a digital output; sync points use one output and one input per
// point (program_steps.hpp).
#include <algorithm>
#include <cmath>
#include <sstream>

#include "afford/planning/plugin.hpp"
#include "afford/planning/program_steps.hpp"

namespace {

using afford::ProgramStep;
using afford::RobotTrajectory;

constexpr int kDecimals = 8;  // radians; URScript numbers are doubles

class UrScriptPostProcessor : public afford::PostProcessor {
 public:
  UrScriptPostProcessor()
      : PostProcessor({"urscript", "Universal Robots URScript program (servoj or movej)",
                       "Universal Robots (URScript)", 6, 6, "UR arms have 6 joints"}) {
    using T = afford::ParameterType;
    declareParameter({"motion",
                      T::Choice,
                      std::string("servoj"),
                      0,
                      0,
                      {"servoj", "movej"},
                      "servoj: set-points every `period` (the run's timing exactly); movej: "
                      "waypoints within `waypoint_tolerance`, blended by `blend_radius`"});
    declareParameter({"period",
                      T::Double,
                      0.008,
                      0.002,
                      0.1,
                      {},
                      "servoj period, s (0.008 for CB3, 0.002 for e-Series)"});
    declareParameter({"lookahead_time", T::Double, 0.1, 0.03, 0.2, {}, "servoj lookahead time, s"});
    declareParameter({"gain", T::Int, std::int64_t{300}, 100, 2000, {}, "servoj gain"});
    declareParameter({"waypoint_tolerance",
                      T::Double,
                      0.01,
                      0.0,
                      1.0,
                      {},
                      "movej: largest joint deviation, rad, of the waypoint path from the run's"});
    declareParameter({"blend_radius",
                      T::Double,
                      0.0,
                      0.0,
                      2.0,
                      {},
                      "movej: blend radius, m, at waypoints where the robot does not stop"});
    declareParameter({"gripper_io",
                      T::Choice,
                      std::string("standard"),
                      0,
                      0,
                      {"standard", "configurable", "tool"},
                      "which digital outputs the gripper and sync signals use"});
    declareParameter({"gripper_output",
                      T::Int,
                      std::int64_t{0},
                      0,
                      7,
                      {},
                      "digital output driving the gripper (tool outputs: 0 or 1)"});
    declareParameter(
        {"closed_value", T::Bool, true, 0, 0, {}, "output value that closes the gripper"});
    declareParameter({"sync_output",
                      T::Int,
                      std::int64_t{4},
                      0,
                      7,
                      {},
                      "sync point k (0-based) sets standard digital output sync_output + k"});
    declareParameter({"sync_input",
                      T::Int,
                      std::int64_t{4},
                      0,
                      7,
                      {},
                      "sync point k waits for standard digital input sync_input + k"});
  }

 protected:
  std::vector<afford::ProgramFile> doWrite(const RobotTrajectory& t) const override {
    const auto& p = parameters();
    const std::string io = p.getChoice("gripper_io");
    const auto output = p.getInt("gripper_output");
    if (io == "tool" && output > 1)
      throw std::invalid_argument("parameter 'gripper_output' = " + std::to_string(output) +
                                  ": the tool has digital outputs 0 and 1");
    const std::size_t syncs = t.syncNames.size();
    for (const char* name : {"sync_output", "sync_input"})
      if (syncs > 0 && p.getInt(name) + std::int64_t(syncs) - 1 > 7)
        throw std::invalid_argument(
            "parameter '" + std::string(name) + "' = " + std::to_string(p.getInt(name)) +
            ": the run has " + std::to_string(syncs) +
            " sync points, which need digital I/O up to " +
            std::to_string(p.getInt(name) + std::int64_t(syncs) - 1) + " (at most 7)");
    const std::string program = programName(t.robot);
    double vmin = std::numeric_limits<double>::infinity(), amin = vmin;
    for (const auto& j : t.joints) {
      vmin = std::min(vmin, j.velocityLimit);
      amin = std::min(amin, j.accelerationLimit);
    }
    if (!std::isfinite(vmin)) vmin = 1.05;  // the controller's default joint speed
    if (!std::isfinite(amin)) amin = 1.4;

    std::ostringstream s;
    s << "def " << program << "():\n";
    for (const std::string& line : afford::programHeaderLines(t, specs(), program, false))
      s << "  # " << line << "\n";
    auto pose = [&](const std::vector<double>& q) {
      std::string out = "[";
      for (std::size_t j = 0; j < q.size(); ++j)
        out += (j ? ", " : "") +
               afford::formatWithin(q[j], kDecimals, t.joints[j].lower, t.joints[j].upper);
      return out + "]";
    };
    auto list = [&](auto field) {
      std::string out = "[";
      for (std::size_t j = 0; j < t.joints.size(); ++j) {
        const double v = field(t.joints[j]);
        out += (j ? ", " : "") + afford::formatFixed(std::isfinite(v) ? v : 0.0, 6);
      }
      return out + "]";
    };
    // The limits the run was timed with (0: none), for operators and checks on the robot.
    s << "  afford_velocity_limits = " << list([](const auto& j) { return j.velocityLimit; })
      << "\n  afford_acceleration_limits = "
      << list([](const auto& j) { return j.accelerationLimit; }) << "\n";
    const std::string a = afford::formatFixed(amin, 6), v = afford::formatFixed(vmin, 6);
    auto digitalOut = [&](std::int64_t pin, bool value, const std::string& kind) {
      s << "  set_" << kind << "_digital_out(" << pin << ", " << (value ? "True" : "False")
        << ")\n";
    };
    for (std::size_t k = 0; k < syncs; ++k)
      digitalOut(p.getInt("sync_output") + std::int64_t(k), false, "standard");

    const bool servo = p.getChoice("motion") == "servoj";
    const double period = p.getDouble("period");
    for (const ProgramStep& step : afford::programSteps(t)) {
      switch (step.kind) {
        case ProgramStep::Kind::Move:
          if (step.first == step.last) {
            s << "  movej(" << pose(t.positions[step.first]) << ", a=" << a << ", v=" << v << ")\n";
          } else if (servo) {
            writeServo(s, t, step, period, pose);
          } else {
            writeMoves(s, t, step, pose, a, v);
          }
          break;
        case ProgramStep::Kind::Gripper: {
          const auto& e = t.events[std::size_t(step.event)];
          const bool close = e.kind == afford::GripperEvent::Kind::Close;
          s << "  # " << e.gripper << (close ? " closes on " : " opens from ") << e.handle << "\n";
          digitalOut(output, close == p.getBool("closed_value"), io);
          s << "  sleep(" << afford::formatFixed(e.duration, 6) << ")\n";
          break;
        }
        case ProgramStep::Kind::Signal: {
          const auto k = t.events[std::size_t(step.event)].sync;
          s << "  # sync " << t.syncNames[std::size_t(k)] << ": signal\n";
          digitalOut(p.getInt("sync_output") + k, true, "standard");
          break;
        }
        case ProgramStep::Kind::Wait: {
          const auto k = t.events[std::size_t(step.event)].sync;
          s << "  # sync " << t.syncNames[std::size_t(k)] << ": wait\n"
            << "  while not get_standard_digital_in(" << p.getInt("sync_input") + k
            << "):\n    sync()\n  end\n";
          break;
        }
        case ProgramStep::Kind::Hold:
          s << "  sleep(" << afford::formatFixed(t.events[std::size_t(step.event)].duration, 6)
            << ")\n";
          break;
      }
    }
    s << "end\n";
    return {{program + ".script", s.str()}};
  }

 private:
  // Set-points at k * period from the step's start, interpolated linearly between samples; the
  // last one is the step's last sample, then the arm is stopped there.
  template <class Pose>
  void writeServo(std::ostringstream& s, const RobotTrajectory& t, const ProgramStep& step,
                  double period, const Pose& pose) const {
    const double t0 = t.times[step.first], t1 = t.times[step.last];
    const auto n = static_cast<long long>(std::ceil((t1 - t0) / period - 1e-9));
    const std::string tail = ", 0, 0, " + afford::formatFixed(period, 6) + ", " +
                             afford::formatFixed(parameters().getDouble("lookahead_time"), 6) +
                             ", " + std::to_string(parameters().getInt("gain")) + ")\n";
    std::size_t k = step.first;
    for (long long i = 1; i <= n; ++i) {
      const double time = std::min(t0 + double(i) * period, t1);
      while (k + 1 < step.last && t.times[k + 1] <= time) ++k;
      const double span = t.times[k + 1] - t.times[k];
      const double alpha = span > 0 ? std::clamp((time - t.times[k]) / span, 0.0, 1.0) : 1.0;
      std::vector<double> q(t.joints.size());
      for (std::size_t j = 0; j < q.size(); ++j)
        q[j] = t.positions[k][j] + alpha * (t.positions[k + 1][j] - t.positions[k][j]);
      s << "  servoj(" << pose(q) << tail;
    }
    s << "  stopj(" << afford::formatFixed(10.0, 6) << ")\n";
  }

  template <class Pose>
  void writeMoves(std::ostringstream& s, const RobotTrajectory& t, const ProgramStep& step,
                  const Pose& pose, const std::string& a, const std::string& v) const {
    const auto points =
        afford::waypointsOf(t, step.first, step.last, parameters().getDouble("waypoint_tolerance"));
    const std::string radius = afford::formatFixed(parameters().getDouble("blend_radius"), 6);
    for (std::size_t i = 1; i < points.size(); ++i) {
      const double dt = t.times[points[i]] - t.times[points[i - 1]];
      s << "  movej(" << pose(t.positions[points[i]]) << ", a=" << a << ", v=" << v
        << ", t=" << afford::formatFixed(dt, 6)
        << ", r=" << (i + 1 == points.size() ? std::string("0") : radius) << ")\n";
    }
  }
};

afford::PostProcessor* create() {
  return new UrScriptPostProcessor();
}
const AffordPluginFactory factories[] = {
    {"urscript", AFFORD_PLUGIN_POST_PROCESSOR, "1.0",
     "Universal Robots URScript program: servoj at the controller period or blended movej", nullptr,
     nullptr, &create}};

}  // namespace

AFFORD_DEFINE_PLUGIN("afford-urscript", factories)
