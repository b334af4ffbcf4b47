// ProjectDatabase: the cell (parts with their sources, meshes and annotations, joint values,
// graph rules and weights) and the task model, written and read through the table codecs.
#include <atomic>
#include <cmath>
#include <optional>
#include <set>

#include "afford/io/srdf.hpp"
#include "afford/io/urdf.hpp"
#include "afford/io/value_check.hpp"
#include "afford/model/finger_joints.hpp"
#include "afford/storage/cell_hash.hpp"
#include "afford/storage/sha256.hpp"
#include "cell_validation.hpp"
#include "project_database_impl.hpp"
#include "table_codecs.hpp"

namespace afford::storage {

namespace {

std::atomic<std::size_t> storedUrdfParses{0};

/// Writes `items` into `table` with their index as `position`.
template <typename T>
void writeList(Connection& connection, const detail::Columns<T>& columns, const char* table,
               const std::vector<T>& items, const char* context) {
  Statement s(connection, columns.insertInto(table, {"position"}), context);
  for (std::size_t k = 0; k < items.size(); ++k) {
    s.bind(":position", int(k));
    columns.bind(s, items[k]);
    s.run();
  }
}

/// The rows of `table` in `position` order.
template <typename T>
std::vector<T> readList(Connection& connection, const detail::Columns<T>& columns,
                        const char* table, const char* context) {
  Statement s(connection, columns.selectFrom(table, "ORDER BY position"), context);
  std::vector<T> out;
  while (s.step()) out.push_back(columns.read(s));
  return out;
}

/// A part's URDF parsed as buildCell parses it on another machine: meshes from the embedded
/// bytes only, never from the file system (a collision mesh whose bytes are missing throws).
RobotDescription parseStoredUrdf(const CellPart& part) {
  ++storedUrdfParses;
  ImportOptions options;
  options.useRosPackagePath = false;
  options.loadVisualMeshes = false;
  options.embeddedMeshes = &part.source.meshes;
  return parseUrdfString(part.source.urdf, part.source.urdfName, part.source.baseDirectory,
                         options);
}

/// annotationsOf(part), taking the kinematic tree the finger joints are derived from from
/// `robot` (called only then) instead of parsing the URDF again.
template <typename Robot>
PartAnnotations annotationsToStore(const CellPart& part, Robot robot) {
  if (part.annotations) return *part.annotations;
  PartAnnotations out;
  if (part.source.srdf.empty()) return out;
  SemanticDescription s = parseSrdfString(part.source.srdf, part.source.srdfName);
  if (part.kind == PartKind::Robot && !s.grippers.empty()) completeFingerJoints(robot(), s);
  out.grippers = std::move(s.grippers);
  out.handles = std::move(s.handles);
  out.contacts = std::move(s.contacts);
  return out;
}

/// What the check of a part's URDF depends on: its text and its mesh bytes by URI (hashes).
std::string sourceKey(const std::string& urdf, const std::map<std::string, std::string>& hashes) {
  std::string key = urdf;
  for (const auto& [uri, hash] : hashes) key += '\n' + uri + '\n' + hash;
  return key;
}

}  // namespace

std::size_t detail::storedUrdfParseCount() {
  return storedUrdfParses.load();
}

std::set<std::string> ProjectDatabase::Impl::checkedSources() {
  const char* context = "reading the stored parts";
  std::set<std::string> out;
  Statement parts(connection, "SELECT id, urdf FROM parts", context);
  Statement meshes(connection,
                   kPartMeshColumns.selectFrom("part_meshes", "WHERE part_id = :part_id"), context);
  while (parts.step()) {
    std::map<std::string, std::string> hashes;
    meshes.bind(":part_id", parts.integer("id"));
    while (meshes.step()) {
      const PartMesh m = kPartMeshColumns.read(meshes);
      hashes[m.uri] = m.hash;
    }
    meshes.reset();
    out.insert(sourceKey(parts.text("urdf"), hashes));
  }
  return out;
}

void ProjectDatabase::Impl::writePart(const CellPart& part, int position,
                                      const std::set<std::string>& checked) {
  const std::string who = "part '" + part.prefix + "' (" + part.source.urdfName + ")";
  std::map<std::string, std::string> hashes;
  for (const auto& [uri, bytes] : part.source.meshes) hashes[uri] = sha256Hex(bytes);
  // Every collision mesh must come from the embedded bytes. Sources stored before were
  // checked then, and the check depends on nothing else: their URDF is parsed only when the
  // SRDF's grippers need the kinematic tree for their finger joints.
  std::optional<RobotDescription> robot;
  auto parsed = [&]() -> const RobotDescription& {
    if (!robot) robot = parseStoredUrdf(part);
    return *robot;
  };
  PartAnnotations annotations;
  try {
    if (!checked.count(sourceKey(part.source.urdf, hashes))) parsed();
  } catch (const std::exception& e) {
    throw StorageError(path.string(), "cannot store " + who + ": " + e.what() +
                                          " (meshes must be embedded: call embedMeshes)");
  }
  try {
    annotations = annotationsToStore(part, parsed);
  } catch (const std::exception& e) {
    throw StorageError(path.string(), "cannot store " + who + ": " + e.what());
  }
  const std::string context = "storing " + who;
  std::int64_t partId = 0;
  {
    Statement s(connection, kPartColumns.insertInto("parts", {"position"}), context);
    s.bind(":position", position);
    kPartColumns.bind(s, part);
    s.run();
    partId = s.lastInsertId();
  }
  {
    Statement present(connection, "SELECT 1 FROM meshes WHERE hash = :hash", context);
    Statement mesh(connection, kMeshColumns.insertInto("meshes"), context);
    Statement link(connection, kPartMeshColumns.insertInto("part_meshes", {"part_id"}), context);
    for (const auto& [uri, bytes] : part.source.meshes) {
      const std::string& hash = hashes.at(uri);
      present.bind(":hash", hash);
      const bool stored = present.step();
      present.reset();
      if (!stored) {
        kMeshColumns.bind(mesh, {hash, {bytes}});
        mesh.run();
      }
      link.bind(":part_id", partId);
      kPartMeshColumns.bind(link, {uri, hash});
      link.run();
    }
  }
  Statement gripper(connection, kGripperColumns.insertInto("grippers", {"part_id", "position"}),
                    context);
  Statement disabled(
      connection,
      kDisabledLinkColumns.insertInto("gripper_disabled_links", {"gripper_id", "position"}),
      context);
  Statement finger(connection,
                   kFingerColumns.insertInto("gripper_fingers", {"gripper_id", "position"}),
                   context);
  for (std::size_t k = 0; k < annotations.grippers.size(); ++k) {
    const GripperAnnotation& g = annotations.grippers[k];
    gripper.bind(":part_id", partId).bind(":position", int(k));
    kGripperColumns.bind(gripper, g);
    gripper.run();
    const std::int64_t id = gripper.lastInsertId();
    for (std::size_t l = 0; l < g.disabledCollisionLinks.size(); ++l) {
      disabled.bind(":gripper_id", id).bind(":position", int(l));
      kDisabledLinkColumns.bind(disabled, g.disabledCollisionLinks[l]);
      disabled.run();
    }
    for (std::size_t f = 0; f < g.fingers.size(); ++f) {
      finger.bind(":gripper_id", id).bind(":position", int(f));
      kFingerColumns.bind(finger, g.fingers[f]);
      finger.run();
    }
  }
  Statement handle(connection, kHandleColumns.insertInto("handles", {"part_id", "position"}),
                   context);
  for (std::size_t k = 0; k < annotations.handles.size(); ++k) {
    handle.bind(":part_id", partId).bind(":position", int(k));
    kHandleColumns.bind(handle, annotations.handles[k]);
    handle.run();
  }
  Statement contact(connection, kContactColumns.insertInto("contacts", {"part_id", "position"}),
                    context);
  Statement point(connection,
                  kContactPointColumns.insertInto("contact_points", {"contact_id", "position"}),
                  context);
  Statement polygon(
      connection, kContactPolygonColumns.insertInto("contact_polygons", {"contact_id", "position"}),
      context);
  for (std::size_t k = 0; k < annotations.contacts.size(); ++k) {
    const ContactAnnotation& c = annotations.contacts[k];
    contact.bind(":part_id", partId).bind(":position", int(k));
    kContactColumns.bind(contact, c);
    contact.run();
    const std::int64_t id = contact.lastInsertId();
    for (std::size_t p = 0; p < c.points.size(); ++p) {
      point.bind(":contact_id", id).bind(":position", int(p));
      kContactPointColumns.bind(point, c.points[p]);
      point.run();
    }
    for (std::size_t p = 0; p < c.polygons.size(); ++p) {
      polygon.bind(":contact_id", id).bind(":position", int(p));
      kContactPolygonColumns.bind(polygon, c.polygons[p]);
      polygon.run();
    }
  }
}

void ProjectDatabase::Impl::writeTask(const TaskModel& task) {
  const char* context = "saving the task";
  for (const auto& [scaling, what] :
       {std::pair{task.velocityScaling, "the velocity scaling"},
        std::pair{task.accelerationScaling, "the acceleration scaling"}})
    if (const auto problem = io::scalingProblem(scaling, what))
      throw std::invalid_argument("task: " + *problem);
  const auto distance = [](double d, const std::string& what) {
    if (!(d >= 0.0) || !std::isfinite(d))
      throw std::invalid_argument(what + " " + std::to_string(d) + " (must be finite and >= 0)");
  };
  for (PairType t : kPairTypes)
    distance(task.pairTypeMargins.of(t), std::string("the ") + toString(t) + " margin");
  for (const MarginOverride& m : task.marginOverrides)
    distance(m.margin,
             "the margin of '" + m.first + (m.second.empty() ? "" : "' / '" + m.second) + "'");
  for (const PreplacementDistance& p : task.preplacementDistances)
    distance(p.distance,
             "the preplacement distance of '" + (p.contact.empty() ? p.object : p.contact) + "'");
  connection.execute(
      "DELETE FROM task_grasps; DELETE FROM goal_configuration; "
      "DELETE FROM locked_joint_states; DELETE FROM locked_joints; "
      "DELETE FROM state_rule_patterns; DELETE FROM state_rules; "
      "DELETE FROM balance_com_joints; DELETE FROM balance_constraints; "
      "DELETE FROM joint_limits; DELETE FROM margin_overrides; DELETE FROM disabled_pairs; "
      "DELETE FROM preplacement_distances;",
      context);
  writeList(connection, kJointLimitColumns, "joint_limits", task.jointLimits, context);
  writeList(connection, kMarginOverrideColumns, "margin_overrides", task.marginOverrides, context);
  writeList(connection, kDisabledPairColumns, "disabled_pairs", task.disabledPairs, context);
  writeList(connection, kPreplacementColumns, "preplacement_distances", task.preplacementDistances,
            context);
  {
    Statement s(connection, kGraspColumns.insertInto("task_grasps", {"role", "position"}), context);
    for (const auto& [role, grasps] :
         {std::pair{"initial", &task.initialGrasps}, std::pair{"goal", &task.goalGrasps}})
      for (std::size_t k = 0; k < grasps->size(); ++k) {
        s.bind(":role", role).bind(":position", int(k));
        kGraspColumns.bind(s, (*grasps)[k]);
        s.run();
      }
  }
  {
    Statement s(connection, kJointValueColumns.insertInto("goal_configuration"), context);
    for (const auto& [joint, values] : task.goalConfiguration) {
      kJointValueColumns.bind(s, {joint, values});
      s.run();
    }
  }
  {
    Statement lock(connection, kLockedJointColumns.insertInto("locked_joints", {"position"}),
                   context);
    Statement state(
        connection,
        kLockedJointStateColumns.insertInto("locked_joint_states", {"lock_position", "position"}),
        context);
    for (std::size_t k = 0; k < task.lockedJoints.size(); ++k) {
      const LockedJoint& l = task.lockedJoints[k];
      lock.bind(":position", int(k));
      kLockedJointColumns.bind(lock, l);
      lock.run();
      for (std::size_t i = 0; i < l.states.size(); ++i) {
        state.bind(":lock_position", int(k)).bind(":position", int(i));
        kLockedJointStateColumns.bind(state, l.states[i]);
        state.run();
      }
    }
  }
  {
    Statement rule(connection, kStateRuleColumns.insertInto("state_rules", {"position"}), context);
    Statement pattern(
        connection, kGraspColumns.insertInto("state_rule_patterns", {"rule_position", "position"}),
        context);
    for (std::size_t k = 0; k < task.stateRules.size(); ++k) {
      const StateRule& r = task.stateRules[k];
      if (r.grippers.size() != r.handles.size())
        throw std::invalid_argument("state rule " + std::to_string(k) +
                                    ": as many gripper as handle patterns are needed");
      rule.bind(":position", int(k));
      kStateRuleColumns.bind(rule, r);
      rule.run();
      for (std::size_t i = 0; i < r.grippers.size(); ++i) {
        pattern.bind(":rule_position", int(k)).bind(":position", int(i));
        kGraspColumns.bind(pattern, {r.grippers[i], r.handles[i]});
        pattern.run();
      }
    }
  }
  {
    Statement balance(connection, kBalanceColumns.insertInto("balance_constraints", {"position"}),
                      context);
    Statement joint(
        connection,
        kBalanceJointColumns.insertInto("balance_com_joints", {"balance_position", "position"}),
        context);
    for (std::size_t k = 0; k < task.balance.size(); ++k) {
      const BalanceConstraint& b = task.balance[k];
      if (!b.comMask[0] && !b.comMask[1] && !b.comMask[2])
        throw std::invalid_argument("balance of '" + b.robot +
                                    "': the centre-of-mass mask keeps no component");
      balance.bind(":position", int(k));
      kBalanceColumns.bind(balance, b);
      balance.run();
      for (std::size_t i = 0; i < b.comOf.size(); ++i) {
        joint.bind(":balance_position", int(k)).bind(":position", int(i));
        kBalanceJointColumns.bind(joint, b.comOf[i]);
        joint.run();
      }
    }
  }
  Statement s(connection,
              "INSERT OR REPLACE INTO task_settings (id, " + kTaskSettingsColumns.names() +
                  ") VALUES (1, " + kTaskSettingsColumns.parameters() + ")",
              context);
  kTaskSettingsColumns.bind(s, task);
  s.run();
}

TaskModel ProjectDatabase::Impl::readTask() {
  const char* context = "reading the task";
  Connection& c = connection;
  TaskModel task;
  {
    Statement s(c, kGraspColumns.selectFrom("task_grasps", "ORDER BY role, position", {"role"}),
                context);
    while (s.step())
      (s.text("role") == "goal" ? task.goalGrasps : task.initialGrasps)
          .push_back(kGraspColumns.read(s));
  }
  {
    Statement s(c, kJointValueColumns.selectFrom("goal_configuration", "ORDER BY joint"), context);
    while (s.step()) {
      JointValues v = kJointValueColumns.read(s);
      task.goalConfiguration[v.joint] = std::move(v.values);
    }
  }
  {
    Statement locks(
        c, kLockedJointColumns.selectFrom("locked_joints", "ORDER BY position", {"position"}),
        context);
    Statement states(
        c,
        kLockedJointStateColumns.selectFrom("locked_joint_states",
                                            "WHERE lock_position = :position ORDER BY position"),
        context);
    while (locks.step()) {
      LockedJoint l = kLockedJointColumns.read(locks);
      states.bind(":position", locks.integer("position"));
      while (states.step()) l.states.push_back(kLockedJointStateColumns.read(states));
      states.reset();
      task.lockedJoints.push_back(std::move(l));
    }
  }
  {
    Statement rules(
        c, kStateRuleColumns.selectFrom("state_rules", "ORDER BY position", {"position"}), context);
    Statement patterns(
        c,
        kGraspColumns.selectFrom("state_rule_patterns",
                                 "WHERE rule_position = :position ORDER BY position"),
        context);
    while (rules.step()) {
      StateRule r = kStateRuleColumns.read(rules);
      patterns.bind(":position", rules.integer("position"));
      while (patterns.step()) {
        const HeldHandle p = kGraspColumns.read(patterns);
        r.grippers.push_back(p.gripper);
        r.handles.push_back(p.handle);
      }
      patterns.reset();
      task.stateRules.push_back(std::move(r));
    }
  }
  {
    Statement balance(
        c, kBalanceColumns.selectFrom("balance_constraints", "ORDER BY position", {"position"}),
        context);
    Statement joints(
        c,
        kBalanceJointColumns.selectFrom("balance_com_joints",
                                        "WHERE balance_position = :position ORDER BY position"),
        context);
    while (balance.step()) {
      BalanceConstraint b = kBalanceColumns.read(balance);
      joints.bind(":position", balance.integer("position"));
      while (joints.step()) b.comOf.push_back(kBalanceJointColumns.read(joints));
      joints.reset();
      task.balance.push_back(std::move(b));
    }
  }
  task.jointLimits = readList(c, kJointLimitColumns, "joint_limits", context);
  task.marginOverrides = readList(c, kMarginOverrideColumns, "margin_overrides", context);
  task.disabledPairs = readList(c, kDisabledPairColumns, "disabled_pairs", context);
  task.preplacementDistances = readList(c, kPreplacementColumns, "preplacement_distances", context);
  Statement s(c, kTaskSettingsColumns.selectFrom("task_settings", "WHERE id = 1"), context);
  if (s.step()) kTaskSettingsColumns.read(s, task);
  return task;
}

void ProjectDatabase::Impl::writeCell(const CellDescription& cell) {
  const char* context = "saving the cell";
  const std::set<std::string> checked = checkedSources();
  connection.execute("DELETE FROM parts; DELETE FROM joint_values; DELETE FROM graph_rules;",
                     context);
  {
    Statement s(connection,
                "INSERT OR REPLACE INTO cell (id, " + kCellColumns.names() + ") VALUES (1, " +
                    kCellColumns.parameters() + ")",
                context);
    kCellColumns.bind(s, cell);
    s.run();
  }
  for (std::size_t k = 0; k < cell.parts.size(); ++k) writePart(cell.parts[k], int(k), checked);
  {
    Statement s(connection, kJointValueColumns.insertInto("joint_values", {"role"}), context);
    for (const auto& [role, values] :
         {std::pair{"initial", &cell.initialJointValues}, std::pair{"goal", &cell.goalJointValues}})
      for (const auto& [joint, v] : *values) {
        s.bind(":role", role);
        kJointValueColumns.bind(s, {joint, v});
        s.run();
      }
  }
  {
    Statement s(connection, kGraphRuleColumns.insertInto("graph_rules", {"position"}), context);
    for (std::size_t k = 0; k < cell.graphRules.size(); ++k) {
      s.bind(":position", int(k));
      kGraphRuleColumns.bind(s, cell.graphRules[k]);
      s.run();
    }
  }
  {
    connection.execute("DELETE FROM graph_weights", context);
    Statement s(connection, kGraphWeightColumns.insertInto("graph_weights"), context);
    for (const auto& weight : cell.graphWeights) {
      kGraphWeightColumns.bind(s, weight);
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
      Statement s(c, kCellColumns.selectFrom("cell", "WHERE id = 1"), context);
      if (!s.step()) throw std::invalid_argument("the cell row is missing");
      kCellColumns.read(s, cell);
    }
    std::vector<std::int64_t> partIds;
    {
      Statement s(c, kPartColumns.selectFrom("parts", "ORDER BY position", {"id"}), context);
      while (s.step()) {
        partIds.push_back(s.integer("id"));
        CellPart& p = cell.parts.emplace_back(kPartColumns.read(s));
        p.annotations = PartAnnotations();
      }
    }
    Statement meshes(c,
                     "SELECT pm.uri AS uri, pm.hash AS hash, m.bytes AS bytes FROM part_meshes pm "
                     "LEFT JOIN meshes m ON m.hash = pm.hash WHERE pm.part_id = :part_id",
                     context);
    const char* byPart = "WHERE part_id = :part_id ORDER BY position";
    const char* byGripper = "WHERE gripper_id = :gripper_id ORDER BY position";
    const char* byContact = "WHERE contact_id = :contact_id ORDER BY position";
    Statement grippers(c, kGripperColumns.selectFrom("grippers", byPart, {"id"}), context);
    Statement disabled(c, kDisabledLinkColumns.selectFrom("gripper_disabled_links", byGripper),
                       context);
    Statement fingers(c, kFingerColumns.selectFrom("gripper_fingers", byGripper), context);
    Statement handles(c, kHandleColumns.selectFrom("handles", byPart), context);
    Statement contacts(c, kContactColumns.selectFrom("contacts", byPart, {"id"}), context);
    Statement points(c, kContactPointColumns.selectFrom("contact_points", byContact), context);
    Statement polygons(c, kContactPolygonColumns.selectFrom("contact_polygons", byContact),
                       context);
    for (std::size_t k = 0; k < cell.parts.size(); ++k) {
      CellPart& part = cell.parts[k];
      PartAnnotations& a = *part.annotations;
      meshes.bind(":part_id", partIds[k]);
      while (meshes.step()) {
        if (meshes.isNull("bytes"))
          throw std::invalid_argument("the bytes of mesh '" + meshes.text("uri") + "' of part '" +
                                      part.prefix + "' (" + meshes.text("hash") + ") are missing");
        part.source.meshes[meshes.text("uri")] = meshes.blob("bytes");
      }
      meshes.reset();
      grippers.bind(":part_id", partIds[k]);
      while (grippers.step()) {
        GripperAnnotation& g = a.grippers.emplace_back(kGripperColumns.read(grippers));
        disabled.bind(":gripper_id", grippers.integer("id"));
        while (disabled.step())
          g.disabledCollisionLinks.push_back(kDisabledLinkColumns.read(disabled));
        disabled.reset();
        fingers.bind(":gripper_id", grippers.integer("id"));
        while (fingers.step()) g.fingers.push_back(kFingerColumns.read(fingers));
        fingers.reset();
      }
      grippers.reset();
      handles.bind(":part_id", partIds[k]);
      while (handles.step()) a.handles.push_back(kHandleColumns.read(handles));
      handles.reset();
      contacts.bind(":part_id", partIds[k]);
      while (contacts.step()) {
        ContactAnnotation& contact = a.contacts.emplace_back(kContactColumns.read(contacts));
        points.bind(":contact_id", contacts.integer("id"));
        while (points.step()) contact.points.push_back(kContactPointColumns.read(points));
        points.reset();
        polygons.bind(":contact_id", contacts.integer("id"));
        while (polygons.step()) contact.polygons.push_back(kContactPolygonColumns.read(polygons));
        polygons.reset();
      }
      contacts.reset();
    }
    {
      Statement s(c,
                  kJointValueColumns.selectFrom("joint_values", "ORDER BY role, joint", {"role"}),
                  context);
      while (s.step()) {
        auto& target = s.text("role") == "goal" ? cell.goalJointValues : cell.initialJointValues;
        JointValues v = kJointValueColumns.read(s);
        target[v.joint] = std::move(v.values);
      }
    }
    {
      Statement s(c, kGraphRuleColumns.selectFrom("graph_rules", "ORDER BY position"), context);
      while (s.step()) cell.graphRules.push_back(kGraphRuleColumns.read(s));
    }
    {
      Statement s(c, kGraphWeightColumns.selectFrom("graph_weights", "ORDER BY name"), context);
      while (s.step()) cell.graphWeights.insert(kGraphWeightColumns.read(s));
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

}  // namespace afford::storage
