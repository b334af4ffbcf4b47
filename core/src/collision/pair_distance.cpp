#include "afford/collision/pair_distance.hpp"

#include <stdexcept>
#include <string>

#include "afford/model/configuration.hpp"
#include "afford/model/kinematics.hpp"
#include "collision_impl.hpp"

namespace afford {

using namespace collision_detail;

namespace {

void checkPair(const CollisionModel& cmodel, int pair, const char* what) {
  const int n = static_cast<int>(cmodel.activePairs().size());
  if (pair < 0 || pair >= n)
    throw std::out_of_range(std::string(what) + ": active pair " + std::to_string(pair) +
                            " is out of range (" + std::to_string(n) + " active pairs)");
}

}  // namespace

void placeCollisionGeometries(const CollisionModel& cmodel, CollisionData& cdata,
                              const Model& model, Data& data, const Vector& q, bool validate) {
  if (&cmodel.model() != &model)
    throw std::invalid_argument(
        "placeCollisionGeometries: the Model is not the one the CollisionModel was built on");
  if (cdata.impl().owner != &cmodel.impl())
    throw std::invalid_argument(
        "placeCollisionGeometries: the CollisionData was made for another CollisionModel");
  if (data.oMi.size() != model.joints.size())
    throw std::invalid_argument("placeCollisionGeometries: the Data was made for another Model");
  if (validate) checkConfiguration(model, q);
  forwardKinematics(model, data, q);
  placeGeometries(cmodel.impl(), cdata.impl(), data);
}

double aabbDistance(const CollisionModel& cmodel, CollisionData& cdata, int pair) {
  checkPair(cmodel, pair, "aabbDistance");
  const CollisionPair& p = cmodel.impl().active[pair];
  const Aabb& a = cdata.impl().boxes[p.geometry1];
  const Aabb& b = cdata.impl().boxes[p.geometry2];
  const Vector3 gap = (a.lo - b.hi).cwiseMax(b.lo - a.hi).cwiseMax(0.0);
  return gap.norm();
}

double hullClearance(const CollisionModel& cmodel, CollisionData& cdata, int pair) {
  checkPair(cmodel, pair, "hullClearance");
  return pairHullClearance(cmodel.impl(), cdata.impl(), pair);
}

void computePairDistance(const CollisionModel& cmodel, CollisionData& cdata, int pair,
                         bool nearestPoints, PairDistance& out) {
  checkPair(cmodel, pair, "computePairDistance");
  pairDistance(cmodel.impl(), cdata.impl(), pair, nearestPoints, out);
}

}  // namespace afford
