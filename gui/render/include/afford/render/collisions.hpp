/// @file collisions.hpp
/// The colliding body pairs of a configuration, for the viewport's "colliding pairs in red"
/// overlay: core's collision check (checkCollision, every active pair, margins included) folded
/// from geometry pairs to body pairs. After each configuration change the studio calls
///
///     CollidingPairsOptions touching;
///     touching.touchTolerance = 1e-6;  // objects resting on a support are not in red
///     scene.setHighlightedBodies(
///         collidingBodies(collidingPairs(cmodel, cdata, data, q, touching)));
///
/// Thread safety: as checkCollision: concurrent calls are safe with distinct (cdata, data).
#pragma once

#include <string>
#include <vector>

#include "afford/collision/collision.hpp"
#include "afford/planning/collision_filter.hpp"
#include "afford/planning/planner.hpp"

namespace afford::render {

/// Two bodies with at least one colliding active geometry pair.
struct CollidingPair {
  FrameIndex body1 = -1, body2 = -1;  ///< body1 < body2
  std::string name1, name2;           ///< the body frames' names, e.g. "arm/wrist_3_link"
  PairType type = PairType::RobotRobot;
  /// True when none of the pair's geometries intersect: they are only closer than the margin.
  bool withinMarginOnly = false;
};

struct CollidingPairsOptions {
  /// Active pairs not to check, as CollisionRequest::ignoredPairs (indexed like
  /// CollisionModel::activePairs(), nonzero = skip). Null: check all. Must outlive the call.
  const std::vector<char>* ignoredPairs = nullptr;
  /// Intersecting geometry pairs whose penetration depth is at most this (metres, >= 0) are
  /// touching, not colliding, and left out: e.g. 1e-6 for an object standing on its support,
  /// which FCL reports as intersecting (depth 0). 0 (the default) keeps every pair
  /// checkCollision reports. The depth is that of the first contact FCL reports for the pair:
  /// exact for two primitives, one triangle pair's for meshes (a mesh pair touching at one
  /// place and penetrating at another may then be taken for touching). Margin-only violations
  /// are always kept.
  double touchTolerance = 0.0;
};

/// Every colliding body pair at configuration q (CollisionModel's pair filtering and margins),
/// sorted by (body1, body2), one entry per body pair. Runs forward kinematics into `data`.
/// Throws std::invalid_argument for a bad q (size, NaN) or a negative or NaN touchTolerance.
/// Preconditions: cdata and data were made for cmodel and its Model.
std::vector<CollidingPair> collidingPairs(const CollisionModel& cmodel, CollisionData& cdata,
                                          Data& data, const Vector& q,
                                          const CollidingPairsOptions& options = {});

/// The bodies of the pairs, sorted, each once.
std::vector<FrameIndex> collidingBodies(const std::vector<CollidingPair>& pairs);

/// The colliding bodies while a run replays: the pairs the transition being followed allows
/// are left out as the planner left them out (CollisionFilters: a held object against its
/// gripper and the fingers touching it, objects resting where they are, an object leaving or
/// reaching its support), so the box a gripper carries is not red. Built on a Problem of the
/// cell (its graph, collision model and Model); the configurations and bodies are those of
/// another build of the same cell (the studio's document), matched by body name.
///
/// Thread safety: not thread-safe (scratch inside); one per viewer.
class ReplayCollisions {
 public:
  /// Throws std::invalid_argument for a null problem or one without a graph or collision model.
  explicit ReplayCollisions(std::shared_ptr<const Problem> problem);
  ~ReplayCollisions();

  /// The bodies of `model` (the scene's; nq as the problem's) colliding at q along the
  /// transition named `transition`; an empty or unknown name checks every active pair, as
  /// collidingPairs does. `touchTolerance` as CollidingPairsOptions. Sorted, each once.
  /// Throws std::invalid_argument for a q the problem's model does not take.
  std::vector<FrameIndex> collidingBodies(const Model& model, const Vector& q,
                                          const std::string& transition,
                                          double touchTolerance = 1e-6);
  const Problem& problem() const { return *problem_; }

 private:
  std::shared_ptr<const Problem> problem_;
  CollisionFilters filters_;
  CollisionData cdata_;
  Data data_;
};

}  // namespace afford::render
