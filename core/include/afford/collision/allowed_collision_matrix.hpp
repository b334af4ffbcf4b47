/// @file allowed_collision_matrix.hpp
/// A body-level allowed-collision matrix (ACM) and its computation by sampling, as in the
/// MoveIt Setup Assistant (moveit_setup_assistant, compute_default_collisions.cpp): pairs of
/// bodies that are adjacent in the kinematic tree, disabled by the user (SRDF), colliding in
/// the default configuration and in almost every sample, or never colliding in N samples need
/// not be checked.
///
/// Bodies are named (not indexed) so that a matrix survives rebuilding the Model and can be
/// stored in a project. Thread safety: a const matrix may be read from many threads.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "afford/model/model.hpp"

namespace afford {

class CollisionModel;

/// Why a pair of bodies is (or is not) checked. Every verdict except Default disables the
/// pair when the matrix is passed in CollisionOptions::acm.
enum class AcmVerdict {
  Default,          ///< checked
  Adjacent,         ///< parent/child bodies in the kinematic tree
  AlwaysColliding,  ///< colliding in the start configuration and in >= threshold of samples
  NeverColliding,   ///< never colliding in any of the samples
  User,             ///< disabled by the SRDF or by the user
};
const char* toString(AcmVerdict verdict);

struct AcmEntry {
  std::string body1, body2;  ///< body1 < body2 (lexicographic)
  AcmVerdict verdict = AcmVerdict::Default;
  int collisions = 0;  ///< samples in which the pair collided (sampled verdicts)
  int samples = 0;     ///< samples checked for this pair (0 when not sampled)
  std::string explanation;
};

class AllowedCollisionMatrix {
 public:
  /// Sets (or replaces) the entry of a body pair; the order of the names does not matter.
  /// Throws std::invalid_argument when body1 == body2.
  void set(const std::string& body1, const std::string& body2, AcmVerdict verdict,
           std::string explanation = std::string(), int collisions = 0, int samples = 0);
  /// The entry of a pair, or nullopt when the pair is not in the matrix (i.e. Default).
  std::optional<AcmEntry> find(const std::string& body1, const std::string& body2) const;
  /// Default when absent.
  AcmVerdict verdict(const std::string& body1, const std::string& body2) const;
  /// True when the pair need not be checked (any verdict but Default).
  bool isAllowed(const std::string& body1, const std::string& body2) const {
    return verdict(body1, body2) != AcmVerdict::Default;
  }
  /// All entries sorted by (body1, body2).
  std::vector<AcmEntry> entries() const;
  std::size_t size() const { return entries_.size(); }
  /// Number of entries with the given verdict.
  std::size_t count(AcmVerdict verdict) const;
  bool operator==(const AllowedCollisionMatrix& other) const;

 private:
  static std::pair<std::string, std::string> key(const std::string& a, const std::string& b);
  std::map<std::pair<std::string, std::string>, AcmEntry> entries_;
};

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
