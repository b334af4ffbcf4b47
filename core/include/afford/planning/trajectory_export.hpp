/// @file trajectory_export.hpp
/// A time-parametrized solution as files other tools read: JSON (one document, schema
/// `docs/trajectory.schema.json`) and CSV (one row per sample, plus a second CSV of gripper
/// events). `docs/trajectory-format.md` describes both.
///
/// TrajectoryExport is the plain, self-describing form of a Trajectory: coordinates, segments,
/// transitions, grippers and handles are named rather than indexed, so a stored run can be
/// exported without the model or graph it was solved on.
///
/// Thread safety: plain values and reentrant functions.
#pragma once

#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

#include "afford/model/model.hpp"
#include "afford/planning/time_parametrization.hpp"

namespace afford {

class Graph;

/// One gripper closing on or opening from a handle; the configuration is held meanwhile.
struct TrajectoryEventExport {
  double time = 0.0;      ///< start of the dwell, seconds
  double duration = 0.0;  ///< seconds
  GripperEvent::Kind kind = GripperEvent::Kind::Close;
  std::string gripper;  ///< prefixed name, e.g. "arm/gripper"
  std::string handle;   ///< prefixed name, e.g. "box/top"
  bool operator==(const TrajectoryEventExport&) const = default;
};

/// Where a trajectory comes from.
struct TrajectoryMetadata {
  std::string cell;       ///< the cell's name
  std::string planner;    ///< planner plugin name, empty when unknown
  std::string optimizer;  ///< optimizer plugin name, "none" or empty when unknown
  std::uint64_t seed = 0;
  std::string affordVersion = AFFORD_VERSION_STRING;  ///< the version that wrote the file
  bool operator==(const TrajectoryMetadata&) const = default;
};

/// A sampled trajectory with every index replaced by a name. Invariants (checked by the
/// writers): times, configurations, segments and transitions have one entry per sample;
/// every configuration has coordinateNames.size() values; times do not decrease.
struct TrajectoryExport {
  TrajectoryMetadata metadata;
  /// One per configuration coordinate (see configurationCoordinateNames).
  std::vector<std::string> coordinateNames;
  std::vector<double> times;                        ///< seconds from the start
  std::vector<std::vector<double>> configurations;  ///< one row of nq values per sample
  std::vector<int> segments;  ///< index of the path segment the sample lies on
  /// Name of the graph transition each sample's segment follows (empty when unlabelled).
  std::vector<std::string> transitions;
  std::vector<TrajectoryEventExport> events;
  double duration = 0.0;  ///< seconds (the last sample's time)
  std::size_t size() const { return times.size(); }
};

/// Names of the model's configuration coordinates, in q order: a revolute or prismatic joint
/// gives its name ("arm/shoulder_pan_joint"); other joints suffix their coordinates:
/// continuous ".cos" ".sin"; planar ".x" ".y" ".cos" ".sin"; floating ".x" ".y" ".z" ".qx"
/// ".qy" ".qz" ".qw". Mimic joints have no coordinate.
std::vector<std::string> configurationCoordinateNames(const Model& model);
/// One name per velocity coordinate: "<joint>" for one-coordinate joints, "<joint>.vx" … ".wz"
/// for planar and floating joints (linear then angular, in the joint frame).
std::vector<std::string> velocityCoordinateNames(const Model& model);

/// The export of `trajectory`, solved on `model` whose constraint graph is `graph` (which
/// names the transitions). `metadata` is copied as given. Throws std::invalid_argument when a
/// configuration does not have model.nq values or a transition, gripper or handle index is out
/// of range.
TrajectoryExport makeTrajectoryExport(const Trajectory& trajectory, const Model& model,
                                      const Graph& graph, const TrajectoryMetadata& metadata = {});

/// Writes the JSON document (schema docs/trajectory.schema.json). Numbers are written in their
/// shortest form that reads back exactly. Throws std::invalid_argument when `data` breaks the
/// TrajectoryExport invariants.
void writeTrajectoryJson(std::ostream& out, const TrajectoryExport& data);

/// Reads a JSON document written by writeTrajectoryJson. Throws ImportError (file =
/// `sourceName`, element = the JSON path, e.g. "samples[3].q") for malformed JSON, a missing
/// or mistyped field, another format or version, or a row of the wrong size.
TrajectoryExport readTrajectoryJson(std::istream& in,
                                    const std::string& sourceName = "<trajectory>");

/// Writes the samples as CSV (RFC 4180: comma separated, fields holding a comma or a quote
/// are quoted): header `time,segment,transition,<coordinate names...>`, then one row per
/// sample. Throws std::invalid_argument like writeTrajectoryJson.
void writeTrajectoryCsv(std::ostream& out, const TrajectoryExport& data);

/// Writes the gripper events as CSV: header `time,duration,kind,gripper,handle` (kind is
/// "close" or "open"), one row per event in time order.
void writeGripperEventsCsv(std::ostream& out, const TrajectoryExport& data);
/// The same with a last column `step`, the event in plain words (`steps[k]` for event k, as
/// eventSteps in segment_labels.hpp gives them). Throws std::invalid_argument when `steps`
/// does not have one entry per event.
void writeGripperEventsCsv(std::ostream& out, const TrajectoryExport& data,
                           const std::vector<std::string>& steps);

}  // namespace afford
