/// @file collision.hpp
/// Collision checking and distance queries over a composite Model, with FCL (Pan, Chitta and
/// Manocha, "FCL: a general purpose library for collision and proximity queries", ICRA 2012)
/// as the narrow phase.
///
/// Split as Model/Data (Pinocchio) and request/result (Coal):
///  - CollisionModel: immutable after construction, shared by threads as
///    shared_ptr<const CollisionModel>. Holds the FCL geometry of every
///    Model::collisionGeometries entry (meshes as BVHModel<OBBRSS>, primitives as FCL shapes),
///    each geometry's local AABB, the active pairs left after filtering, their security
///    margins, and a static AABB tree over the geometry that never moves (attached to the
///    universe joint).
///  - CollisionData: per-thread scratch (world transforms and AABBs, query stacks). One per
///    thread; never shared.
///  - checkCollision / computeDistance: free functions; the result is cleared by the callee.
///
/// Pair filtering (a pair of geometries is active unless):
///  - both belong to the same body, or to bodies on the same joint (rigidly attached: fixed
///    URDF joints are merged into frames of their moving parent), which includes every pair of
///    environment geometry and every fixed object against the environment;
///  - both are environment geometry;
///  - their bodies are adjacent: one is on joint j and the other on j's parent joint, in the
///    same part (the parent link of j, or a link rigidly attached to it) — like MoveIt, which
///    also propagates adjacency through fixed joints;
///  - the Model's SRDF disabledCollisions name the body pair (CollisionOptions::useSrdf);
///  - CollisionOptions::disabledPairs name the body pair (pairs the task disables, across
///    parts too: a finger against an object's handle, a base against the floor);
///  - CollisionOptions::acm allows the body pair.
///
/// Security margins: an active pair's margin is that of the most specific statement naming
/// it (CollisionOptions::marginOverrides, see MarginOverride), else that of its type
/// (CollisionOptions::margins).
/// FCL types never appear in these headers (pimpl); the core links FCL privately.
#pragma once

#include <cstddef>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "afford/collision/allowed_collision_matrix.hpp"
#include "afford/model/model.hpp"

namespace afford {

/// The kind of a checked pair, from the PartKinds of its two bodies.
enum class PairType { RobotRobot, RobotObject, RobotEnvironment, ObjectObject, ObjectEnvironment };
const char* toString(PairType type);
/// The type `toString` names ("robot-object"); throws std::invalid_argument naming the text and
/// the valid names otherwise.
PairType pairTypeFromString(const std::string& text);
/// Every pair type, in declaration order.
inline constexpr PairType kPairTypes[] = {PairType::RobotRobot, PairType::RobotObject,
                                          PairType::RobotEnvironment, PairType::ObjectObject,
                                          PairType::ObjectEnvironment};

/// Security margins (metres, >= 0): a pair is in collision when its distance is below the
/// margin of its type. RobotRobot covers self-collision and collisions between robots.
struct SecurityMargins {
  double robotRobot = 0.0;
  double robotObject = 0.0;
  double robotEnvironment = 0.0;
  double objectObject = 0.0;
  double objectEnvironment = 0.0;
  double of(PairType type) const;
  /// The margin of `type`, for setting it.
  double& of(PairType type);
  friend bool operator==(const SecurityMargins&, const SecurityMargins&) = default;
};

/// A security margin (metres) for the pairs a statement names: HPP's security margin between
/// two bodies, MoveIt's link padding. `first` and `second` each name a part (its prefix,
/// "box") or a body (a prefixed link name, "box/handle_link"); an empty `second` means every
/// pair involving `first`. A pair takes the margin of the most specific statement that names
/// it: two links > a link and a part > two parts > one link > one part > the pair type
/// (SecurityMargins); among equally specific statements the largest margin.
struct MarginOverride {
  std::string first;
  std::string second;
  double margin = 0.0;
  friend bool operator==(const MarginOverride&, const MarginOverride&) = default;
};

/// How specific an override is for ranking (0: one part ... 4: two links); -1 when it does not
/// name the pair of bodies (b1, b2) of `model`. Names are resolved as MarginOverride says.
int marginSpecificity(const Model& model, const MarginOverride& statement, FrameIndex body1,
                      FrameIndex body2);

/// A collision pair the task disables, by prefixed link names (both bodies of the Model).
struct DisabledPair {
  std::string link1;
  std::string link2;
  friend bool operator==(const DisabledPair&, const DisabledPair&) = default;
};

/// Throws std::invalid_argument when a statement names no part or link of `model` (the
/// message gives the closest name), has a negative or non-finite margin, or names the same
/// bodies as an earlier statement; `what` starts the message ("cell 'x'").
void checkMarginOverrides(const Model& model, const std::vector<MarginOverride>& statements,
                          const std::string& what = "collision margins");
/// Throws std::invalid_argument when a pair names a link the model lacks (closest name given),
/// the same link twice, or a pair given earlier.
void checkDisabledPairs(const Model& model, const std::vector<DisabledPair>& pairs,
                        const std::string& what = "disabled collision pairs");

struct CollisionOptions {
  /// Margins by pair type, for pairs no override names.
  SecurityMargins margins;
  /// Margins of pairs by part or link (see MarginOverride); checked by the constructor.
  std::vector<MarginOverride> marginOverrides;
  /// Skip the body pairs named by Model::disabledCollisions.
  bool useSrdf = true;
  /// Body pairs not to check (PairFilter::Task); checked by the constructor.
  std::vector<DisabledPair> disabledPairs;
  /// Skip adjacent bodies (see the file comment).
  bool skipAdjacent = true;
  /// Body pairs allowed by this matrix are skipped.
  std::optional<AllowedCollisionMatrix> acm;
};

/// Why a geometry pair is not checked (None: it is active).
enum class PairFilter { None, SameBody, SameJoint, Environment, Adjacent, Srdf, Task, Acm };
const char* toString(PairFilter filter);

struct CollisionPair {
  int geometry1 = -1, geometry2 = -1;  ///< indices into Model::collisionGeometries, g1 < g2
  FrameIndex body1 = -1, body2 = -1;
  PairType type = PairType::RobotRobot;
  double margin = 0.0;
};

class CollisionModel {
 public:
  /// Throws std::invalid_argument for a null model, a negative or non-finite margin, an
  /// override or disabled pair checkMarginOverrides / checkDisabledPairs refuse, or a mesh
  /// geometry without triangles (message names the geometry).
  /// Complexity: O(G^2) pair filtering, plus building one BVH per mesh.
  explicit CollisionModel(std::shared_ptr<const Model> model,
                          CollisionOptions options = CollisionOptions());
  ~CollisionModel();
  CollisionModel(const CollisionModel&) = delete;
  CollisionModel& operator=(const CollisionModel&) = delete;

  const Model& model() const { return *model_; }
  const std::shared_ptr<const Model>& sharedModel() const { return model_; }
  const CollisionOptions& options() const { return options_; }
  int numGeometries() const;
  /// Active geometry pairs, sorted by (geometry1, geometry2).
  const std::vector<CollisionPair>& activePairs() const;
  /// Why the pair (g1, g2) is filtered, or None when it is active. Throws std::out_of_range.
  PairFilter filter(int geometry1, int geometry2) const;
  /// The security margin of the pair (g1, g2), active or not: its most specific override,
  /// else its type's margin. Throws std::out_of_range.
  double pairMargin(int geometry1, int geometry2) const;
  /// Adjacent body pairs (b1 < b2) as used by the filter (whether or not skipAdjacent is set).
  const std::vector<std::pair<FrameIndex, FrameIndex>>& adjacentBodies() const;

  struct Impl;  ///< FCL geometry and broad-phase tables (collision.cpp)
  const Impl& impl() const { return *impl_; }

 private:
  std::shared_ptr<const Model> model_;
  CollisionOptions options_;
  std::unique_ptr<const Impl> impl_;
};

/// Per-thread buffers for queries on one CollisionModel.
class CollisionData {
 public:
  explicit CollisionData(const CollisionModel& collisionModel);
  ~CollisionData();
  CollisionData(const CollisionData&) = delete;
  CollisionData& operator=(const CollisionData&) = delete;
  CollisionData(CollisionData&&) noexcept;
  CollisionData& operator=(CollisionData&&) noexcept;

  struct Impl;
  Impl& impl() { return *impl_; }

 private:
  std::unique_ptr<Impl> impl_;
};

struct CollisionRequest {
  /// false: collect every colliding active pair instead of stopping at the first.
  bool stopAtFirstCollision = true;
  /// Ask FCL for a contact point, normal and penetration depth of colliding pairs (slower
  /// for meshes).
  bool enableContact = false;
  /// Call checkConfiguration(model, q) first (throws std::invalid_argument on a bad q).
  bool validateConfiguration = true;
  /// Active pairs not to check (indexed like CollisionModel::activePairs(), nonzero = skip),
  /// e.g. an object resting on its support while placed (see planning/collision_filter.hpp).
  /// Null: check all. Must outlive the call.
  const std::vector<char>* ignoredPairs = nullptr;
};

struct CollisionContact {
  int geometry1 = -1, geometry2 = -1;
  std::string geometryName1, geometryName2;
  FrameIndex body1 = -1, body2 = -1;
  std::string bodyName1, bodyName2;
  PairType type = PairType::RobotRobot;
  double margin = 0.0;
  /// True when the geometries do not intersect but are closer than the margin.
  bool withinMarginOnly = false;
  /// With enableContact and an intersection: a contact point (world), normal (from 1 to 2)
  /// and penetration depth. For margin-only violations: the distance, and closest points'
  /// midpoint.
  std::optional<Vector3> point, normal;
  double penetrationDepth = 0.0;
  double distance = 0.0;
};

struct CollisionResult {
  bool collision = false;
  /// The first colliding pair found, or (collecting all) every colliding active pair sorted by
  /// (geometry1, geometry2).
  std::vector<CollisionContact> contacts;
  /// Statistics of the call: pairs whose AABBs were compared, and FCL narrow-phase calls.
  std::size_t aabbTests = 0, narrowphaseTests = 0;
  void clear();
};

/// Runs forward kinematics (data.oMi), then checks the active pairs: world AABBs inflated by
/// the pair's margin, then FCL collide (and FCL distance for pairs with a margin whose
/// geometries do not intersect). Returns result.collision.
/// Preconditions: cdata and data were made for these models. Thread safety: concurrent calls
/// are safe with distinct (cdata, data).
bool checkCollision(const CollisionModel& cmodel, CollisionData& cdata, const Model& model,
                    Data& data, const Vector& q, const CollisionRequest& request,
                    CollisionResult& result);

struct DistanceRequest {
  /// One entry per body pair (the minimum over its active geometry pairs) instead of one per
  /// active geometry pair.
  bool perBodyPair = false;
  /// Compute closest points (world frame).
  bool nearestPoints = true;
  bool validateConfiguration = true;
};

struct PairDistance {
  int geometry1 = -1, geometry2 = -1;  ///< per body pair: the closest geometry pair
  FrameIndex body1 = -1, body2 = -1;
  PairType type = PairType::RobotRobot;
  double margin = 0.0;
  /// Euclidean distance between the geometries; <= 0 when they intersect: minus FCL's
  /// penetration depth for two primitives, 0 when a mesh is involved (closest points are then
  /// both the contact point).
  double distance = 0.0;
  /// distance - margin: the clearance left before the pair counts as colliding; a lower
  /// bound on how far any point of either geometry must move to make the pair collide.
  double clearance = 0.0;
  Vector3 point1 = Vector3::Zero(), point2 = Vector3::Zero();  ///< world, when requested
};

struct DistanceResult {
  std::vector<PairDistance> pairs;  ///< in activePairs() order (per body pair: first occurrence)
  /// Index in `pairs` of the smallest clearance, -1 when there is no active pair.
  int closest = -1;
  double minClearance = std::numeric_limits<double>::infinity();
  void clear();
};

/// Runs forward kinematics and computes the distance of every active pair.
/// Thread safety: as checkCollision.
void computeDistance(const CollisionModel& cmodel, CollisionData& cdata, const Model& model,
                     Data& data, const Vector& q, const DistanceRequest& request,
                     DistanceResult& result);

}  // namespace afford
