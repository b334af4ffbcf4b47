#include "afford/collision/allowed_collision_matrix.hpp"

#include <algorithm>
#include <stdexcept>

namespace afford {

const char* toString(AcmVerdict verdict) {
  switch (verdict) {
    case AcmVerdict::Default:
      return "default";
    case AcmVerdict::Adjacent:
      return "adjacent";
    case AcmVerdict::AlwaysColliding:
      return "always colliding";
    case AcmVerdict::NeverColliding:
      return "never colliding";
    case AcmVerdict::User:
      return "user";
  }
  return "?";
}

std::pair<std::string, std::string> AllowedCollisionMatrix::key(const std::string& a,
                                                                const std::string& b) {
  return a < b ? std::make_pair(a, b) : std::make_pair(b, a);
}

void AllowedCollisionMatrix::set(const std::string& body1, const std::string& body2,
                                 AcmVerdict verdict, std::string explanation, int collisions,
                                 int samples) {
  if (body1 == body2)
    throw std::invalid_argument("AllowedCollisionMatrix::set: a pair needs two bodies, got '" +
                                body1 + "' twice");
  const auto k = key(body1, body2);
  AcmEntry e;
  e.body1 = k.first;
  e.body2 = k.second;
  e.verdict = verdict;
  e.explanation = std::move(explanation);
  e.collisions = collisions;
  e.samples = samples;
  entries_[k] = std::move(e);
}

std::optional<AcmEntry> AllowedCollisionMatrix::find(const std::string& body1,
                                                     const std::string& body2) const {
  const auto it = entries_.find(key(body1, body2));
  if (it == entries_.end()) return std::nullopt;
  return it->second;
}

AcmVerdict AllowedCollisionMatrix::verdict(const std::string& body1,
                                           const std::string& body2) const {
  const auto it = entries_.find(key(body1, body2));
  return it == entries_.end() ? AcmVerdict::Default : it->second.verdict;
}

std::vector<AcmEntry> AllowedCollisionMatrix::entries() const {
  std::vector<AcmEntry> out;
  out.reserve(entries_.size());
  for (const auto& [k, e] : entries_) out.push_back(e);
  return out;
}

std::size_t AllowedCollisionMatrix::count(AcmVerdict verdict) const {
  return static_cast<std::size_t>(
      std::count_if(entries_.begin(), entries_.end(),
                    [&](const auto& kv) { return kv.second.verdict == verdict; }));
}

bool AllowedCollisionMatrix::operator==(const AllowedCollisionMatrix& other) const {
  if (entries_.size() != other.entries_.size()) return false;
  auto a = entries_.begin();
  auto b = other.entries_.begin();
  for (; a != entries_.end(); ++a, ++b) {
    const AcmEntry& x = a->second;
    const AcmEntry& y = b->second;
    if (a->first != b->first || x.verdict != y.verdict || x.collisions != y.collisions ||
        x.samples != y.samples || x.explanation != y.explanation)
      return false;
  }
  return true;
}

}  // namespace afford
