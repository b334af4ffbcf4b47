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

void computePairDistance(const CollisionModel& cmodel, CollisionData& cdata, int pair,
                         bool nearestPoints, PairDistance& out) {
  checkPair(cmodel, pair, "computePairDistance");
  const CollisionModel::Impl& impl = cmodel.impl();
  CollisionData::Impl& d = cdata.impl();
  const CollisionPair& p = impl.active[pair];
  const Geometry& a = impl.geometries[p.geometry1];
  const Geometry& b = impl.geometries[p.geometry2];
  // FCL 0.7's signed distance (libccd EPA) asserts on degenerate box pairs and on mesh
  // contacts of zero depth: ask for the unsigned distance, and for intersecting pairs take
  // the penetration depth of an FCL contact (0 for meshes, whose depth FCL does not give).
  fcl::DistanceRequestd dreq(nearestPoints, false);
  fcl::DistanceResultd dres;
  double dist = fcl::distance(a.fcl.get(), d.transforms[p.geometry1], b.fcl.get(),
                              d.transforms[p.geometry2], dreq, dres);
  if (dist <= 0.0) {
    fcl::CollisionRequestd creq(1, !a.isMesh && !b.isMesh);
    fcl::CollisionResultd cres;
    dist = 0.0;
    if (fcl::collide(a.fcl.get(), d.transforms[p.geometry1], b.fcl.get(), d.transforms[p.geometry2],
                     creq, cres) &&
        creq.enable_contact && cres.numContacts() > 0) {
      const auto& c = cres.getContact(0);
      dist = -c.penetration_depth;
      dres.nearest_points[0] = dres.nearest_points[1] = c.pos;
    }
  }
  out.geometry1 = p.geometry1;
  out.geometry2 = p.geometry2;
  out.body1 = p.body1;
  out.body2 = p.body2;
  out.type = p.type;
  out.margin = p.margin;
  out.distance = dist;
  out.clearance = dist - p.margin;
  if (nearestPoints) {
    out.point1 = dres.nearest_points[0];
    out.point2 = dres.nearest_points[1];
  } else {
    out.point1.setZero();
    out.point2.setZero();
  }
}

}  // namespace afford
