#include "table_codecs.hpp"

#include <stdexcept>

#include "schema.hpp"

namespace afford::storage::detail {

const Columns<CellDescription> kCellColumns{
    column<CellDescription>("name", &CellDescription::name),
    column<CellDescription>("summary", &CellDescription::summary),
};

const Columns<CellPart> kPartColumns{
    column<CellPart>("prefix", &CellPart::prefix),
    column<CellPart>("kind", &CellPart::kind),
    column<CellPart>("root_joint", &CellPart::rootJoint),
    column<CellPart>("base_pose", &CellPart::basePose),
    column<CellPart>("root_lower", &CellPart::rootLower),
    column<CellPart>("root_upper", &CellPart::rootUpper),
    column<CellPart>(
        "urdf_name", [](auto& p) -> auto& { return p.source.urdfName; }),
    column<CellPart>(
        "urdf", [](auto& p) -> auto& { return p.source.urdf; }),
    column<CellPart>(
        "srdf_name", [](auto& p) -> auto& { return p.source.srdfName; }),
    column<CellPart>(
        "srdf", [](auto& p) -> auto& { return p.source.srdf; }),
    column<CellPart>(
        "base_directory", [](auto& p) -> auto& { return p.source.baseDirectory; }),
};

const Columns<PartMesh> kPartMeshColumns{
    column<PartMesh>("uri", &PartMesh::uri),
    column<PartMesh>("hash", &PartMesh::hash),
};

const Columns<StoredMesh> kMeshColumns{
    column<StoredMesh>("hash", &StoredMesh::hash),
    // The byte count, kept beside the bytes for check(): written, never read back.
    {"size",
     [](Statement& s, const std::string& parameter, const StoredMesh& m) {
       s.bind(parameter, std::int64_t(m.bytes.bytes.size()));
     },
     {}},
    column<StoredMesh>("bytes", &StoredMesh::bytes),
};

const Columns<JointValues> kJointValueColumns{
    column<JointValues>("joint", &JointValues::joint),
    column<JointValues>("vals", &JointValues::values),
};

const Columns<GraphRule> kGraphRuleColumns{
    column<GraphRule>("grippers", &GraphRule::grippers),
    column<GraphRule>("handles", &GraphRule::handles),
    column<GraphRule>("allow", &GraphRule::allow),
};

const Columns<std::pair<std::string, double>> kGraphWeightColumns{
    column<std::pair<std::string, double>>(
        "name", [](auto& w) -> auto& { return w.first; }),
    column<std::pair<std::string, double>>(
        "weight", [](auto& w) -> auto& { return w.second; }),
};

const Columns<GripperAnnotation> kGripperColumns{
    column<GripperAnnotation>("name", &GripperAnnotation::name),
    column<GripperAnnotation>("link", &GripperAnnotation::link),
    column<GripperAnnotation>("pose", &GripperAnnotation::position),
    column<GripperAnnotation>("clearance", &GripperAnnotation::clearance),
};

const Columns<std::string> kDisabledLinkColumns{column<std::string>("link")};

const Columns<FingerJoint> kFingerColumns{
    column<FingerJoint>("joint", &FingerJoint::joint),
    column<FingerJoint>("open", &FingerJoint::open),
    column<FingerJoint>("closed", &FingerJoint::closed),
};

const Columns<HandleAnnotation> kHandleColumns{
    column<HandleAnnotation>("name", &HandleAnnotation::name),
    column<HandleAnnotation>("link", &HandleAnnotation::link),
    column<HandleAnnotation>("pose", &HandleAnnotation::position),
    column<HandleAnnotation>("clearance", &HandleAnnotation::clearance),
    column<HandleAnnotation>("mask", &HandleAnnotation::mask),
    column<HandleAnnotation>("mask_complement", &HandleAnnotation::maskComplement),
    column<HandleAnnotation>(
        "approach_x", [](auto& h) -> auto& { return h.approachingDirection[0]; }),
    column<HandleAnnotation>(
        "approach_y", [](auto& h) -> auto& { return h.approachingDirection[1]; }),
    column<HandleAnnotation>(
        "approach_z", [](auto& h) -> auto& { return h.approachingDirection[2]; }),
};

const Columns<ContactAnnotation> kContactColumns{
    column<ContactAnnotation>("name", &ContactAnnotation::name),
    column<ContactAnnotation>("link", &ContactAnnotation::link),
};

const Columns<Vector3> kContactPointColumns{
    column<Vector3>(
        "x", [](auto& p) -> auto& { return p[0]; }),
    column<Vector3>(
        "y", [](auto& p) -> auto& { return p[1]; }),
    column<Vector3>(
        "z", [](auto& p) -> auto& { return p[2]; }),
};

const Columns<std::vector<int>> kContactPolygonColumns{column<std::vector<int>>("vertices")};

const Columns<HeldHandle> kGraspColumns{
    column<HeldHandle>("gripper", &HeldHandle::gripper),
    column<HeldHandle>("handle", &HeldHandle::handle),
};

const Columns<LockedJoint> kLockedJointColumns{
    column<LockedJoint>("joint", &LockedJoint::joint),
    column<LockedJoint>("vals", &LockedJoint::values),
};

const Columns<std::string> kLockedJointStateColumns{column<std::string>("state")};

const Columns<StateRule> kStateRuleColumns{column<StateRule>("allow", &StateRule::allow)};

const Columns<BalanceConstraint> kBalanceColumns{
    column<BalanceConstraint>("robot", &BalanceConstraint::robot),
    column<BalanceConstraint>("left_foot", &BalanceConstraint::leftFoot),
    column<BalanceConstraint>("right_foot", &BalanceConstraint::rightFoot),
    column<BalanceConstraint>("com_mask", &BalanceConstraint::comMask),
};

const Columns<std::string> kBalanceJointColumns{column<std::string>("joint")};

const Columns<JointLimitOverride> kJointLimitColumns{
    column<JointLimitOverride>("joint", &JointLimitOverride::joint),
    column<JointLimitOverride>("lower_bounds", &JointLimitOverride::lower),
    column<JointLimitOverride>("upper_bounds", &JointLimitOverride::upper),
    column<JointLimitOverride>("velocity", &JointLimitOverride::velocity),
    column<JointLimitOverride>("acceleration", &JointLimitOverride::acceleration),
};

const Columns<MarginOverride> kMarginOverrideColumns{
    column<MarginOverride>("first", &MarginOverride::first),
    column<MarginOverride>("second", &MarginOverride::second),
    column<MarginOverride>("margin", &MarginOverride::margin),
};

const Columns<DisabledPair> kDisabledPairColumns{
    column<DisabledPair>("link1", &DisabledPair::link1),
    column<DisabledPair>("link2", &DisabledPair::link2),
};

const Columns<PreplacementDistance> kPreplacementColumns{
    column<PreplacementDistance>("object", &PreplacementDistance::object),
    column<PreplacementDistance>("contact", &PreplacementDistance::contact),
    column<PreplacementDistance>("distance", &PreplacementDistance::distance),
};

const Columns<TaskModel> kTaskSettingsColumns{
    column<TaskModel>("projection_tolerance", &TaskModel::projectionTolerance),
    column<TaskModel>("error_threshold", &TaskModel::errorThreshold),
    column<TaskModel>("max_projection_iterations", &TaskModel::maxProjectionIterations),
    column<TaskModel>("velocity_scaling", &TaskModel::velocityScaling),
    column<TaskModel>("acceleration_scaling", &TaskModel::accelerationScaling),
    column<TaskModel>(
        "margin_robot_robot", [](auto& t) -> auto& { return t.pairTypeMargins.robotRobot; }),
    column<TaskModel>(
        "margin_robot_object", [](auto& t) -> auto& { return t.pairTypeMargins.robotObject; }),
    column<TaskModel>(
        "margin_robot_environment",
        [](auto& t) -> auto& { return t.pairTypeMargins.robotEnvironment; }),
    column<TaskModel>(
        "margin_object_object", [](auto& t) -> auto& { return t.pairTypeMargins.objectObject; }),
    column<TaskModel>(
        "margin_object_environment",
        [](auto& t) -> auto& { return t.pairTypeMargins.objectEnvironment; }),
};

const Columns<CommandLogEntry> kCommandLogColumns{
    column<CommandLogEntry>("command", &CommandLogEntry::command),
    column<CommandLogEntry>("undone", &CommandLogEntry::undone),
};

const Columns<std::string> kCommandLogMeshColumns{column<std::string>("hash")};

const Columns<SolveSettings> kSolveSettingsColumns{
    column<SolveSettings>("planner", &SolveSettings::planner),
    column<SolveSettings>("planner_parameters", &SolveSettings::plannerParameters),
    column<SolveSettings>("optimizer", &SolveSettings::optimizer),
    column<SolveSettings>("optimizer_parameters", &SolveSettings::optimizerParameters),
    column<SolveSettings>("seed", &SolveSettings::seed),
    column<SolveSettings>("time_limit", &SolveSettings::timeLimit),
    column<SolveSettings>("max_iterations", &SolveSettings::maxIterations),
    column<SolveSettings>("threads", &SolveSettings::threads),
};

const Columns<RunRecord> kRunStartColumns{
    column<RunRecord>("afford_version", &RunRecord::affordVersion),
    column<RunRecord>("started_at", &RunRecord::startedAt),
    column<RunRecord>("writer_host", &RunRecord::writerHost),
    column<RunRecord>("writer_pid", &RunRecord::writerPid),
    column<RunRecord>("cell_hash", &RunRecord::cellHash),
};

const Columns<RunRecord> kRunOutcomeColumns{
    column<RunRecord>("status", &RunRecord::status),
    column<RunRecord>("ended_at", &RunRecord::endedAt),
    column<RunRecord>("message", &RunRecord::message),
    // NULL when no portfolio raced (RunRecord keeps it empty).
    {"winning_planner",
     [](Statement& s, const std::string& parameter, const RunRecord& r) {
       if (r.winningPlanner.empty())
         s.bindNull(parameter);
       else
         s.bind(parameter, r.winningPlanner);
     },
     [](const Statement& s, const std::string& name, RunRecord& r) {
       r.winningPlanner = s.isNull(name) ? std::string() : s.text(name);
     }},
    column<RunRecord>("winning_seed", &RunRecord::winningSeed),
};

const Columns<PlannerStatistics> kRunStatisticsColumns{
    column<PlannerStatistics>("time", &PlannerStatistics::time),
    column<PlannerStatistics>("iterations", &PlannerStatistics::iterations),
    column<PlannerStatistics>("nodes", &PlannerStatistics::nodes),
    column<PlannerStatistics>("connected_components", &PlannerStatistics::connectedComponents),
    column<PlannerStatistics>("states_reached", &PlannerStatistics::statesReached),
    column<PlannerStatistics>("leaves", &PlannerStatistics::leaves),
    column<PlannerStatistics>("e_distribution", &PlannerStatistics::eDistribution),
    column<PlannerStatistics>("e_foliation", &PlannerStatistics::eFoliation),
    column<PlannerStatistics>("path_length", &PlannerStatistics::pathLength),
    column<PlannerStatistics>("optimized_length", &PlannerStatistics::optimizedLength),
    column<PlannerStatistics>("duration", &PlannerStatistics::duration),
};

const Columns<TransitionStatistics> kRunTransitionColumns{
    column<TransitionStatistics>("name", &TransitionStatistics::name),
    column<TransitionStatistics>("tries", &TransitionStatistics::tries),
    column<TransitionStatistics>("projection_failures", &TransitionStatistics::projectionFailures),
    column<TransitionStatistics>("continuity_failures", &TransitionStatistics::continuityFailures),
    column<TransitionStatistics>("collision_failures", &TransitionStatistics::collisionFailures),
    column<TransitionStatistics>("successes", &TransitionStatistics::successes),
};

namespace {

/// A count derived from the trajectory, written for check() and the decoding of the arrays.
template <typename Count>
Column<RunTrajectory> countColumn(std::string name, Count count) {
  return {std::move(name),
          [count](Statement& s, const std::string& parameter, const RunTrajectory& t) {
            s.bind(parameter, std::int64_t(count(t)));
          },
          {}};
}

/// Coordinate or velocity names, whose count must be the `width` column's.
Column<RunTrajectory> namesColumn(std::string name, std::vector<std::string> RunTrajectory::*field,
                                  std::string width) {
  return {std::move(name),
          [field](Statement& s, const std::string& parameter, const RunTrajectory& t) {
            bindValue(s, parameter, t.*field);
          },
          [field, width](const Statement& s, const std::string& column, RunTrajectory& t) {
            readValue(s, column, t.*field);
            if (std::int64_t((t.*field).size()) != s.integer(width))
              throw std::invalid_argument("trajectory coordinate names do not match nq / nv");
          }};
}

/// One vector per sample, each as wide as the `width` column says, packed in one BLOB.
Column<RunTrajectory> samplesColumn(std::string name, std::vector<Vector> RunTrajectory::*field,
                                    std::string width) {
  return {std::move(name),
          [field](Statement& s, const std::string& parameter, const RunTrajectory& t) {
            const std::string bytes = encodeSamples(t.*field);
            s.bind(parameter, BlobView{bytes});
          },
          [field, width](const Statement& s, const std::string& column, RunTrajectory& t) {
            t.*field = decodeSamples(s.blob(column), std::size_t(s.integer("sample_count")),
                                     std::size_t(s.integer(width)), column.c_str());
          }};
}

}  // namespace

const Columns<RunTrajectory> kRunTrajectoryColumns{
    countColumn("sample_count", [](const RunTrajectory& t) { return t.size(); }),
    countColumn("nq", [](const RunTrajectory& t) { return t.coordinateNames.size(); }),
    countColumn("nv", [](const RunTrajectory& t) { return t.velocityNames.size(); }),
    namesColumn("coordinate_names", &RunTrajectory::coordinateNames, "nq"),
    namesColumn("velocity_names", &RunTrajectory::velocityNames, "nv"),
    column<RunTrajectory>("times", &RunTrajectory::times),
    samplesColumn("configurations", &RunTrajectory::configurations, "nq"),
    samplesColumn("velocities", &RunTrajectory::velocities, "nv"),
    column<RunTrajectory>("parameters", &RunTrajectory::parameters),
    column<RunTrajectory>("segments", &RunTrajectory::segments),
    column<RunTrajectory>("transitions", &RunTrajectory::transitions),
    column<RunTrajectory>("stops", &RunTrajectory::stops),
    column<RunTrajectory>("duration", &RunTrajectory::duration),
    column<RunTrajectory>("slowdown", &RunTrajectory::slowdown),
};

const Columns<std::string> kRunTrajectoryLabelColumns{column<std::string>("name")};

const Columns<RunGripperEvent> kRunGripperEventColumns{
    column<RunGripperEvent>("time", &RunGripperEvent::time),
    column<RunGripperEvent>("duration", &RunGripperEvent::duration),
    column<RunGripperEvent>("gripper", &RunGripperEvent::gripper),
    column<RunGripperEvent>("handle", &RunGripperEvent::handle),
    column<RunGripperEvent>("kind", &RunGripperEvent::kind),
};

const Columns<ExportRecord> kExportColumns{
    column<ExportRecord>("run_id", &ExportRecord::run),
    column<ExportRecord>("post_processor", &ExportRecord::postProcessor),
    column<ExportRecord>("robot", &ExportRecord::robot),
    column<ExportRecord>("parameters", &ExportRecord::parameters),
    column<ExportRecord>("files", &ExportRecord::files),
    column<ExportRecord>("output_hash", &ExportRecord::outputHash),
    column<ExportRecord>("afford_version", &ExportRecord::affordVersion),
    column<ExportRecord>("exported_at", &ExportRecord::exportedAt),
};

}  // namespace afford::storage::detail
