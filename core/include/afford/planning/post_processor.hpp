/// @file post_processor.hpp
/// The post-processor extension interface (DESIGN §6, §8.4–8.6): turns the trajectory of one
/// robot of a solved run into the program files of its controller (URScript, RAPID, KRL, a ROS
/// JointTrajectory, …). Implementations live in plugins (plugin.hpp, kind
/// AFFORD_PLUGIN_POST_PROCESSOR); docs/post-processors.md is the author's guide.
///
/// The input, RobotTrajectory, is plain data made by robotTrajectoryOf (robot_trajectory.hpp):
/// the robot's own joints in controller order with the limits the run used, its samples, and
/// every gripper event of the cell with this robot's role in it. The public non-virtual
/// PostProcessor::write checks it (sizes, units, joint count the format takes, position and
/// velocity limits at every sample) before calling the implementation's doWrite, and checks
/// the files it returns, so that no plugin can write a program that leaves the run's limits.
///
/// Thread safety: a PostProcessor object is used by one thread at a time; write() is const
/// and reentrant for a fixed parameter set.
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "afford/model/description.hpp"
#include "afford/planning/parameters.hpp"
#include "afford/planning/time_parametrization.hpp"

namespace afford {

/// One controller axis: a revolute (radians) or prismatic (metres) joint of the robot. A
/// continuous joint of the model is given as a revolute one (its angle, unwrapped along the
/// trajectory) with infinite position limits.
struct ProgramJoint {
  std::string name;  ///< prefixed model name, e.g. "arm/elbow_joint"
  JointType type = JointType::Revolute;
  double lower = -std::numeric_limits<double>::infinity();
  double upper = std::numeric_limits<double>::infinity();
  /// As the run's time parametrization used them (+inf where none).
  double velocityLimit = std::numeric_limits<double>::infinity();
  double accelerationLimit = std::numeric_limits<double>::infinity();
};

/// A gripper closing or opening somewhere in the cell, as one robot's program sees it.
struct ProgramEvent {
  enum class Role {
    Own,      ///< this robot's gripper: the program drives the gripper output
    Passive,  ///< another robot's gripper acts on an object this robot holds: synchronize
    Other,    ///< unrelated to this robot: the program holds still for the dwell
  };
  double time = 0.0;      ///< start of the dwell, seconds
  double duration = 0.0;  ///< seconds
  GripperEvent::Kind kind = GripperEvent::Kind::Close;
  std::string gripper;  ///< prefixed name, e.g. "left/gripper"
  std::string handle;   ///< prefixed name, e.g. "bar/left"
  Role role = Role::Other;
  /// Index into RobotTrajectory::syncNames when the event involves this robot and another
  /// one (the acting robot's gripper on an object the other holds), else -1.
  int sync = -1;
  /// Samples at the start and at the end of the dwell (equal configurations).
  std::size_t startSample = 0;
  std::size_t endSample = 0;
};

/// Where the program comes from, for its header.
struct ProgramHeader {
  std::string project;  ///< file name of the project
  std::string cell;
  std::int64_t run = 0;
  std::uint64_t seed = 0;
  std::string planner;
  std::string optimizer;
  std::string affordVersion = AFFORD_VERSION_STRING;  ///< the version that solved the run
};

/// The part of a solved run one controller executes. Invariants (checked by
/// PostProcessor::write): positions and velocities have one row per sample of joints.size()
/// values; times start at 0 and do not decrease; events are in time order with valid sample
/// indices; every sync index is < syncNames.size().
struct RobotTrajectory {
  ProgramHeader header;
  std::string robot;  ///< the robot's prefix in the cell
  std::vector<ProgramJoint> joints;
  std::vector<double> times;
  std::vector<std::vector<double>> positions;   ///< rad or m
  std::vector<std::vector<double>> velocities;  ///< rad/s or m/s
  /// Linear speed of the robot's tool frame (its first gripper; the last link without one),
  /// m/s, per sample: what Cartesian speed data (RAPID speeddata, KRL $VEL.CP) is chosen from.
  std::vector<double> toolSpeeds;
  std::vector<ProgramEvent> events;
  /// Names of the synchronization points of the cell in time order ("sync1", … unless the
  /// user named them through the `sync_names` parameter).
  std::vector<std::string> syncNames;
  std::size_t size() const { return times.size(); }
};

/// One file of a program: a plain file name (no folder) and its text.
struct ProgramFile {
  std::string name;
  std::string content;
};

struct PostProcessorSpecs {
  std::string name;         ///< "urscript"
  std::string description;  ///< one line
  std::string controller;   ///< "Universal Robots (URScript)"
  /// Joint counts the controller takes, with what a larger count needs, for messages
  /// ("6 robot axes + 6 external axes").
  std::size_t minJoints = 1;
  std::size_t maxJoints = std::numeric_limits<std::size_t>::max();
  std::string jointLimitReason;
};

/// Turns a RobotTrajectory into program files. Every post-processor declares, through the
/// base class, `program_name` (the program's identifier and file stem; default: the robot's
/// name made an identifier) and `sync_names` (comma-separated names of the synchronization
/// points in time order; default sync1, sync2, …), then its own parameters.
class PostProcessor {
 public:
  virtual ~PostProcessor() = default;
  PostProcessor(const PostProcessor&) = delete;
  PostProcessor& operator=(const PostProcessor&) = delete;

  const PostProcessorSpecs& specs() const { return specs_; }
  const ParameterSet& parameters() const { return parameters_; }
  ParameterSet& editParameters() { return parameters_; }

  /// Checks `trajectory` (throws std::invalid_argument naming the robot, the sample, the joint
  /// and the value: a broken invariant, a joint count outside [minJoints, maxJoints], a
  /// non-finite value, a position outside the joint's limits by more than 1e-9, a velocity
  /// above its limit by more than a relative 1e-6, a program_name that is not an identifier,
  /// more sync_names than sync points), applies sync_names, then calls doWrite. Checks its
  /// result: at least one file, plain distinct non-empty names, non-empty contents (throws
  /// std::logic_error naming the post-processor otherwise).
  std::vector<ProgramFile> write(const RobotTrajectory& trajectory) const;

  /// The identifier the program is named by: `program_name`, or `robot` with every character
  /// that is not a letter, digit or '_' replaced by '_' (prefixed by "p_" when it does not
  /// start with a letter).
  std::string programName(const std::string& robot) const;

 protected:
  explicit PostProcessor(PostProcessorSpecs specs);
  void declareParameter(ParameterSpec spec) { parameters_.declare(std::move(spec)); }
  /// Precondition: `trajectory` passed write()'s checks; syncNames are the final names.
  virtual std::vector<ProgramFile> doWrite(const RobotTrajectory& trajectory) const = 0;

 private:
  PostProcessorSpecs specs_;
  ParameterSet parameters_;
};

}  // namespace afford
