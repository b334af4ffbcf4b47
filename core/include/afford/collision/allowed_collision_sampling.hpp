/// @file allowed_collision_sampling.hpp
/// The allowed-collision matrix of a model computed by sampling, as in the MoveIt Setup
/// Assistant (moveit_setup_assistant, compute_default_collisions.cpp): pairs of bodies that are
/// adjacent in the kinematic tree, disabled by the user (SRDF), colliding in the default
/// configuration and in almost every sample, or never colliding in N samples need not be
/// checked.
///
/// Thread safety: reentrant; the models are only read.
#pragma once

#include <cstdint>
#include <optional>

#include "afford/collision/allowed_collision_matrix.hpp"
#include "afford/collision/collision.hpp"
#include "afford/model/model.hpp"

namespace afford {

/// Which body pairs are sampled.
enum class AcmScope {
  /// Pairs of bodies of one robot (self-collision), as the MoveIt Setup Assistant does. Pairs
  /// across parts stay checked: objects move anywhere and an environment can be edited, and a
  /// sampled "never colliding" verdict there is wrong often enough to matter (a UR5 forearm
  /// under a table leg: 8 in 20,000 samples).
  SameRobot,
  /// Every pair of bodies that can move relative to each other.
  AllParts,
};

struct AcmOptions {
  AcmScope scope = AcmScope::SameRobot;
  /// Random configurations sampled (MoveIt's default: 10000).
  int samples = 10000;
  std::uint64_t seed = 0;
  /// The "default" configuration for AlwaysColliding; the neutral configuration when absent.
  std::optional<Vector> start;
  /// Samples are interpolate(start, randomConfiguration, neighbourhood): 1 samples the whole
  /// configuration space, smaller values stay around `start`. In (0, 1].
  double neighbourhood = 1.0;
  /// A pair colliding at `start` is AlwaysColliding when it collides in at least this fraction
  /// of the samples (MoveIt uses 0.95). In (0, 1].
  double alwaysThreshold = 0.95;
};

/// Computes body-pair verdicts for every pair of bodies that carry collision geometry and can
/// move relative to each other (never for environment-environment pairs), using the
/// geometry and security margins of `collisionModel` but ignoring its ACM and its SRDF
/// filtering (SRDF pairs are reported as User). Sample k is the k-th draw of
/// randomConfiguration(model, rng) from std::mt19937_64 rng(seed), interpolated from `start`
/// when neighbourhood < 1, so the same options give the same matrix.
/// Complexity: O(samples x candidate geometry pairs), with an AABB test before each FCL call.
/// Throws std::invalid_argument for bad options (samples < 1, fractions out of range, a start
/// of the wrong size) or when randomConfiguration cannot sample (infinite bounds).
AllowedCollisionMatrix computeAllowedCollisionMatrix(const Model& model,
                                                     const CollisionModel& collisionModel,
                                                     const AcmOptions& options = AcmOptions());

}  // namespace afford
