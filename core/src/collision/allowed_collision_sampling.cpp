#include "afford/collision/allowed_collision_sampling.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <sstream>
#include <stdexcept>

#include "afford/model/configuration.hpp"
#include "afford/model/kinematics.hpp"
#include "collision_impl.hpp"

namespace afford {

using namespace collision_detail;

namespace {

struct BodyPair {
  FrameIndex body1, body2;
  std::vector<std::pair<int, int>> geometries;
  std::vector<double> margins;
  bool atStart = false;
  int collisions = 0;
  int checked = 0;  ///< samples checked before the verdict was certain
  bool decided = false;
};

}  // namespace

AllowedCollisionMatrix computeAllowedCollisionMatrix(const Model& model,
                                                     const CollisionModel& cmodel,
                                                     const AcmOptions& options) {
  if (&cmodel.model() != &model)
    throw std::invalid_argument(
        "computeAllowedCollisionMatrix: the Model is not the one the CollisionModel was built on");
  if (options.samples < 1)
    throw std::invalid_argument("computeAllowedCollisionMatrix: samples must be >= 1, got " +
                                std::to_string(options.samples));
  if (!(options.neighbourhood > 0.0 && options.neighbourhood <= 1.0))
    throw std::invalid_argument(
        "computeAllowedCollisionMatrix: neighbourhood must be in (0, 1], got " +
        std::to_string(options.neighbourhood));
  if (!(options.alwaysThreshold > 0.0 && options.alwaysThreshold <= 1.0))
    throw std::invalid_argument(
        "computeAllowedCollisionMatrix: alwaysThreshold must be in (0, 1], got " +
        std::to_string(options.alwaysThreshold));
  const Vector start = options.start ? *options.start : model.neutralConfiguration();
  checkConfiguration(model, start);

  const CollisionModel::Impl& impl = cmodel.impl();
  const CollisionOptions& copt = cmodel.options();
  CollisionOptions unfiltered = copt;
  unfiltered.acm.reset();
  unfiltered.useSrdf = false;
  unfiltered.skipAdjacent = true;

  AllowedCollisionMatrix acm;
  const auto name = [&](FrameIndex f) -> const std::string& { return model.frames[f].name; };
  // Pairs the user already disabled stay User.
  if (copt.acm)
    for (const AcmEntry& e : copt.acm->entries())
      if (e.verdict == AcmVerdict::User) acm.set(e.body1, e.body2, AcmVerdict::User, e.explanation);

  std::map<std::pair<FrameIndex, FrameIndex>, BodyPair> pairs;
  std::map<std::pair<FrameIndex, FrameIndex>, std::string> srdfReason;
  for (const DisabledCollision& d : model.disabledCollisions) {
    const auto a = model.findFrame(d.link1), b = model.findFrame(d.link2);
    if (a && b && *a != *b) srdfReason[{std::min(*a, *b), std::max(*a, *b)}] = d.reason;
  }
  const int n = static_cast<int>(impl.geometries.size());
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) {
      const PairFilter f = impl.classify(model, unfiltered, i, j);
      const FrameIndex bi = impl.geometries[i].body, bj = impl.geometries[j].body;
      const std::pair<FrameIndex, FrameIndex> key(std::min(bi, bj), std::max(bi, bj));
      if (f == PairFilter::Adjacent) {
        acm.set(name(key.first), name(key.second), AcmVerdict::Adjacent,
                "parent and child bodies in the kinematic tree");
        continue;
      }
      if (f != PairFilter::None) continue;
      if (options.scope == AcmScope::SameRobot) {
        const int pa = model.frames[bi].part, pb = model.frames[bj].part;
        if (pa != pb || pa < 0 || model.parts[pa].kind != PartKind::Robot) continue;
      }
      if (const auto s = srdfReason.find(key); s != srdfReason.end()) {
        acm.set(name(key.first), name(key.second), AcmVerdict::User,
                "disabled by the SRDF" + (s->second.empty() ? "" : " (reason: " + s->second + ")"));
        continue;
      }
      if (acm.verdict(name(key.first), name(key.second)) == AcmVerdict::User) continue;
      BodyPair& bp = pairs[key];
      bp.body1 = key.first;
      bp.body2 = key.second;
      bp.geometries.emplace_back(i, j);
      bp.margins.push_back(impl.pairMargin(model, copt, i, j));
    }

  Data data(model);
  CollisionData cdata(cmodel);
  CollisionData::Impl& d = cdata.impl();
  const auto collides = [&](const BodyPair& bp) {
    for (std::size_t k = 0; k < bp.geometries.size(); ++k) {
      const auto [g1, g2] = bp.geometries[k];
      if (!overlap(d.boxes[g1], d.boxes[g2], bp.margins[k])) continue;
      if (narrowphase(impl, d, g1, g2, bp.margins[k], false, nullptr)) return true;
    }
    return false;
  };

  std::vector<BodyPair*> open;
  forwardKinematics(model, data, start);
  placeGeometries(impl, d, data);
  for (auto& [key, bp] : pairs) {
    bp.atStart = collides(bp);
    open.push_back(&bp);
  }
  // A pair is decided (Default) once it has collided and, if it collided at start, missed
  // more samples than AlwaysColliding tolerates.
  const int N = options.samples;
  const int alwaysNeeded = static_cast<int>(std::ceil(options.alwaysThreshold * N - 1e-9));
  const int missesAllowed = N - alwaysNeeded;
  std::mt19937_64 rng(options.seed);
  for (int s = 0; s < N && !open.empty(); ++s) {
    Vector q = randomConfiguration(model, rng);
    if (options.neighbourhood < 1.0) q = interpolate(model, start, q, options.neighbourhood);
    forwardKinematics(model, data, q);
    placeGeometries(impl, d, data);
    std::size_t kept = 0;
    for (BodyPair* bp : open) {
      ++bp->checked;
      if (collides(*bp)) ++bp->collisions;
      const int misses = bp->checked - bp->collisions;
      bp->decided = bp->collisions > 0 && (!bp->atStart || misses > missesAllowed);
      if (!bp->decided) open[kept++] = bp;
    }
    open.resize(kept);
  }

  for (auto& [key, bp] : pairs) {
    std::ostringstream why;
    why << "collided in " << bp.collisions << " of " << bp.checked << " samples";
    if (bp.checked < N) why << " (sampling stopped once the verdict was certain)";
    why << (bp.atStart ? "; colliding" : "; free") << " in the start configuration";
    AcmVerdict v = AcmVerdict::Default;
    if (bp.atStart && bp.collisions >= alwaysNeeded)
      v = AcmVerdict::AlwaysColliding;
    else if (!bp.atStart && bp.collisions == 0 && bp.checked == N)
      v = AcmVerdict::NeverColliding;
    acm.set(name(key.first), name(key.second), v, why.str(), bp.collisions, bp.checked);
  }
  return acm;
}

}  // namespace afford
