/// @file table_codecs.hpp
/// The columns of every table of the project file (docs/project-file.md), each declared once
/// with the field it stores (table_columns.hpp). Keys that tie a row to its parent and order it
/// (part_id, position, role, …) are not part of a row: the table code binds them by name. The
/// SQL schema itself is schema.cpp's; these lists name a subset of its columns and never
/// create or change one. Private to storage.
///
/// Thread safety: immutable after static initialization.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "afford/cell/cell.hpp"
#include "afford/planning/solve_settings.hpp"
#include "afford/storage/project_database.hpp"
#include "afford/storage/run.hpp"
#include "table_columns.hpp"

namespace afford::storage::detail {

/// A joint's values (joint_values, goal_configuration).
struct JointValues {
  std::string joint;
  std::vector<double> values;
};

/// Mesh bytes stored once by SHA-256 (meshes).
struct StoredMesh {
  std::string hash;
  Bytes bytes;
};

/// A part's mesh URI and the hash of its bytes (part_meshes).
struct PartMesh {
  std::string uri;
  std::string hash;
};

// The cell (cell, parts, part_meshes, meshes, joint_values, graph_rules, graph_weights).
extern const Columns<CellDescription> kCellColumns;
extern const Columns<CellPart> kPartColumns;
extern const Columns<PartMesh> kPartMeshColumns;
extern const Columns<StoredMesh> kMeshColumns;
extern const Columns<JointValues> kJointValueColumns;  ///< also goal_configuration's
extern const Columns<GraphRule> kGraphRuleColumns;
extern const Columns<std::pair<std::string, double>> kGraphWeightColumns;

// Annotations (grippers, gripper_disabled_links, gripper_fingers, handles, contacts,
// contact_points, contact_polygons).
extern const Columns<GripperAnnotation> kGripperColumns;
extern const Columns<std::string> kDisabledLinkColumns;
extern const Columns<FingerJoint> kFingerColumns;
extern const Columns<HandleAnnotation> kHandleColumns;
extern const Columns<ContactAnnotation> kContactColumns;
extern const Columns<Vector3> kContactPointColumns;
extern const Columns<std::vector<int>> kContactPolygonColumns;

// The task (task_grasps, locked_joints, locked_joint_states, state_rules,
// state_rule_patterns, balance_constraints, balance_com_joints, joint_limits, task_settings).
/// A gripper and a handle: a grasp of task_grasps, or a pattern pair of state_rule_patterns.
extern const Columns<HeldHandle> kGraspColumns;
extern const Columns<LockedJoint> kLockedJointColumns;
extern const Columns<std::string> kLockedJointStateColumns;
extern const Columns<StateRule> kStateRuleColumns;
extern const Columns<BalanceConstraint> kBalanceColumns;
extern const Columns<std::string> kBalanceJointColumns;
// The task's joint limit overrides (joint_limits).
extern const Columns<JointLimitOverride> kJointLimitColumns;
// The task's collision statements and preplacement distances (margin_overrides,
// disabled_pairs, preplacement_distances; the pair-type margins are task_settings columns).
extern const Columns<MarginOverride> kMarginOverrideColumns;
extern const Columns<DisabledPair> kDisabledPairColumns;
extern const Columns<PreplacementDistance> kPreplacementColumns;
extern const Columns<TaskModel> kTaskSettingsColumns;

// The editor's command log (command_log, command_log_meshes).
extern const Columns<CommandLogEntry> kCommandLogColumns;
extern const Columns<std::string> kCommandLogMeshColumns;

/// The solve settings: solve_settings' columns, and the copy each run keeps in `runs`.
extern const Columns<SolveSettings> kSolveSettingsColumns;

// Runs (runs, run_transitions, run_trajectories, run_trajectory_labels, run_gripper_events)
// and exports.
/// What beginRun records of a run besides its settings.
extern const Columns<RunRecord> kRunStartColumns;
/// What completeRun records of a run besides its statistics.
extern const Columns<RunRecord> kRunOutcomeColumns;
extern const Columns<PlannerStatistics> kRunStatisticsColumns;
extern const Columns<TransitionStatistics> kRunTransitionColumns;
/// Reading checks the names against nq / nv and the sample arrays against sample_count.
extern const Columns<RunTrajectory> kRunTrajectoryColumns;
extern const Columns<std::string> kRunTrajectoryLabelColumns;
extern const Columns<RunGripperEvent> kRunGripperEventColumns;
extern const Columns<ExportRecord> kExportColumns;

}  // namespace afford::storage::detail
