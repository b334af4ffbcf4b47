/// @file segment_labels.hpp
/// Plain-word labels for the segments of a solution ("approach box", "grasp box by handle2",
/// "lift box", "carry box", "place box on table top", "release box", "retreat"), for people
/// reading a timeline, a contact sheet, an events file or `afford solve` output. The graph's
/// own transition names ("arm/gripper > box/top | f #01") stay what developers and the
/// statistics use; these labels are computed from them and never parsed back.
///
/// A label depends on the transition's kind and on where it sits in its waypoint chain:
///  - transit (no grasp): "approach <object>" when a later segment grasps it, else "retreat"
///    after a release, else "move";
///  - grasp chain: "grasp <object> by <handle>" up to the closing, "lift <object>" after it;
///  - transfer (held objects): "carry <object>" ("carry box and cup" for several);
///  - release chain: "place <object> on <support>" up to the placement, "release <object>"
///    when the gripper opens, "retreat from <object>" from the pregrasp pose;
///  - an unlabelled segment (transition -1): "move".
/// The support is the one nearest to the object's own contact surfaces at the segment's end
/// configuration (or the only support when the model has one); without end configurations
/// and with several supports the label is "place <object>".
///
/// Thread safety: reentrant (reads the graph and its model only).
#pragma once

#include <string>
#include <vector>

#include "afford/graph/graph.hpp"
#include "afford/planning/trajectory_export.hpp"

namespace afford {

/// One label per segment: `transitions[k]` is the transition segment k follows (an index into
/// graph.transitions(), or -1 when unlabelled) and `ends[k]`, when `ends` is not empty, the
/// configuration at its end. Throws std::invalid_argument for a transition index out of range,
/// an `ends` whose size is neither 0 nor transitions.size(), or an end configuration without
/// model.nq values.
std::vector<std::string> segmentLabels(const Graph& graph,
                                       const std::vector<TransitionIndex>& transitions,
                                       const std::vector<Vector>& ends = {});

/// As above with transitions given by name (as stored runs and exports keep them); an empty
/// name or one the graph does not have labels its segment "move".
std::vector<std::string> segmentLabels(const Graph& graph,
                                       const std::vector<std::string>& transitionNames,
                                       const std::vector<Vector>& ends = {});

/// One label per sample of `data`: that of its segment (segments as TrajectoryExport::segments
/// groups the samples; each segment's transition by name, its end the last configuration of
/// the segment). Throws std::invalid_argument when `data` breaks the TrajectoryExport
/// invariants or its configurations are not of the graph's model.
std::vector<std::string> sampleLabels(const Graph& graph, const TrajectoryExport& data);

/// One label per gripper event of `data`, saying what the event belongs to: a close the
/// segment that brought the gripper there ("grasp box by top"), an open the segment that
/// follows it ("release box"). Throws as sampleLabels.
std::vector<std::string> eventSteps(const Graph& graph, const TrajectoryExport& data);

/// The sample at or before `time` in `data` (0 before the first sample), to read the label of
/// sampleLabels at a time. Throws std::invalid_argument for a trajectory without samples or a
/// NaN time.
std::size_t sampleAt(const TrajectoryExport& data, double time);

/// Consecutive equal labels once: the steps of a solution as a person reads them.
std::vector<std::string> distinctSteps(const std::vector<std::string>& labels);

/// A part-prefixed name in plain words: "table/top_surface" -> "table top surface".
std::string plainName(const std::string& name);

}  // namespace afford
