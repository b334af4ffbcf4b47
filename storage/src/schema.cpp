#include "schema.hpp"

#include <bit>
#include <stdexcept>

namespace afford::storage::detail {

// Version 1: the cell, its models with mesh bytes by content hash, annotations as rows, task,
// rules, solve settings, runs with statistics and per-transition counts. Never edited: files
// of every later version were once this, and fresh files are made by running it and then every
// migration, so there is a single path to the current schema.
const char* const kCreateVersion1 = R"sql(
CREATE TABLE cell (
  id INTEGER PRIMARY KEY CHECK (id = 1),
  name TEXT NOT NULL,
  summary TEXT NOT NULL
);
CREATE TABLE parts (
  id INTEGER PRIMARY KEY,
  position INTEGER NOT NULL UNIQUE,
  prefix TEXT NOT NULL UNIQUE,
  kind TEXT NOT NULL CHECK (kind IN ('robot', 'object', 'environment')),
  root_joint TEXT NOT NULL
    CHECK (root_joint IN ('fixed', 'revolute', 'continuous', 'prismatic', 'planar', 'floating')),
  base_pose BLOB NOT NULL,
  root_lower BLOB NOT NULL,
  root_upper BLOB NOT NULL,
  urdf_name TEXT NOT NULL,
  urdf TEXT NOT NULL,
  srdf_name TEXT NOT NULL,
  srdf TEXT NOT NULL,
  base_directory TEXT NOT NULL
);
CREATE TABLE meshes (
  hash TEXT PRIMARY KEY,
  size INTEGER NOT NULL,
  bytes BLOB NOT NULL
);
CREATE TABLE part_meshes (
  part_id INTEGER NOT NULL REFERENCES parts(id) ON DELETE CASCADE,
  uri TEXT NOT NULL,
  hash TEXT NOT NULL REFERENCES meshes(hash),
  PRIMARY KEY (part_id, uri)
);
CREATE INDEX part_meshes_by_hash ON part_meshes(hash);
CREATE TABLE grippers (
  id INTEGER PRIMARY KEY,
  part_id INTEGER NOT NULL REFERENCES parts(id) ON DELETE CASCADE,
  position INTEGER NOT NULL,
  name TEXT NOT NULL,
  link TEXT NOT NULL,
  pose BLOB NOT NULL,
  clearance REAL NOT NULL,
  UNIQUE (part_id, position)
);
CREATE TABLE gripper_disabled_links (
  gripper_id INTEGER NOT NULL REFERENCES grippers(id) ON DELETE CASCADE,
  position INTEGER NOT NULL,
  link TEXT NOT NULL,
  PRIMARY KEY (gripper_id, position)
);
CREATE TABLE handles (
  id INTEGER PRIMARY KEY,
  part_id INTEGER NOT NULL REFERENCES parts(id) ON DELETE CASCADE,
  position INTEGER NOT NULL,
  name TEXT NOT NULL,
  link TEXT NOT NULL,
  pose BLOB NOT NULL,
  clearance REAL NOT NULL,
  mask INTEGER NOT NULL CHECK (mask BETWEEN 0 AND 63),
  mask_complement INTEGER CHECK (mask_complement BETWEEN 0 AND 63),
  approach_x REAL NOT NULL,
  approach_y REAL NOT NULL,
  approach_z REAL NOT NULL,
  UNIQUE (part_id, position)
);
CREATE TABLE contacts (
  id INTEGER PRIMARY KEY,
  part_id INTEGER NOT NULL REFERENCES parts(id) ON DELETE CASCADE,
  position INTEGER NOT NULL,
  name TEXT NOT NULL,
  link TEXT NOT NULL,
  UNIQUE (part_id, position)
);
CREATE TABLE contact_points (
  contact_id INTEGER NOT NULL REFERENCES contacts(id) ON DELETE CASCADE,
  position INTEGER NOT NULL,
  x REAL NOT NULL,
  y REAL NOT NULL,
  z REAL NOT NULL,
  PRIMARY KEY (contact_id, position)
);
CREATE TABLE contact_polygons (
  contact_id INTEGER NOT NULL REFERENCES contacts(id) ON DELETE CASCADE,
  position INTEGER NOT NULL,
  vertices BLOB NOT NULL,
  PRIMARY KEY (contact_id, position)
);
CREATE TABLE joint_values (
  role TEXT NOT NULL CHECK (role IN ('initial', 'goal')),
  joint TEXT NOT NULL,
  vals BLOB NOT NULL,
  PRIMARY KEY (role, joint)
);
CREATE TABLE graph_rules (
  position INTEGER PRIMARY KEY,
  grippers TEXT NOT NULL,
  handles TEXT NOT NULL,
  allow INTEGER NOT NULL CHECK (allow IN (0, 1))
);
CREATE TABLE solve_settings (
  id INTEGER PRIMARY KEY CHECK (id = 1),
  planner TEXT NOT NULL,
  planner_parameters TEXT NOT NULL,
  optimizer TEXT NOT NULL,
  optimizer_parameters TEXT NOT NULL,
  seed INTEGER NOT NULL,
  time_limit REAL NOT NULL,
  max_iterations INTEGER NOT NULL,
  threads INTEGER NOT NULL
);
CREATE TABLE runs (
  id INTEGER PRIMARY KEY,
  planner TEXT NOT NULL,
  planner_parameters TEXT NOT NULL,
  optimizer TEXT NOT NULL,
  optimizer_parameters TEXT NOT NULL,
  seed INTEGER NOT NULL,
  time_limit REAL NOT NULL,
  max_iterations INTEGER NOT NULL,
  threads INTEGER NOT NULL,
  afford_version TEXT NOT NULL,
  started_at TEXT NOT NULL,
  ended_at TEXT,
  status TEXT NOT NULL,
  message TEXT NOT NULL DEFAULT '',
  time REAL,
  iterations INTEGER,
  nodes INTEGER,
  connected_components INTEGER,
  states_reached INTEGER,
  leaves INTEGER,
  e_distribution REAL,
  e_foliation REAL,
  path_length REAL,
  optimized_length REAL,
  duration REAL
);
CREATE TABLE run_transitions (
  run_id INTEGER NOT NULL REFERENCES runs(id),
  position INTEGER NOT NULL,
  name TEXT NOT NULL,
  tries INTEGER NOT NULL,
  projection_failures INTEGER NOT NULL,
  continuity_failures INTEGER NOT NULL,
  collision_failures INTEGER NOT NULL,
  successes INTEGER NOT NULL,
  PRIMARY KEY (run_id, position)
);
)sql";

namespace {

// Version 2: who writes a run (host, process id, process start time), so that a run left
// 'running' by a process that died can be told from one still being written. Version-1 files
// could not record it; their 'running' runs are marked interrupted.
const char* const kVersion2 = R"sql(
ALTER TABLE runs ADD COLUMN writer_host TEXT;
ALTER TABLE runs ADD COLUMN writer_pid INTEGER;
ALTER TABLE runs ADD COLUMN writer_process_start TEXT;
UPDATE runs SET status = 'interrupted' WHERE status = 'running';
)sql";

// Version 3: the time-parametrized trajectory of a run's solution (samples as little-endian
// arrays, transition labels and gripper events by name), so exports and replays need no
// re-planning. runs.schema_at_start records the schema of the writer that began a run: solved
// runs begun at version 3 or later must have a trajectory, earlier ones cannot.
const char* const kVersion3 = R"sql(
ALTER TABLE runs ADD COLUMN schema_at_start INTEGER;
CREATE TABLE run_trajectories (
  run_id INTEGER PRIMARY KEY REFERENCES runs(id),
  sample_count INTEGER NOT NULL,
  nq INTEGER NOT NULL,
  nv INTEGER NOT NULL,
  coordinate_names TEXT NOT NULL,
  velocity_names TEXT NOT NULL,
  times BLOB NOT NULL,
  configurations BLOB NOT NULL,
  velocities BLOB NOT NULL,
  parameters BLOB NOT NULL,
  segments BLOB NOT NULL,
  transitions BLOB NOT NULL,
  stops BLOB NOT NULL,
  duration REAL NOT NULL,
  slowdown REAL NOT NULL
);
CREATE TABLE run_trajectory_labels (
  run_id INTEGER NOT NULL REFERENCES run_trajectories(run_id),
  position INTEGER NOT NULL,
  name TEXT NOT NULL,
  PRIMARY KEY (run_id, position)
);
CREATE TABLE run_gripper_events (
  run_id INTEGER NOT NULL REFERENCES run_trajectories(run_id),
  position INTEGER NOT NULL,
  time REAL NOT NULL,
  duration REAL NOT NULL,
  gripper TEXT NOT NULL,
  handle TEXT NOT NULL,
  kind TEXT NOT NULL CHECK (kind IN ('close', 'open')),
  PRIMARY KEY (run_id, position)
);
)sql";

// Version 4: the editor. Graph weights by transition or chain name (CellDescription::
// graphWeights), and the command log: one JSON object per edit, in order, the undone ones
// (available to redo) flagged; written in the same transaction as the cell it produced.
const char* const kVersion4 = R"sql(
CREATE TABLE graph_weights (
  name TEXT PRIMARY KEY,
  weight REAL NOT NULL
);
CREATE TABLE command_log (
  position INTEGER PRIMARY KEY,
  command TEXT NOT NULL,
  undone INTEGER NOT NULL CHECK (undone IN (0, 1))
);
)sql";

// Version 5: the task model beyond joint values (CellDescription::task): the grasps holding
// in the initial and goal states, a complete goal configuration, locked joints (in every
// state, or in the states listed) and the projection settings. Version-4 files had none of
// these: their task is today's default (both ends grasp-free, nothing locked).
const char* const kVersion5 = R"sql(
CREATE TABLE task_grasps (
  role TEXT NOT NULL CHECK (role IN ('initial', 'goal')),
  position INTEGER NOT NULL,
  gripper TEXT NOT NULL,
  handle TEXT NOT NULL,
  PRIMARY KEY (role, position)
);
CREATE TABLE goal_configuration (
  joint TEXT PRIMARY KEY,
  vals BLOB NOT NULL
);
CREATE TABLE locked_joints (
  position INTEGER PRIMARY KEY,
  joint TEXT NOT NULL,
  vals BLOB NOT NULL
);
CREATE TABLE locked_joint_states (
  lock_position INTEGER NOT NULL REFERENCES locked_joints(position) ON DELETE CASCADE,
  position INTEGER NOT NULL,
  state TEXT NOT NULL,
  PRIMARY KEY (lock_position, position)
);
CREATE TABLE state_rules (
  position INTEGER PRIMARY KEY,
  allow INTEGER NOT NULL CHECK (allow IN (0, 1))
);
CREATE TABLE state_rule_patterns (
  rule_position INTEGER NOT NULL REFERENCES state_rules(position) ON DELETE CASCADE,
  position INTEGER NOT NULL,
  gripper TEXT NOT NULL,
  handle TEXT NOT NULL,
  PRIMARY KEY (rule_position, position)
);
CREATE TABLE task_settings (
  id INTEGER PRIMARY KEY CHECK (id = 1),
  projection_tolerance REAL NOT NULL CHECK (projection_tolerance >= 0),
  error_threshold REAL CHECK (error_threshold > 0),
  max_projection_iterations INTEGER CHECK (max_projection_iterations >= 1)
);
INSERT INTO task_settings (id, projection_tolerance) VALUES (1, 1e-3);
)sql";

// Version 6: each run is bound to the cell it solved (storage::cellHash, 64 hex digits), so a
// run whose cell was edited or replaced since is told apart from one of the current cell.
// Runs begun before version 6 have NULL: their cell is unknown.
const char* const kVersion6 = R"sql(
ALTER TABLE runs ADD COLUMN cell_hash TEXT;
)sql";

// Version 7: the controller programs written from runs by post-processors (`afford export
// --format urscript|rapid|krl|joint-trajectory`): which run, post-processor, robot and
// parameters ("KEY=VALUE" as given, a JSON list), the file names (a JSON list) and the SHA-256
// of the files, so a program on a controller can be traced back to the run it came from.
const char* const kVersion7 = R"sql(
CREATE TABLE exports (
  id INTEGER PRIMARY KEY,
  run_id INTEGER NOT NULL REFERENCES runs(id),
  post_processor TEXT NOT NULL,
  robot TEXT NOT NULL,
  parameters TEXT NOT NULL,
  files TEXT NOT NULL,
  output_hash TEXT NOT NULL CHECK (length(output_hash) = 64),
  afford_version TEXT NOT NULL,
  exported_at TEXT NOT NULL
);
CREATE INDEX exports_by_run ON exports(run_id);
)sql";

// Version 8: which planner and seed produced a run's solution (a raced run — several threads,
// or a planner portfolio such as 'auto' — is replayed exactly by solving with these on one
// thread; NULL for runs begun before and for unsolved runs); and the meshes the command log
// refers to by content hash: the log names a part's meshes by SHA-256 instead of carrying
// their bytes in base64 in every entry, and their bytes are kept once in `meshes` for as long
// as the log refers to them (also after the part is removed, for undo).
const char* const kVersion8 = R"sql(
ALTER TABLE runs ADD COLUMN winning_planner TEXT;
ALTER TABLE runs ADD COLUMN winning_seed INTEGER;
CREATE TABLE command_log_meshes (
  hash TEXT PRIMARY KEY REFERENCES meshes(hash)
);
)sql";

// Version 9: the balance of legged robots (TaskModel::balance, HPP's static stability): per
// robot, its feet and the centre-of-mass mask (bits x = 1, y = 2, z = 4), and the joints whose
// subtrees make the centre of mass (none: the whole robot). Earlier files balanced no robot.
const char* const kVersion9 = R"sql(
CREATE TABLE balance_constraints (
  position INTEGER PRIMARY KEY,
  robot TEXT NOT NULL UNIQUE,
  left_foot TEXT NOT NULL,
  right_foot TEXT NOT NULL,
  com_mask INTEGER NOT NULL CHECK (com_mask BETWEEN 1 AND 7)
);
CREATE TABLE balance_com_joints (
  balance_position INTEGER NOT NULL REFERENCES balance_constraints(position) ON DELETE CASCADE,
  position INTEGER NOT NULL,
  joint TEXT NOT NULL,
  PRIMARY KEY (balance_position, position)
);
)sql";

// Version 10: the finger joints of annotated grippers with their open and closed values
// (GripperAnnotation::fingers). A file of version 9 or older has none: its grippers' fingers come
// from nothing until they are edited (grippers of an SRDF the part keeps derive theirs again).
const char* const kVersion10 = R"sql(
CREATE TABLE gripper_fingers (
  gripper_id INTEGER NOT NULL REFERENCES grippers(id) ON DELETE CASCADE,
  position INTEGER NOT NULL,
  joint TEXT NOT NULL,
  open REAL NOT NULL,
  closed REAL NOT NULL,
  PRIMARY KEY (gripper_id, position)
);
)sql";

// Version 11: joint limit overrides (TaskModel::jointLimits, HPP's setJointBounds): per joint,
// position bounds and velocity and acceleration limits (little-endian doubles; an empty array:
// the URDF's), and the velocity and acceleration scaling of the time parametrization. A free
// root's bounds stay the part's (parts.root_lower/root_upper). Version-10 files overrode
// nothing and timed at full speed.
const char* const kVersion11 = R"sql(
CREATE TABLE joint_limits (
  position INTEGER PRIMARY KEY,
  joint TEXT NOT NULL UNIQUE,
  lower_bounds BLOB NOT NULL,
  upper_bounds BLOB NOT NULL,
  velocity BLOB NOT NULL,
  acceleration BLOB NOT NULL
);
ALTER TABLE task_settings ADD COLUMN velocity_scaling REAL NOT NULL DEFAULT 1
  CHECK (velocity_scaling > 0 AND velocity_scaling <= 1);
ALTER TABLE task_settings ADD COLUMN acceleration_scaling REAL NOT NULL DEFAULT 1
  CHECK (acceleration_scaling > 0 AND acceleration_scaling <= 1);
)sql";

// Version 12: collision margins and disabled pairs stated by the task, and preplacement
// distances per object or contact (TaskModel::pairTypeMargins, marginOverrides, disabledPairs,
// preplacementDistances). A statement's empty `second` (`contact`) means "every pair involving
// `first`" ("every contact of the object"). Version-11 files had none: margins 0, no pair
// disabled beyond the SRDFs', the graph's default preplacement distance.
const char* const kVersion12 = R"sql(
ALTER TABLE task_settings ADD COLUMN margin_robot_robot REAL NOT NULL DEFAULT 0
  CHECK (margin_robot_robot >= 0);
ALTER TABLE task_settings ADD COLUMN margin_robot_object REAL NOT NULL DEFAULT 0
  CHECK (margin_robot_object >= 0);
ALTER TABLE task_settings ADD COLUMN margin_robot_environment REAL NOT NULL DEFAULT 0
  CHECK (margin_robot_environment >= 0);
ALTER TABLE task_settings ADD COLUMN margin_object_object REAL NOT NULL DEFAULT 0
  CHECK (margin_object_object >= 0);
ALTER TABLE task_settings ADD COLUMN margin_object_environment REAL NOT NULL DEFAULT 0
  CHECK (margin_object_environment >= 0);
CREATE TABLE margin_overrides (
  position INTEGER PRIMARY KEY,
  first TEXT NOT NULL CHECK (first <> ''),
  second TEXT NOT NULL,
  margin REAL NOT NULL CHECK (margin >= 0)
);
CREATE TABLE disabled_pairs (
  position INTEGER PRIMARY KEY,
  link1 TEXT NOT NULL,
  link2 TEXT NOT NULL,
  CHECK (link1 <> link2)
);
CREATE TABLE preplacement_distances (
  position INTEGER PRIMARY KEY,
  object TEXT NOT NULL,
  contact TEXT NOT NULL,
  distance REAL NOT NULL CHECK (distance >= 0),
  UNIQUE (object, contact)
);
)sql";

}  // namespace

const std::vector<const char*>& migrations() {
  static const std::vector<const char*> steps = {kVersion2,  kVersion3,  kVersion4, kVersion5,
                                                 kVersion6,  kVersion7,  kVersion8, kVersion9,
                                                 kVersion10, kVersion11, kVersion12};
  return steps;
}

std::vector<std::string> requiredTables(int version) {
  std::vector<std::string> tables = {"cell",           "parts",
                                     "meshes",         "part_meshes",
                                     "grippers",       "gripper_disabled_links",
                                     "handles",        "contacts",
                                     "contact_points", "contact_polygons",
                                     "joint_values",   "graph_rules",
                                     "solve_settings", "runs",
                                     "run_transitions"};
  if (version >= 3)
    for (const char* t : {"run_trajectories", "run_trajectory_labels", "run_gripper_events"})
      tables.push_back(t);
  if (version >= 4)
    for (const char* t : {"graph_weights", "command_log"}) tables.push_back(t);
  if (version >= 5)
    for (const char* t :
         {"task_grasps", "goal_configuration", "locked_joints", "locked_joint_states",
          "state_rules", "state_rule_patterns", "task_settings"})
      tables.push_back(t);
  if (version >= 7) tables.push_back("exports");
  if (version >= 8) tables.push_back("command_log_meshes");
  if (version >= 9)
    for (const char* t : {"balance_constraints", "balance_com_joints"}) tables.push_back(t);
  if (version >= 10) tables.push_back("gripper_fingers");
  if (version >= 11) tables.push_back("joint_limits");
  if (version >= 12)
    for (const char* t : {"margin_overrides", "disabled_pairs", "preplacement_distances"})
      tables.push_back(t);
  return tables;
}

std::string encodeDoubles(const double* values, std::size_t count) {
  std::string out(count * 8, '\0');
  for (std::size_t i = 0; i < count; ++i) {
    const auto bits = std::bit_cast<std::uint64_t>(values[i]);
    for (int b = 0; b < 8; ++b) out[8 * i + b] = char((bits >> (8 * b)) & 0xff);
  }
  return out;
}

std::vector<double> decodeDoubles(std::string_view bytes) {
  if (bytes.size() % 8 != 0)
    throw std::invalid_argument("an array of doubles of " + std::to_string(bytes.size()) +
                                " bytes (not a multiple of 8)");
  std::vector<double> out(bytes.size() / 8);
  for (std::size_t i = 0; i < out.size(); ++i) {
    std::uint64_t bits = 0;
    for (int b = 0; b < 8; ++b) bits |= std::uint64_t(std::uint8_t(bytes[8 * i + b])) << (8 * b);
    out[i] = std::bit_cast<double>(bits);
  }
  return out;
}

std::string encodeInt32s(const std::vector<int>& values) {
  std::string out(values.size() * 4, '\0');
  for (std::size_t i = 0; i < values.size(); ++i) {
    const auto bits = std::uint32_t(values[i]);
    for (int b = 0; b < 4; ++b) out[4 * i + b] = char((bits >> (8 * b)) & 0xff);
  }
  return out;
}

std::vector<int> decodeInt32s(std::string_view bytes) {
  if (bytes.size() % 4 != 0)
    throw std::invalid_argument("an array of 32-bit integers of " + std::to_string(bytes.size()) +
                                " bytes (not a multiple of 4)");
  std::vector<int> out(bytes.size() / 4);
  for (std::size_t i = 0; i < out.size(); ++i) {
    std::uint32_t bits = 0;
    for (int b = 0; b < 4; ++b) bits |= std::uint32_t(std::uint8_t(bytes[4 * i + b])) << (8 * b);
    out[i] = std::int32_t(bits);
  }
  return out;
}

std::string encodePose(const SE3& pose) {
  double v[12];
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) v[3 * r + c] = pose.R(r, c);
  for (int k = 0; k < 3; ++k) v[9 + k] = pose.t[k];
  return encodeDoubles(v, 12);
}

SE3 decodePose(std::string_view bytes) {
  const std::vector<double> v = decodeDoubles(bytes);
  if (v.size() != 12)
    throw std::invalid_argument("a pose of " + std::to_string(v.size()) + " doubles (not 12)");
  SE3 pose;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) pose.R(r, c) = v[3 * r + c];
  for (int k = 0; k < 3; ++k) pose.t[k] = v[9 + k];
  return pose;
}

std::string encodeVector3(const Vector3& v) {
  return encodeDoubles(v.data(), 3);
}

Vector3 decodeVector3(std::string_view bytes) {
  const std::vector<double> v = decodeDoubles(bytes);
  if (v.size() != 3)
    throw std::invalid_argument("a 3-vector of " + std::to_string(v.size()) + " doubles");
  return Vector3(v[0], v[1], v[2]);
}

}  // namespace afford::storage::detail
