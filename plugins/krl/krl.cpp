// The `krl` post-processor: a KUKA KRL program as a .src / .dat pair. The .dat declares one
// E6AXIS point per waypoint (degrees, mm for linear axes; axes beyond the sixth are E1…E6);
// the .src moves through them, between stops, in a SPLINE block of SPTP points (the spline
// passes through every point) or as PTP motions approximated with C_PTP. Axis velocities
// ($VEL_AXIS, percent) are chosen per motion from the run's joint velocities. Gripper events
// set $OUT; sync points set one $OUT and wait for one $IN each (program_steps.hpp).
#include <algorithm>
#include <cmath>
#include <sstream>

#include "afford/planning/plugin.hpp"
#include "afford/planning/program_steps.hpp"

namespace {

using afford::ProgramStep;
using afford::RobotTrajectory;

constexpr int kDecimals = 4;  // degrees: KRL REAL is a 32-bit float

class KrlPostProcessor : public afford::PostProcessor {
 public:
  KrlPostProcessor()
      : PostProcessor({"krl", "KUKA KRL .src/.dat pair with SPLINE/SPTP or PTP motions",
                       "KUKA (KRL)", 1, 12, "6 robot axes + 6 external axes"}) {
    using T = afford::ParameterType;
    declareParameter({"motion",
                      T::Choice,
                      std::string("spline"),
                      0,
                      0,
                      {"spline", "ptp"},
                      "spline: SPLINE blocks of SPTP points through every waypoint; ptp: PTP "
                      "motions approximated (C_PTP) where the robot does not stop"});
    declareParameter({"waypoint_tolerance",
                      T::Double,
                      0.01,
                      0.0,
                      1.0,
                      {},
                      "largest joint deviation, rad, of the waypoint path from the run's"});
    declareParameter({"approximation",
                      T::Int,
                      std::int64_t{50},
                      0,
                      100,
                      {},
                      "ptp: $APO.CPTP, percent of the approximation distance"});
    declareParameter({"gripper_output",
                      T::Int,
                      std::int64_t{1},
                      1,
                      4096,
                      {},
                      "$OUT number driving the gripper"});
    declareParameter(
        {"closed_value", T::Bool, true, 0, 0, {}, "$OUT value that closes the gripper"});
    declareParameter({"sync_output",
                      T::Int,
                      std::int64_t{10},
                      1,
                      4096,
                      {},
                      "sync point k (0-based) sets $OUT[sync_output + k]"});
    declareParameter({"sync_input",
                      T::Int,
                      std::int64_t{10},
                      1,
                      4096,
                      {},
                      "sync point k waits for $IN[sync_input + k]"});
  }

 protected:
  std::vector<afford::ProgramFile> doWrite(const RobotTrajectory& t) const override {
    const auto& p = parameters();
    const std::string program = programName(t.robot);
    if (program.size() > 24)
      throw std::invalid_argument("program name '" + program +
                                  "' is longer than KRL's 24 characters; set program_name");
    const auto syncs = std::int64_t(t.syncNames.size());
    for (const char* name : {"sync_output", "sync_input"})
      if (syncs > 0 && p.getInt(name) + syncs - 1 > 4096)
        throw std::invalid_argument("parameter '" + std::string(name) +
                                    "' = " + std::to_string(p.getInt(name)) +
                                    ": the sync points need I/O " + "numbers up to " +
                                    std::to_string(p.getInt(name) + syncs - 1) + " (at most 4096)");
    std::ostringstream dat, src;
    int count = 0;
    auto point = [&](std::size_t sample) {
      const std::string name = "XP" + std::to_string(++count);
      dat << "DECL E6AXIS " << name << "={";
      for (std::size_t j = 0; j < 12; ++j) {
        dat << (j ? "," : "") << (j < 6 ? 'A' : 'E') << (j < 6 ? j + 1 : j - 5) << " ";
        if (j < t.joints.size()) {
          dat << afford::formatAxisDegreesMm(t.joints[j], t.positions[sample][j], kDecimals);
        } else {
          dat << "0.0";
        }
      }
      dat << "}\n";
      return name;
    };
    auto out = [&](std::int64_t index, bool value) {
      src << "  $OUT[" << index << "]=" << (value ? "TRUE" : "FALSE") << "\n";
    };

    src << "&ACCESS RVP\n&REL 1\nDEF " << program << "( )\n";
    for (const std::string& line : afford::programHeaderLines(t, specs(), program, true))
      src << "; " << line << "\n";
    src << ";FOLD INI\n  BAS (#INITMOV,0 )\n;ENDFOLD (INI)\n";
    for (std::int64_t k = 0; k < syncs; ++k) out(p.getInt("sync_output") + k, false);
    const bool spline = p.getChoice("motion") == "spline";
    if (!spline) src << "  $APO.CPTP=" << p.getInt("approximation") << "\n";
    for (const ProgramStep& step : afford::programSteps(t)) {
      switch (step.kind) {
        case ProgramStep::Kind::Move: {
          writeVelocities(src, t, step);
          if (step.first == step.last) {
            src << "  " << (spline ? "SPTP " : "PTP ") << point(step.first) << "\n";
            break;
          }
          const auto points =
              afford::waypointsOf(t, step.first, step.last, p.getDouble("waypoint_tolerance"));
          if (spline) src << "  SPLINE\n";
          for (std::size_t i = 1; i < points.size(); ++i) {
            const std::string name = point(points[i]);
            if (spline)
              src << "    SPTP " << name << "\n";
            else
              src << "  PTP " << name << (i + 1 < points.size() ? " C_PTP" : "") << "\n";
          }
          if (spline) src << "  ENDSPLINE\n";
          break;
        }
        case ProgramStep::Kind::Gripper: {
          const auto& e = t.events[std::size_t(step.event)];
          const bool close = e.kind == afford::GripperEvent::Kind::Close;
          src << "  ; " << e.gripper << (close ? " closes on " : " opens from ") << e.handle
              << "\n";
          out(p.getInt("gripper_output"), close == p.getBool("closed_value"));
          src << "  WAIT SEC " << afford::formatFixed(e.duration, 3) << "\n";
          break;
        }
        case ProgramStep::Kind::Signal: {
          const auto k = t.events[std::size_t(step.event)].sync;
          src << "  ; sync " << t.syncNames[std::size_t(k)] << ": signal\n";
          out(p.getInt("sync_output") + k, true);
          break;
        }
        case ProgramStep::Kind::Wait: {
          const auto k = t.events[std::size_t(step.event)].sync;
          src << "  ; sync " << t.syncNames[std::size_t(k)] << ": wait\n  WAIT FOR $IN["
              << p.getInt("sync_input") + k << "]\n";
          break;
        }
        case ProgramStep::Kind::Hold:
          src << "  WAIT SEC " << afford::formatFixed(t.events[std::size_t(step.event)].duration, 3)
              << "\n";
          break;
      }
    }
    src << "END\n";
    std::ostringstream datFile;
    datFile << "&ACCESS RVP\n&REL 1\nDEFDAT " << program << "\n" << dat.str() << "ENDDAT\n";
    return {{program + ".src", src.str()}, {program + ".dat", datFile.str()}};
  }

 private:
  // $VEL_AXIS of each robot axis: the largest share of its velocity limit the run uses on the
  // motion, rounded up to a whole percent (at least 1).
  void writeVelocities(std::ostringstream& src, const RobotTrajectory& t,
                       const ProgramStep& step) const {
    for (std::size_t j = 0; j < std::min<std::size_t>(6, t.joints.size()); ++j) {
      double share = 0.0;
      if (std::isfinite(t.joints[j].velocityLimit) && t.joints[j].velocityLimit > 0)
        for (std::size_t k = step.first; k <= step.last; ++k)
          share = std::max(share, std::abs(t.velocities[k][j]) / t.joints[j].velocityLimit);
      const int percent =
          step.first == step.last ? 20 : std::clamp(int(std::ceil(100.0 * share - 1e-9)), 1, 100);
      src << "  $VEL_AXIS[" << j + 1 << "]=" << percent << "\n";
    }
  }
};

afford::PostProcessor* create() {
  return new KrlPostProcessor();
}
const AffordPluginFactory factories[] = {
    {"krl", AFFORD_PLUGIN_POST_PROCESSOR, "1.0",
     "KUKA KRL .src/.dat: SPLINE with SPTP or PTP motions, $OUT at gripper events", nullptr,
     nullptr, &create}};

}  // namespace

AFFORD_DEFINE_PLUGIN("afford-krl", factories)
