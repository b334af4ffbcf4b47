// Small readers of the programs the post-processors write, for the round-trip tests only (not
// for users: they read what Afford writes, not every program a controller accepts). Each
// returns the joint path in the model's units (rad, m) in controller order and the I/O
// actions in program order.
#pragma once

#include <ostream>
#include <string>
#include <vector>

namespace afford::test {

struct IoAction {
  enum class Kind { Output, Wait };
  Kind kind = Kind::Output;
  std::string channel;  ///< "standard 0", "doGripper", "$OUT[1]", "gripper", "sync1"
  double value = 1.0;   ///< for outputs
  bool operator==(const IoAction&) const = default;
};
std::string toString(const IoAction& action);
/// For GoogleTest's messages.
inline void PrintTo(const IoAction& action, std::ostream* os) {
  *os << toString(action);
}

struct ReadProgram {
  std::vector<std::vector<double>> positions;
  std::vector<double> times;  ///< per position, the time the program reaches it
  std::vector<IoAction> io;
  std::string header;  ///< the comment lines before the first statement, joined
};

/// `def NAME(): … end` with servoj / movej / stopj / set_*_digital_out / get_standard_digital_in
/// waits / sleep. servoj advances the time by its t argument, movej by t (0 when absent).
ReadProgram readUrScript(const std::string& text);
/// MODULE with CONST jointtarget and MoveAbsJ / SetDO / WaitDI / WaitTime; degrees and mm of
/// the axes converted back with `prismatic` (one flag per joint, in order).
ReadProgram readRapid(const std::string& text, const std::vector<bool>& prismatic);
/// .src (SPTP / PTP, $OUT, WAIT FOR $IN, WAIT SEC) with its .dat (E6AXIS points).
ReadProgram readKrl(const std::string& src, const std::string& dat,
                    const std::vector<bool>& prismatic);
/// JointTrajectory YAML with its .io.yaml steps (commands as Output on their name, signals as
/// Output on the sync name, waits as Wait).
ReadProgram readJointTrajectory(const std::string& yaml, const std::string& io);

/// The largest per-joint distance from a point of `a` to the polyline `b` (closest point in
/// joint space), in path order: each point is matched on the earliest segment of `b`, from the
/// one the previous point was matched on, that is within `tolerance` (then on the closest of it and
/// the next two), so that a path passing a configuration twice is
/// compared in order. A point with no segment ahead within `tolerance` gives the distance to the
/// closest one ahead.
double pathDeviation(const std::vector<std::vector<double>>& a,
                     const std::vector<std::vector<double>>& b, double tolerance);

}  // namespace afford::test
