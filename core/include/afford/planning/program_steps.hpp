/// @file program_steps.hpp
/// What every post-processor needs to lay out a program from a RobotTrajectory: the sequence
/// of motions, gripper actions, handshakes and holds in time order; the waypoints that keep a
/// piecewise-linear joint path within a tolerance of the trajectory; numbers rounded for a
/// controller without leaving the joint limits.
///
/// Handshake at a sync point k (one output and one input per robot and sync point, wired
/// crosswise between the two controllers): the robot whose gripper acts waits for its input k
/// (the other robot is in place), drives its gripper, then sets its output k (done); the robot
/// holding the object sets its output k (in place) and waits for its input k (done).
///
/// Thread safety: reentrant (pure functions of their arguments).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "afford/planning/post_processor.hpp"

namespace afford {

struct ProgramStep {
  enum class Kind {
    Move,     ///< along samples [first, last] (first == last: reach that sample)
    Gripper,  ///< drive this robot's gripper output for events[event], then dwell
    Signal,   ///< set this robot's sync output events[event].sync
    Wait,     ///< wait for this robot's sync input events[event].sync
    Hold,     ///< stand still for events[event].duration (another robot's gripper acts)
  };
  Kind kind = Kind::Move;
  std::size_t first = 0, last = 0;
  int event = -1;
};

/// The steps of `trajectory` in time order: a Move to sample 0, then between events Moves
/// along the samples, and at each event the steps of this robot's role (Own: [Wait,] Gripper
/// [, Signal]; Passive: Signal, Wait; Other: Hold). Every sample is covered by exactly one
/// Move or lies inside a dwell. Precondition: the invariants of RobotTrajectory.
std::vector<ProgramStep> programSteps(const RobotTrajectory& trajectory);

/// Waypoints on samples [first, last] (Douglas–Peucker in joint space): first and last are
/// always kept, and every sample in between lies within `tolerance` (per joint, in the joints'
/// units) of the straight joint-space segment between the waypoints around it. `tolerance` 0
/// keeps every sample whose removal would change the path at all.
std::vector<std::size_t> waypointsOf(const RobotTrajectory& trajectory, std::size_t first,
                                     std::size_t last, double tolerance);

/// `value` with `decimals` digits after the point, as text ("-0.000000" becomes "0.000000"),
/// rounded toward the inside of [lower, upper] when plain rounding would leave it.
std::string formatWithin(double value, int decimals, double lower, double upper);
/// `value` with `decimals` digits after the point.
std::string formatFixed(double value, int decimals);

/// Degrees from radians.
double degrees(double radians);

/// A joint value (rad or m) as a controller that works in degrees and millimetres writes it:
/// revolute joints in degrees, prismatic ones in mm, `decimals` digits, rounded toward the
/// inside of the joint's limits (formatWithin).
std::string formatAxisDegreesMm(const ProgramJoint& joint, double value, int decimals);

/// The lines of a program's header, without comment marks: the program, the robot, the
/// project, run, seed, cell, planner and optimizer, Afford's version, then one line per joint
/// (controller axis number, model name, limits) in `units` ("rad", "deg"), then the gripper
/// events and sync points the program handles.
std::vector<std::string> programHeaderLines(const RobotTrajectory& trajectory,
                                            const PostProcessorSpecs& specs,
                                            const std::string& program, bool degreesUnits);

/// Letters, digits and '_', starting with a letter: what every controller language accepts.
bool isIdentifier(const std::string& text);

/// The name inside its part: "arm/elbow_joint" -> "elbow_joint".
std::string localName(const std::string& prefixed);

}  // namespace afford
