/// @file allowed_collision_matrix.hpp
/// A body-level allowed-collision matrix (ACM): body pairs that need not be checked, each with
/// its verdict and why, as CollisionOptions::acm takes it (collision.hpp). Its computation by
/// sampling is in allowed_collision_sampling.hpp.
///
/// Bodies are named (not indexed) so that a matrix survives rebuilding the Model and can be
/// stored in a project. Thread safety: a const matrix may be read from many threads.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace afford {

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

}  // namespace afford
