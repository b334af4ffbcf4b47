#include "afford/storage/project_database.hpp"

#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cassert>
#include <cctype>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <ctime>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "afford/io/urdf.hpp"
#include "afford/storage/cell_hash.hpp"
#include "afford/storage/sha256.hpp"
#include "cell_validation.hpp"
#include "project_database_impl.hpp"
#include "schema.hpp"
#include "sqlite.hpp"

namespace afford::storage {

namespace {

/// A "file:" URI of `path` (absolute, percent-encoded) with `query`.
std::string fileUri(const std::filesystem::path& path, const std::string& query) {
  std::error_code ec;
  const std::string absolute = std::filesystem::absolute(path, ec).string();
  std::string out = "file:";
  static const char hex[] = "0123456789ABCDEF";
  for (unsigned char ch : absolute.empty() ? path.string() : absolute) {
    if (std::isalnum(ch) || ch == '/' || ch == '-' || ch == '_' || ch == '.' || ch == '~') {
      out += char(ch);
    } else {
      out += '%';
      out += hex[ch >> 4];
      out += hex[ch & 15];
    }
  }
  return out + "?" + query;
}

bool writable(const std::filesystem::path& path) {
  return ::access(path.c_str(), W_OK) == 0;
}

std::filesystem::path folderOf(const std::filesystem::path& path) {
  const auto parent = path.parent_path();
  return parent.empty() ? std::filesystem::path(".") : parent;
}

/// The (type, name) of every object a file of schema `version` holds, from the schema's own
/// SQL run on an empty in-memory database.
std::set<std::pair<std::string, std::string>> schemaObjects(int version) {
  Connection reference(":memory:", SQLITE_OPEN_READWRITE | SQLITE_OPEN_MEMORY, 0);
  reference.execute(detail::kCreateVersion1, "building the reference schema");
  for (int v = 1; v < version; ++v)
    reference.execute(detail::migrations().at(std::size_t(v - 1)), "building the reference schema");
  std::set<std::pair<std::string, std::string>> out;
  Statement s(reference, "SELECT type, name FROM sqlite_schema", "building the reference schema");
  while (s.step()) out.emplace(s.text(0), s.text(1));
  return out;
}

}  // namespace

void ProjectDatabase::Impl::migrate() {
  WriteTransaction tx(connection, "upgrading the schema");
  // Read again under the write lock: another process may have upgraded it meanwhile.
  int current = int(pragmaInteger("user_version"));
  const std::string from = std::to_string(current);
  for (; current < kSchemaVersion; ++current)
    connection.execute(detail::migrations().at(std::size_t(current - 1)),
                       "upgrading the schema from version " + from);
  connection.execute("PRAGMA user_version = " + std::to_string(kSchemaVersion),
                     "upgrading the schema");
  tx.commit();
  version = kSchemaVersion;
}

void ProjectDatabase::Impl::refuseForeignObjects() {
  const auto own = schemaObjects(version);
  Statement s(connection, "SELECT type, name FROM sqlite_schema", "reading the schema");
  while (s.step()) {
    const std::string type = s.text(0), name = s.text(1);
    if (own.count({type, name})) continue;
    // SQLite's own bookkeeping tables and the indexes it makes for UNIQUE constraints.
    if (name.rfind("sqlite_", 0) == 0 && (type == "table" || type == "index")) continue;
    throw StorageError(path.string(), "holds " + std::string(type == "index" ? "an " : "a ") +
                                          type + " '" + name +
                                          "', which Afford projects never contain; it was "
                                          "refused (a trigger or view would run or be read by "
                                          "every command). Export what you need with the sqlite3 "
                                          "tool and import the models again");
  }
}

void ProjectDatabase::Impl::markInterruptedRuns() {
  const std::string host = hostName();
  std::vector<RunId> dead;
  {
    Statement s(connection,
                "SELECT id, writer_pid, writer_process_start FROM runs "
                "WHERE status = 'running' AND writer_host = ?",
                "looking for interrupted runs");
    s.bind(1, host);
    while (s.step())
      if (!writerAlive(s.integer(1), s.text(2))) dead.push_back(s.integer(0));
  }
  if (dead.empty()) return;
  // Best effort: when another writer holds the lock, the runs stay running until the next
  // read-write open; opening must not fail for that.
  if (sqlite3_exec(connection.handle(), "BEGIN IMMEDIATE", nullptr, nullptr, nullptr) != SQLITE_OK)
    return;
  try {
    Statement s(connection,
                "UPDATE runs SET status = 'interrupted' WHERE id = ? AND status = 'running'",
                "marking interrupted runs");
    for (RunId id : dead) {
      s.bind(1, id);
      s.run();
    }
    connection.execute("COMMIT", "marking interrupted runs");
  } catch (...) {
    sqlite3_exec(connection.handle(), "ROLLBACK", nullptr, nullptr, nullptr);
    throw;
  }
}

ProjectDatabase::ProjectDatabase(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
ProjectDatabase::ProjectDatabase(ProjectDatabase&&) noexcept = default;
ProjectDatabase& ProjectDatabase::operator=(ProjectDatabase&&) noexcept = default;
ProjectDatabase::~ProjectDatabase() {
  if (!impl_ || !impl_->removeReaderJournals) return;
  const std::filesystem::path path = impl_->path;
  impl_.reset();
  // SQLite removes the -wal and -shm when the last connection closes, but only a connection
  // that may write does; ours could not. One read-write handle that reads the header only
  // closes as that last connection when there is no other.
  try {
    Connection cleaner(path.string(), SQLITE_OPEN_READWRITE, 100);
    cleaner.execute("PRAGMA query_only = ON; SELECT count(*) FROM sqlite_schema",
                    "removing the journals of a read-only connection");
  } catch (const std::exception&) {
    // Another process holds the file or it vanished: its journals are not ours to remove.
  }
}

const std::filesystem::path& ProjectDatabase::path() const {
  return impl_->path;
}
bool ProjectDatabase::readOnly() const {
  return impl_->options.readOnly;
}
int ProjectDatabase::schemaVersion() const {
  return impl_->version;
}

ProjectDatabase ProjectDatabase::create(const std::filesystem::path& path,
                                        const OpenOptions& options) {
  std::error_code ec;
  if (std::filesystem::exists(path, ec)) {
    if (!options.overwrite)
      throw StorageError(path.string(), "already exists; choose another name or overwrite it");
    for (const char* suffix : {"", "-wal", "-shm"})
      std::filesystem::remove(path.string() + suffix, ec);
  }
  OpenOptions o = options;
  o.readOnly = false;
  auto impl = std::make_unique<Impl>(path, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE, o);
  impl->setConnectionPragmas();
  impl->useWal();
  {
    // Fresh files take the same path as old ones: version 1, then every migration.
    WriteTransaction tx(impl->connection, "creating the project");
    impl->connection.execute(detail::kCreateVersion1, "creating the project");
    impl->connection.execute("PRAGMA application_id = " + std::to_string(detail::kApplicationId),
                             "creating the project");
    for (const char* step : detail::migrations())
      impl->connection.execute(step, "creating the project");
    impl->connection.execute("PRAGMA user_version = " + std::to_string(kSchemaVersion),
                             "creating the project");
    impl->connection.execute("INSERT INTO cell (id, name, summary) VALUES (1, '', '')",
                             "creating the project");
    tx.commit();
  }
  impl->version = kSchemaVersion;
  ProjectDatabase db(std::move(impl));
  db.saveSettings(SolveSettings());
  return db;
}

ProjectDatabase ProjectDatabase::open(const std::filesystem::path& path,
                                      const OpenOptions& options) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw StorageError(path.string(), "does not exist or is not a file");
  const int flags = options.readOnly ? SQLITE_OPEN_READONLY : SQLITE_OPEN_READWRITE;
  std::string uri;
  bool removeReaderJournals = false;
  if (options.readOnly) {
    const bool wal = std::filesystem::exists(path.string() + "-wal", ec);
    const bool shm = std::filesystem::exists(path.string() + "-shm", ec);
    const bool folderWritable = writable(folderOf(path));
    // Without a -wal the file holds every commit, and in a folder that cannot be written no
    // writer can start one: the file cannot change while it is read.
    if (!wal && !folderWritable) uri = fileUri(path, "mode=ro&immutable=1");
    removeReaderJournals = !wal && !shm && folderWritable && writable(path);
  }
  auto impl = std::make_unique<Impl>(path, flags, options, uri);
  impl->removeReaderJournals = removeReaderJournals;
  impl->setConnectionPragmas();
  const std::int64_t applicationId = impl->pragmaInteger("application_id");
  const int version = int(impl->pragmaInteger("user_version"));
  if (applicationId != detail::kApplicationId)
    throw StorageError(path.string(),
                       "is not an Afford project: an SQLite database without Afford's tables "
                       "(application_id " +
                           std::to_string(applicationId) + ")");
  if (version > kSchemaVersion)
    throw StorageError(path.string(), "was written by a newer Afford (schema " +
                                          std::to_string(version) + ", this build reads up to " +
                                          std::to_string(kSchemaVersion) + "); upgrade Afford");
  if (version < 1)
    throw StorageError(path.string(), "is not an Afford project: its schema version is " +
                                          std::to_string(version));
  impl->version = version;
  for (const std::string& table : detail::requiredTables(version))
    if (!impl->hasTable(table)) throw impl->damaged("table '" + table + "' is missing");
  impl->refuseForeignObjects();
  if (version < kSchemaVersion) {
    if (options.readOnly)
      throw StorageError(path.string(),
                         "has schema " + std::to_string(version) + " and must be upgraded to " +
                             std::to_string(kSchemaVersion) + "; open it read-write once");
    impl->migrate();
  }
  if (!options.readOnly) {
    impl->useWal();
    impl->markInterruptedRuns();
  }
  return ProjectDatabase(std::move(impl));
}

// ---------------------------------------------------------------------------------------------
// Cell

void ProjectDatabase::Impl::writePart(const CellPart& part, int position) {
  const std::string who = "part '" + part.prefix + "' (" + part.source.urdfName + ")";
  // Every collision mesh must come from the embedded bytes: parse the URDF as buildCell will on
  // another machine, never looking at the file system.
  try {
    ImportOptions check;
    check.useRosPackagePath = false;
    check.loadVisualMeshes = false;
    check.embeddedMeshes = &part.source.meshes;
    parseUrdfString(part.source.urdf, part.source.urdfName, part.source.baseDirectory, check);
  } catch (const std::exception& e) {
    throw StorageError(path.string(), "cannot store " + who + ": " + e.what() +
                                          " (meshes must be embedded: call embedMeshes)");
  }
  PartAnnotations annotations;
  try {
    annotations = annotationsOf(part);
  } catch (const std::exception& e) {
    throw StorageError(path.string(), "cannot store " + who + ": " + e.what());
  }
  const std::string context = "storing " + who;
  std::int64_t partId = 0;
  {
    Statement s(connection,
                "INSERT INTO parts (position, prefix, kind, root_joint, base_pose, root_lower, "
                "root_upper, urdf_name, urdf, srdf_name, srdf, base_directory) "
                "VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)",
                context);
    const std::string pose = detail::encodePose(part.basePose);
    const std::string lower = detail::encodeVector3(part.rootLower);
    const std::string upper = detail::encodeVector3(part.rootUpper);
    s.bindAll(position, part.prefix, toString(part.kind), toString(part.rootJoint), BlobView{pose},
              BlobView{lower}, BlobView{upper}, part.source.urdfName, part.source.urdf,
              part.source.srdfName, part.source.srdf, part.source.baseDirectory);
    s.run();
    partId = s.lastInsertId();
  }
  {
    Statement mesh(connection, "INSERT OR IGNORE INTO meshes (hash, size, bytes) VALUES (?, ?, ?)",
                   context);
    Statement link(connection, "INSERT INTO part_meshes (part_id, uri, hash) VALUES (?, ?, ?)",
                   context);
    for (const auto& [uri, bytes] : part.source.meshes) {
      const std::string hash = sha256Hex(bytes);
      mesh.bindAll(hash, std::int64_t(bytes.size()), BlobView{bytes});
      mesh.run();
      link.bindAll(partId, uri, hash);
      link.run();
    }
  }
  Statement gripper(connection,
                    "INSERT INTO grippers (part_id, position, name, link, pose, clearance) "
                    "VALUES (?, ?, ?, ?, ?, ?)",
                    context);
  Statement disabled(
      connection,
      "INSERT INTO gripper_disabled_links (gripper_id, position, link) VALUES (?, ?, ?)", context);
  Statement finger(connection,
                   "INSERT INTO gripper_fingers (gripper_id, position, joint, open, closed) "
                   "VALUES (?, ?, ?, ?, ?)",
                   context);
  for (std::size_t k = 0; k < annotations.grippers.size(); ++k) {
    const GripperAnnotation& g = annotations.grippers[k];
    const std::string pose = detail::encodePose(g.position);
    gripper.bindAll(partId, int(k), g.name, g.link, BlobView{pose}, g.clearance);
    gripper.run();
    const std::int64_t id = gripper.lastInsertId();
    for (std::size_t l = 0; l < g.disabledCollisionLinks.size(); ++l) {
      disabled.bindAll(id, int(l), g.disabledCollisionLinks[l]);
      disabled.run();
    }
    for (std::size_t f = 0; f < g.fingers.size(); ++f) {
      finger.bindAll(id, int(f), g.fingers[f].joint, g.fingers[f].open, g.fingers[f].closed);
      finger.run();
    }
  }
  Statement handle(connection,
                   "INSERT INTO handles (part_id, position, name, link, pose, clearance, mask, "
                   "mask_complement, approach_x, approach_y, approach_z) "
                   "VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)",
                   context);
  for (std::size_t k = 0; k < annotations.handles.size(); ++k) {
    const HandleAnnotation& h = annotations.handles[k];
    const std::string pose = detail::encodePose(h.position);
    std::optional<std::int64_t> complement;
    if (h.maskComplement) complement = maskBits(*h.maskComplement);
    handle.bindAll(partId, int(k), h.name, h.link, BlobView{pose}, h.clearance, maskBits(h.mask),
                   complement, h.approachingDirection.x(), h.approachingDirection.y(),
                   h.approachingDirection.z());
    handle.run();
  }
  Statement contact(connection,
                    "INSERT INTO contacts (part_id, position, name, link) VALUES (?, ?, ?, ?)",
                    context);
  Statement point(
      connection,
      "INSERT INTO contact_points (contact_id, position, x, y, z) VALUES (?, ?, ?, ?, ?)", context);
  Statement polygon(
      connection, "INSERT INTO contact_polygons (contact_id, position, vertices) VALUES (?, ?, ?)",
      context);
  for (std::size_t k = 0; k < annotations.contacts.size(); ++k) {
    const ContactAnnotation& c = annotations.contacts[k];
    contact.bindAll(partId, int(k), c.name, c.link);
    contact.run();
    const std::int64_t id = contact.lastInsertId();
    for (std::size_t p = 0; p < c.points.size(); ++p) {
      point.bindAll(id, int(p), c.points[p].x(), c.points[p].y(), c.points[p].z());
      point.run();
    }
    for (std::size_t p = 0; p < c.polygons.size(); ++p) {
      const std::string vertices = detail::encodeInt32s(c.polygons[p]);
      polygon.bindAll(id, int(p), BlobView{vertices});
      polygon.run();
    }
  }
}

void ProjectDatabase::Impl::writeTask(const TaskModel& task) {
  const char* context = "saving the task";
  connection.execute(
      "DELETE FROM task_grasps; DELETE FROM goal_configuration; "
      "DELETE FROM locked_joint_states; DELETE FROM locked_joints; "
      "DELETE FROM state_rule_patterns; DELETE FROM state_rules; "
      "DELETE FROM balance_com_joints; DELETE FROM balance_constraints;",
      context);
  {
    Statement s(connection,
                "INSERT INTO task_grasps (role, position, gripper, handle) VALUES (?, ?, ?, ?)",
                context);
    for (const auto& [role, grasps] :
         {std::pair{"initial", &task.initialGrasps}, std::pair{"goal", &task.goalGrasps}})
      for (std::size_t k = 0; k < grasps->size(); ++k) {
        s.bindAll(role, int(k), (*grasps)[k].gripper, (*grasps)[k].handle);
        s.run();
      }
  }
  {
    Statement s(connection, "INSERT INTO goal_configuration (joint, vals) VALUES (?, ?)", context);
    for (const auto& [joint, v] : task.goalConfiguration) {
      const std::string bytes = detail::encodeDoubles(v);
      s.bindAll(joint, BlobView{bytes});
      s.run();
    }
  }
  {
    Statement lock(connection, "INSERT INTO locked_joints (position, joint, vals) VALUES (?, ?, ?)",
                   context);
    Statement state(connection,
                    "INSERT INTO locked_joint_states (lock_position, position, state) "
                    "VALUES (?, ?, ?)",
                    context);
    for (std::size_t k = 0; k < task.lockedJoints.size(); ++k) {
      const LockedJoint& l = task.lockedJoints[k];
      const std::string bytes = detail::encodeDoubles(l.values);
      lock.bindAll(int(k), l.joint, BlobView{bytes});
      lock.run();
      for (std::size_t i = 0; i < l.states.size(); ++i) {
        state.bindAll(int(k), int(i), l.states[i]);
        state.run();
      }
    }
  }
  {
    Statement rule(connection, "INSERT INTO state_rules (position, allow) VALUES (?, ?)", context);
    Statement pattern(connection,
                      "INSERT INTO state_rule_patterns (rule_position, position, gripper, handle) "
                      "VALUES (?, ?, ?, ?)",
                      context);
    for (std::size_t k = 0; k < task.stateRules.size(); ++k) {
      const StateRule& r = task.stateRules[k];
      if (r.grippers.size() != r.handles.size())
        throw std::invalid_argument("state rule " + std::to_string(k) +
                                    ": as many gripper as handle patterns are needed");
      rule.bindAll(int(k), r.allow ? 1 : 0);
      rule.run();
      for (std::size_t i = 0; i < r.grippers.size(); ++i) {
        pattern.bindAll(int(k), int(i), r.grippers[i], r.handles[i]);
        pattern.run();
      }
    }
  }
  {
    Statement balance(connection,
                      "INSERT INTO balance_constraints (position, robot, left_foot, right_foot, "
                      "com_mask) VALUES (?, ?, ?, ?, ?)",
                      context);
    Statement joint(connection,
                    "INSERT INTO balance_com_joints (balance_position, position, joint) "
                    "VALUES (?, ?, ?)",
                    context);
    for (std::size_t k = 0; k < task.balance.size(); ++k) {
      const BalanceConstraint& b = task.balance[k];
      const int mask = (b.comMask[0] ? 1 : 0) | (b.comMask[1] ? 2 : 0) | (b.comMask[2] ? 4 : 0);
      if (mask == 0)
        throw std::invalid_argument("balance of '" + b.robot +
                                    "': the centre-of-mass mask keeps no component");
      balance.bindAll(int(k), b.robot, b.leftFoot, b.rightFoot, mask);
      balance.run();
      for (std::size_t i = 0; i < b.comOf.size(); ++i) {
        joint.bindAll(int(k), int(i), b.comOf[i]);
        joint.run();
      }
    }
  }
  Statement s(connection,
              "INSERT OR REPLACE INTO task_settings (id, projection_tolerance, error_threshold, "
              "max_projection_iterations) VALUES (1, ?, ?, ?)",
              context);
  s.bind(1, task.projectionTolerance);
  s.bind(2, task.errorThreshold);
  s.bind(3, task.maxProjectionIterations);
  s.run();
}

TaskModel ProjectDatabase::Impl::readTask() {
  const char* context = "reading the task";
  Connection& c = connection;
  TaskModel task;
  {
    Statement s(c, "SELECT role, gripper, handle FROM task_grasps ORDER BY role, position",
                context);
    while (s.step())
      (s.text(0) == "goal" ? task.goalGrasps : task.initialGrasps)
          .push_back({s.text(1), s.text(2)});
  }
  {
    Statement s(c, "SELECT joint, vals FROM goal_configuration ORDER BY joint", context);
    while (s.step()) task.goalConfiguration[s.text(0)] = detail::decodeDoubles(s.blob(1));
  }
  {
    Statement locks(c, "SELECT position, joint, vals FROM locked_joints ORDER BY position",
                    context);
    Statement states(c,
                     "SELECT state FROM locked_joint_states WHERE lock_position = ? "
                     "ORDER BY position",
                     context);
    while (locks.step()) {
      LockedJoint l;
      l.joint = locks.text(1);
      l.values = detail::decodeDoubles(locks.blob(2));
      states.bind(1, locks.integer(0));
      while (states.step()) l.states.push_back(states.text(0));
      states.reset();
      task.lockedJoints.push_back(std::move(l));
    }
  }
  {
    Statement rules(c, "SELECT position, allow FROM state_rules ORDER BY position", context);
    Statement patterns(c,
                       "SELECT gripper, handle FROM state_rule_patterns WHERE rule_position = ? "
                       "ORDER BY position",
                       context);
    while (rules.step()) {
      StateRule r;
      r.allow = rules.integer(1) != 0;
      patterns.bind(1, rules.integer(0));
      while (patterns.step()) {
        r.grippers.push_back(patterns.text(0));
        r.handles.push_back(patterns.text(1));
      }
      patterns.reset();
      task.stateRules.push_back(std::move(r));
    }
  }
  {
    Statement balance(c,
                      "SELECT position, robot, left_foot, right_foot, com_mask "
                      "FROM balance_constraints ORDER BY position",
                      context);
    Statement joints(c,
                     "SELECT joint FROM balance_com_joints WHERE balance_position = ? "
                     "ORDER BY position",
                     context);
    while (balance.step()) {
      BalanceConstraint b;
      b.robot = balance.text(1);
      b.leftFoot = balance.text(2);
      b.rightFoot = balance.text(3);
      const auto mask = balance.integer(4);
      b.comMask = {(mask & 1) != 0, (mask & 2) != 0, (mask & 4) != 0};
      joints.bind(1, balance.integer(0));
      while (joints.step()) b.comOf.push_back(joints.text(0));
      joints.reset();
      task.balance.push_back(std::move(b));
    }
  }
  Statement s(c,
              "SELECT projection_tolerance, error_threshold, max_projection_iterations "
              "FROM task_settings WHERE id = 1",
              context);
  if (s.step()) {
    task.projectionTolerance = s.real(0);
    if (!s.isNull(1)) task.errorThreshold = s.real(1);
    if (!s.isNull(2)) task.maxProjectionIterations = static_cast<int>(s.integer(2));
  }
  return task;
}

void ProjectDatabase::Impl::writeCell(const CellDescription& cell) {
  const char* context = "saving the cell";
  connection.execute("DELETE FROM parts; DELETE FROM joint_values; DELETE FROM graph_rules;",
                     context);
  {
    Statement s(connection, "INSERT OR REPLACE INTO cell (id, name, summary) VALUES (1, ?, ?)",
                context);
    s.bindAll(cell.name, cell.summary);
    s.run();
  }
  for (std::size_t k = 0; k < cell.parts.size(); ++k) writePart(cell.parts[k], int(k));
  {
    Statement s(connection, "INSERT INTO joint_values (role, joint, vals) VALUES (?, ?, ?)",
                context);
    for (const auto& [role, values] :
         {std::pair{"initial", &cell.initialJointValues}, std::pair{"goal", &cell.goalJointValues}})
      for (const auto& [joint, v] : *values) {
        const std::string bytes = detail::encodeDoubles(v);
        s.bindAll(role, joint, BlobView{bytes});
        s.run();
      }
  }
  {
    Statement s(connection,
                "INSERT INTO graph_rules (position, grippers, handles, allow) VALUES (?, ?, ?, ?)",
                context);
    for (std::size_t k = 0; k < cell.graphRules.size(); ++k) {
      const GraphRule& r = cell.graphRules[k];
      s.bindAll(int(k), r.grippers, r.handles, r.allow ? 1 : 0);
      s.run();
    }
  }
  {
    connection.execute("DELETE FROM graph_weights", context);
    Statement s(connection, "INSERT INTO graph_weights (name, weight) VALUES (?, ?)", context);
    for (const auto& [name, weight] : cell.graphWeights) {
      s.bindAll(name, weight);
      s.run();
    }
  }
  writeTask(cell.task);
  dropUnreferencedMeshes(context);
}

void ProjectDatabase::Impl::dropUnreferencedMeshes(const std::string& context) {
  // Mesh bytes are shared by content: drop those neither a part nor the command log refers to.
  connection.execute(version >= 8 ? "DELETE FROM meshes WHERE hash NOT IN (SELECT hash FROM "
                                    "part_meshes UNION SELECT hash FROM command_log_meshes)"
                                  : "DELETE FROM meshes WHERE hash NOT IN (SELECT hash FROM "
                                    "part_meshes)",
                     context);
}

void ProjectDatabase::saveCell(const CellDescription& cell) {
  WriteTransaction tx(impl_->connection, "saving the cell");
  impl_->writeCell(cell);
  tx.commit();
}

CellDescription ProjectDatabase::loadCell() const {
  Connection& c = impl_->connection;
  const char* context = "loading the cell";
  ReadTransaction snapshot(c, context);
  CellDescription cell;
  try {
    {
      Statement s(c, "SELECT name, summary FROM cell WHERE id = 1", context);
      if (!s.step()) throw std::invalid_argument("the cell row is missing");
      cell.name = s.text(0);
      cell.summary = s.text(1);
    }
    std::vector<std::int64_t> partIds;
    {
      Statement s(c,
                  "SELECT id, prefix, kind, root_joint, base_pose, root_lower, root_upper, "
                  "urdf_name, urdf, srdf_name, srdf, base_directory FROM parts ORDER BY position",
                  context);
      while (s.step()) {
        CellPart p;
        partIds.push_back(s.integer(0));
        p.prefix = s.text(1);
        p.kind = partKindFromString(s.text(2));
        p.rootJoint = jointTypeFromString(s.text(3));
        p.basePose = detail::decodePose(s.blob(4));
        p.rootLower = detail::decodeVector3(s.blob(5));
        p.rootUpper = detail::decodeVector3(s.blob(6));
        p.source.urdfName = s.text(7);
        p.source.urdf = s.text(8);
        p.source.srdfName = s.text(9);
        p.source.srdf = s.text(10);
        p.source.baseDirectory = s.text(11);
        p.annotations = PartAnnotations();
        cell.parts.push_back(std::move(p));
      }
    }
    Statement meshes(c,
                     "SELECT pm.uri, pm.hash, m.bytes FROM part_meshes pm "
                     "LEFT JOIN meshes m ON m.hash = pm.hash WHERE pm.part_id = ?",
                     context);
    Statement grippers(c,
                       "SELECT id, name, link, pose, clearance FROM grippers WHERE part_id = ? "
                       "ORDER BY position",
                       context);
    Statement disabled(c,
                       "SELECT link FROM gripper_disabled_links WHERE gripper_id = ? "
                       "ORDER BY position",
                       context);
    Statement fingers(c,
                      "SELECT joint, open, closed FROM gripper_fingers WHERE gripper_id = ? "
                      "ORDER BY position",
                      context);
    Statement handles(c,
                      "SELECT name, link, pose, clearance, mask, mask_complement, approach_x, "
                      "approach_y, approach_z FROM handles WHERE part_id = ? ORDER BY position",
                      context);
    Statement contacts(c, "SELECT id, name, link FROM contacts WHERE part_id = ? ORDER BY position",
                       context);
    Statement points(c, "SELECT x, y, z FROM contact_points WHERE contact_id = ? ORDER BY position",
                     context);
    Statement polygons(c,
                       "SELECT vertices FROM contact_polygons WHERE contact_id = ? "
                       "ORDER BY position",
                       context);
    for (std::size_t k = 0; k < cell.parts.size(); ++k) {
      CellPart& part = cell.parts[k];
      PartAnnotations& a = *part.annotations;
      meshes.bind(1, partIds[k]);
      while (meshes.step()) {
        if (meshes.isNull(2))
          throw std::invalid_argument("the bytes of mesh '" + meshes.text(0) + "' of part '" +
                                      part.prefix + "' (" + meshes.text(1) + ") are missing");
        part.source.meshes[meshes.text(0)] = meshes.blob(2);
      }
      meshes.reset();
      grippers.bind(1, partIds[k]);
      while (grippers.step()) {
        GripperAnnotation g;
        g.name = grippers.text(1);
        g.link = grippers.text(2);
        g.position = detail::decodePose(grippers.blob(3));
        g.clearance = grippers.real(4);
        disabled.bind(1, grippers.integer(0));
        while (disabled.step()) g.disabledCollisionLinks.push_back(disabled.text(0));
        disabled.reset();
        fingers.bind(1, grippers.integer(0));
        while (fingers.step())
          g.fingers.push_back({fingers.text(0), fingers.real(1), fingers.real(2)});
        fingers.reset();
        a.grippers.push_back(std::move(g));
      }
      grippers.reset();
      handles.bind(1, partIds[k]);
      while (handles.step()) {
        HandleAnnotation h;
        h.name = handles.text(0);
        h.link = handles.text(1);
        h.position = detail::decodePose(handles.blob(2));
        h.clearance = handles.real(3);
        h.mask = maskFromBits(handles.integer(4));
        if (!handles.isNull(5)) h.maskComplement = maskFromBits(handles.integer(5));
        h.approachingDirection = Vector3(handles.real(6), handles.real(7), handles.real(8));
        a.handles.push_back(std::move(h));
      }
      handles.reset();
      contacts.bind(1, partIds[k]);
      while (contacts.step()) {
        ContactAnnotation ca;
        ca.name = contacts.text(1);
        ca.link = contacts.text(2);
        points.bind(1, contacts.integer(0));
        while (points.step())
          ca.points.emplace_back(points.real(0), points.real(1), points.real(2));
        points.reset();
        polygons.bind(1, contacts.integer(0));
        while (polygons.step()) ca.polygons.push_back(detail::decodeInt32s(polygons.blob(0)));
        polygons.reset();
        a.contacts.push_back(std::move(ca));
      }
      contacts.reset();
    }
    {
      Statement s(c, "SELECT role, joint, vals FROM joint_values ORDER BY role, joint", context);
      while (s.step()) {
        auto& target = s.text(0) == "goal" ? cell.goalJointValues : cell.initialJointValues;
        target[s.text(1)] = detail::decodeDoubles(s.blob(2));
      }
    }
    {
      Statement s(c, "SELECT grippers, handles, allow FROM graph_rules ORDER BY position", context);
      while (s.step()) cell.graphRules.push_back({s.text(0), s.text(1), s.integer(2) != 0});
    }
    {
      Statement s(c, "SELECT name, weight FROM graph_weights ORDER BY name", context);
      while (s.step()) cell.graphWeights[s.text(0)] = s.real(1);
    }
    cell.task = impl_->readTask();
    detail::validateStoredCell(cell);
  } catch (const std::invalid_argument& e) {
    throw impl_->damaged(e.what());
  }
  return cell;
}

std::string ProjectDatabase::storedCellHash() const {
  const CellDescription cell = loadCell();
  try {
    return cellHash(cell);
  } catch (const std::exception& e) {
    throw impl_->damaged(e.what());
  }
}

void ProjectDatabase::writeLocked(const std::function<void()>& body) {
  if (impl_->options.readOnly)
    throw std::logic_error("writeLocked on a read-only connection to " + impl_->path.string());
  assert(sqlite3_get_autocommit(impl_->connection.handle()) != 0);
  WriteTransaction tx(impl_->connection, "editing the project");
  body();
  tx.commit();
}

void ProjectDatabase::saveProject(const CellDescription& cell, const SolveSettings& settings,
                                  const std::vector<CommandLogEntry>& commandLog,
                                  const std::map<std::string, std::string>& logMeshes) {
  validate(settings);
  for (std::size_t k = 1; k < commandLog.size(); ++k)
    if (commandLog[k - 1].undone && !commandLog[k].undone)
      throw std::invalid_argument("command log entry " + std::to_string(k) +
                                  " is not undone but follows an undone entry");
  const char* context = "saving the project";
  WriteTransaction tx(impl_->connection, context);
  impl_->writeCell(cell);
  impl_->writeSettings(settings);
  impl_->connection.execute("DELETE FROM command_log", context);
  Statement s(impl_->connection,
              "INSERT INTO command_log (position, command, undone) VALUES (?, ?, ?)", context);
  for (std::size_t k = 0; k < commandLog.size(); ++k) {
    s.bindAll(int(k), commandLog[k].command, commandLog[k].undone ? 1 : 0);
    s.run();
  }
  impl_->connection.execute("DELETE FROM command_log_meshes", context);
  Statement present(impl_->connection, "SELECT 1 FROM meshes WHERE hash = ?", context);
  Statement bytes(impl_->connection, "INSERT INTO meshes (hash, size, bytes) VALUES (?, ?, ?)",
                  context);
  Statement listed(impl_->connection, "INSERT INTO command_log_meshes (hash) VALUES (?)", context);
  for (const auto& [hash, data] : logMeshes) {
    present.bind(1, hash);
    const bool stored = present.step();
    present.reset();
    // Bytes already stored were checked when stored; new ones must match their key.
    if (!stored) {
      if (sha256Hex(data) != hash)
        throw std::invalid_argument("saveProject: the command log's mesh bytes of " +
                                    std::to_string(data.size()) + " bytes do not hash to " + hash);
      bytes.bindAll(hash, std::int64_t(data.size()), BlobView{data});
      bytes.run();
    }
    listed.bind(1, hash);
    listed.run();
  }
  impl_->dropUnreferencedMeshes(context);
  tx.commit();
}

std::map<std::string, std::string> ProjectDatabase::loadCommandLogMeshes() const {
  std::map<std::string, std::string> out;
  if (impl_->version < 8) return out;
  Statement s(impl_->connection,
              "SELECT l.hash, m.bytes FROM command_log_meshes l JOIN meshes m ON m.hash = l.hash",
              "loading the command log's meshes");
  while (s.step()) out.emplace(s.text(0), s.blob(1));
  return out;
}

std::vector<CommandLogEntry> ProjectDatabase::loadCommandLog() const {
  Statement s(impl_->connection, "SELECT command, undone FROM command_log ORDER BY position",
              "loading the command log");
  std::vector<CommandLogEntry> out;
  while (s.step()) out.push_back({s.text(0), s.integer(1) != 0});
  return out;
}

// ---------------------------------------------------------------------------------------------
// Settings

void ProjectDatabase::saveSettings(const SolveSettings& settings) {
  validate(settings);
  WriteTransaction tx(impl_->connection, "saving the solve settings");
  impl_->writeSettings(settings);
  tx.commit();
}

void ProjectDatabase::Impl::writeSettings(const SolveSettings& settings) {
  const char* context = "saving the solve settings";
  Statement s(connection,
              "INSERT OR REPLACE INTO solve_settings (id, planner, planner_parameters, optimizer, "
              "optimizer_parameters, seed, time_limit, max_iterations, threads) "
              "VALUES (1, ?, ?, ?, ?, ?, ?, ?, ?)",
              context);
  s.bindAll(settings.planner, jsonStrings(settings.plannerParameters), settings.optimizer,
            jsonStrings(settings.optimizerParameters), std::int64_t(settings.seed),
            settings.timeLimit, settings.maxIterations, settings.threads);
  s.run();
}

SolveSettings ProjectDatabase::loadSettings() const {
  Statement s(impl_->connection,
              "SELECT planner, planner_parameters, optimizer, optimizer_parameters, seed, "
              "time_limit, max_iterations, threads FROM solve_settings WHERE id = 1",
              "loading the solve settings");
  SolveSettings out;
  if (!s.step()) return out;
  try {
    out.planner = s.text(0);
    out.plannerParameters = stringsFromJson(s.text(1));
    out.optimizer = s.text(2);
    out.optimizerParameters = stringsFromJson(s.text(3));
  } catch (const std::invalid_argument& e) {
    throw impl_->damaged(std::string("solve settings: ") + e.what());
  }
  out.seed = std::uint64_t(s.integer(4));
  out.timeLimit = s.real(5);
  out.maxIterations = s.integer(6);
  const std::int64_t threads = s.integer(7);
  out.threads = int(std::clamp<std::int64_t>(threads, std::numeric_limits<int>::min(),
                                             std::numeric_limits<int>::max()));
  try {
    validate(out);
  } catch (const std::invalid_argument& e) {
    throw impl_->damaged(e.what());
  }
  return out;
}

}  // namespace afford::storage
