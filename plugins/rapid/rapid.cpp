// The `rapid` post-processor: one ABB RAPID module (<program>.mod) with a jointtarget per
// waypoint (degrees, mm for linear axes; axes beyond the sixth are external axes eax_a…eax_f)
// and MoveAbsJ between them. Waypoints keep the joint path within a tolerance of the run's;
// each move gets the time the run took (\T), the smallest predefined speeddata not below the
// tool's speed on it, and the largest predefined zonedata within `max_zone` and half the tool
// path to the neighbouring waypoints (fine where the robot stops). Gripper events SetDO a
// signal; sync points SetDO / WaitDI one signal pair each (program_steps.hpp).
#include <algorithm>
#include <array>
#include <cmath>
#include <sstream>

#include "afford/planning/plugin.hpp"
#include "afford/planning/program_steps.hpp"

namespace {

using afford::ProgramStep;
using afford::RobotTrajectory;

constexpr int kDecimals = 4;  // degrees: RAPID num is a 32-bit float (7 significant digits)
constexpr std::array<int, 25> kSpeeds = {5,    10,   20,   30,   40,   50,   60,  80,   100,
                                         150,  200,  300,  400,  500,  600,  800, 1000, 1500,
                                         2000, 2500, 3000, 4000, 5000, 6000, 7000};
constexpr std::array<int, 14> kZones = {0, 1, 5, 10, 15, 20, 30, 40, 50, 60, 80, 100, 150, 200};

class RapidPostProcessor : public afford::PostProcessor {
 public:
  RapidPostProcessor()
      : PostProcessor({"rapid", "ABB RAPID module with MoveAbsJ jointtargets", "ABB (RAPID)", 1, 12,
                       "6 robot axes + 6 external axes"}) {
    using T = afford::ParameterType;
    declareParameter({"waypoint_tolerance",
                      T::Double,
                      0.01,
                      0.0,
                      1.0,
                      {},
                      "largest joint deviation, rad, of the waypoint path from the run's"});
    declareParameter({"max_zone",
                      T::Double,
                      10.0,
                      0.0,
                      200.0,
                      {},
                      "largest zonedata radius, mm, at waypoints where the robot does not stop"});
    declareParameter({"timed",
                      T::Bool,
                      true,
                      0,
                      0,
                      {},
                      "give every MoveAbsJ the run's time (\\T), so the program keeps its timing"});
    declareParameter({"tool", T::Text, std::string("tool0"), 0, 0, {}, "tooldata of the moves"});
    declareParameter({"gripper_signal",
                      T::Text,
                      std::string("doGripper"),
                      0,
                      0,
                      {},
                      "digital output driving the gripper"});
    declareParameter({"closed_value",
                      T::Int,
                      std::int64_t{1},
                      0,
                      1,
                      {},
                      "gripper_signal value that closes the gripper"});
    declareParameter({"sync_output_prefix",
                      T::Text,
                      std::string("do_"),
                      0,
                      0,
                      {},
                      "a sync point NAME sets the output <prefix>NAME"});
    declareParameter({"sync_input_prefix",
                      T::Text,
                      std::string("di_"),
                      0,
                      0,
                      {},
                      "a sync point NAME waits for the input <prefix>NAME"});
  }

 protected:
  std::vector<afford::ProgramFile> doWrite(const RobotTrajectory& t) const override {
    const auto& p = parameters();
    for (const char* name : {"tool", "gripper_signal"})
      if (!afford::isIdentifier(p.getText(name)))
        throw std::invalid_argument("parameter '" + std::string(name) + "' = '" + p.getText(name) +
                                    "': not a RAPID identifier");
    for (const std::string& sync : t.syncNames)
      for (const char* prefix : {"sync_output_prefix", "sync_input_prefix"})
        if (!afford::isIdentifier(p.getText(prefix) + sync))
          throw std::invalid_argument("parameter '" + std::string(prefix) + "' = '" +
                                      p.getText(prefix) + "': '" + p.getText(prefix) + sync +
                                      "' is not a RAPID identifier");
    const std::string program = programName(t.robot);

    std::ostringstream targets, body;
    int count = 0;
    auto target = [&](std::size_t sample) {
      const std::string name = "jt" + std::to_string(count++);
      targets << "  CONST jointtarget " << name << " := [[";
      for (std::size_t j = 0; j < 12; ++j) {
        if (j == 6)
          targets << "],[";
        else if (j > 0)
          targets << ",";
        if (j < t.joints.size()) {
          targets << afford::formatAxisDegreesMm(t.joints[j], t.positions[sample][j], kDecimals);
        } else {
          targets << "9E9";
        }
      }
      targets << "]];\n";
      return name;
    };
    const std::string tool = p.getText("tool");
    for (const std::string& sync : t.syncNames)
      body << "    SetDO " << p.getText("sync_output_prefix") << sync << ", 0;\n";
    for (const ProgramStep& step : afford::programSteps(t)) {
      switch (step.kind) {
        case ProgramStep::Kind::Move:
          if (step.first == step.last)
            body << "    MoveAbsJ " << target(step.first) << "\\NoEOffs, v100, fine, " << tool
                 << ";\n";
          else
            writeMoves(body, t, step, target);
          break;
        case ProgramStep::Kind::Gripper: {
          const auto& e = t.events[std::size_t(step.event)];
          const bool close = e.kind == afford::GripperEvent::Kind::Close;
          const auto closed = p.getInt("closed_value");
          body << "    ! " << e.gripper << (close ? " closes on " : " opens from ") << e.handle
               << "\n    SetDO " << p.getText("gripper_signal") << ", "
               << (close ? closed : 1 - closed) << ";\n    WaitTime "
               << afford::formatFixed(e.duration, 3) << ";\n";
          break;
        }
        case ProgramStep::Kind::Signal:
          body << "    SetDO " << p.getText("sync_output_prefix")
               << t.syncNames[std::size_t(t.events[std::size_t(step.event)].sync)] << ", 1;\n";
          break;
        case ProgramStep::Kind::Wait:
          body << "    WaitDI " << p.getText("sync_input_prefix")
               << t.syncNames[std::size_t(t.events[std::size_t(step.event)].sync)] << ", 1;\n";
          break;
        case ProgramStep::Kind::Hold:
          body << "    WaitTime "
               << afford::formatFixed(t.events[std::size_t(step.event)].duration, 3) << ";\n";
          break;
      }
    }
    std::ostringstream m;
    m << "MODULE " << program << "\n";
    for (const std::string& line : afford::programHeaderLines(t, specs(), program, true))
      m << "  ! " << line << "\n";
    m << targets.str() << "\n  PROC main()\n" << body.str() << "  ENDPROC\nENDMODULE\n";
    return {{program + ".mod", m.str()}};
  }

 private:
  template <class Target>
  void writeMoves(std::ostringstream& body, const RobotTrajectory& t, const ProgramStep& step,
                  Target& target) const {
    const auto points =
        afford::waypointsOf(t, step.first, step.last, parameters().getDouble("waypoint_tolerance"));
    // Tool path length from each waypoint to the next, mm (trapezoid rule on the tool speeds).
    std::vector<double> lengths;
    for (std::size_t i = 1; i < points.size(); ++i) {
      double length = 0.0;
      for (std::size_t k = points[i - 1]; k < points[i]; ++k)
        length += 0.5 * (t.toolSpeeds[k] + t.toolSpeeds[k + 1]) * (t.times[k + 1] - t.times[k]);
      lengths.push_back(1000.0 * length);
    }
    for (std::size_t i = 1; i < points.size(); ++i) {
      double fastest = 0.0;
      for (std::size_t k = points[i - 1]; k <= points[i]; ++k)
        fastest = std::max(fastest, 1000.0 * t.toolSpeeds[k]);
      const int speed =
          *std::find_if(kSpeeds.begin(), kSpeeds.end() - 1, [&](int v) { return v >= fastest; });
      int zone = -1;  // fine
      if (i + 1 < points.size()) {
        const double room =
            std::min({parameters().getDouble("max_zone"), 0.5 * lengths[i - 1], 0.5 * lengths[i]});
        int z = -1;
        for (int candidate : kZones)
          if (candidate <= room) z = candidate;
        zone = z;
      }
      const std::string name = target(points[i]);
      body << "    MoveAbsJ " << name << "\\NoEOffs, v" << speed;
      if (parameters().getBool("timed"))
        body << "\\T:="
             << afford::formatFixed(std::max(0.001, t.times[points[i]] - t.times[points[i - 1]]),
                                    3);
      body << ", ";
      if (zone < 0)
        body << "fine";
      else
        body << "z" << zone;
      body << ", " << parameters().getText("tool") << ";\n";
    }
  }
};

afford::PostProcessor* create() {
  return new RapidPostProcessor();
}
const AffordPluginFactory factories[] = {
    {"rapid", AFFORD_PLUGIN_POST_PROCESSOR, "1.0",
     "ABB RAPID module: MoveAbsJ jointtargets, speeddata/zonedata from the trajectory, SetDO",
     nullptr, nullptr, &create}};

}  // namespace

AFFORD_DEFINE_PLUGIN("afford-rapid", factories)
