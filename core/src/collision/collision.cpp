#include "afford/collision/collision.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <set>
#include <sstream>
#include <stdexcept>
#include <tuple>
#include <utility>

#include "../planning/short_number.hpp"
#include "afford/io/yaml_reader.hpp"  // closestName
#include "afford/model/configuration.hpp"
#include "afford/model/kinematics.hpp"
#include "collision_impl.hpp"

namespace afford {

using namespace collision_detail;

const char* toString(PairType type) {
  switch (type) {
    case PairType::RobotRobot:
      return "robot-robot";
    case PairType::RobotObject:
      return "robot-object";
    case PairType::RobotEnvironment:
      return "robot-environment";
    case PairType::ObjectObject:
      return "object-object";
    case PairType::ObjectEnvironment:
      return "object-environment";
  }
  return "?";
}

const char* toString(PairFilter filter) {
  switch (filter) {
    case PairFilter::None:
      return "active";
    case PairFilter::SameBody:
      return "same body";
    case PairFilter::SameJoint:
      return "rigidly attached (same joint)";
    case PairFilter::Environment:
      return "environment-environment";
    case PairFilter::Adjacent:
      return "adjacent bodies";
    case PairFilter::Srdf:
      return "disabled by SRDF";
    case PairFilter::Task:
      return "disabled by the task";
    case PairFilter::Acm:
      return "allowed by the ACM";
  }
  return "?";
}

PairType pairTypeFromString(const std::string& text) {
  std::vector<std::string> names;
  for (PairType t : kPairTypes) {
    if (text == toString(t)) return t;
    names.push_back(toString(t));
  }
  const std::string closest = closestName(text, names);
  throw std::invalid_argument("unknown pair type '" + text + "'" +
                              (closest.empty() ? "" : " (did you mean '" + closest + "'?)") +
                              "; pair types: " + joined(names));
}

double& SecurityMargins::of(PairType type) {
  switch (type) {
    case PairType::RobotRobot:
      return robotRobot;
    case PairType::RobotObject:
      return robotObject;
    case PairType::RobotEnvironment:
      return robotEnvironment;
    case PairType::ObjectObject:
      return objectObject;
    case PairType::ObjectEnvironment:
      break;
  }
  return objectEnvironment;
}

double SecurityMargins::of(PairType type) const {
  // Reads only: one switch names the field for both overloads.
  return const_cast<SecurityMargins*>(this)->of(type);
}

namespace {

fcl::Transform3d toFcl(const SE3& M) {
  fcl::Transform3d T = fcl::Transform3d::Identity();
  T.linear() = M.R;
  T.translation() = M.t;
  return T;
}

Aabb worldBox(const Geometry& g, const SE3& oMg) {
  const Vector3 c = oMg.act(g.localCenter);
  const Vector3 h = oMg.R.cwiseAbs() * g.localHalf;
  return {c - h, c + h};
}

void makeGeometry(const GeometryObject& o, Geometry& g) {
  struct Visitor {
    Geometry& g;
    const GeometryObject& o;
    void operator()(const Box& b) {
      g.fcl = std::make_shared<fcl::Boxd>(b.size.x(), b.size.y(), b.size.z());
      g.localHalf = 0.5 * b.size.cwiseAbs();
      g.convex.kind = ConvexShape::Kind::Box;
      g.convex.half = g.localHalf;
    }
    void operator()(const Cylinder& c) {
      g.fcl = std::make_shared<fcl::Cylinderd>(c.radius, c.length);
      g.localHalf = Vector3(c.radius, c.radius, 0.5 * c.length);
      g.convex.kind = ConvexShape::Kind::Cylinder;
      g.convex.radius = c.radius;
      g.convex.halfLength = 0.5 * c.length;
    }
    void operator()(const Sphere& s) {
      g.fcl = std::make_shared<fcl::Sphered>(s.radius);
      g.localHalf = Vector3::Constant(s.radius);
      g.convex.kind = ConvexShape::Kind::Sphere;
      g.convex.radius = s.radius;
    }
    void operator()(const MeshShape& m) {
      if (!m.mesh || m.mesh->triangles.empty() || m.mesh->vertices.empty())
        throw std::invalid_argument("collision geometry '" + o.name + "': mesh '" + m.uri +
                                    "' has no triangles");
      const Mesh& mesh = *m.mesh;
      const int nv = static_cast<int>(mesh.vertices.size());
      std::vector<fcl::Vector3d> vertices(mesh.vertices.begin(), mesh.vertices.end());
      std::vector<fcl::Triangle> triangles;
      triangles.reserve(mesh.triangles.size());
      for (const auto& t : mesh.triangles) {
        if (t.minCoeff() < 0 || t.maxCoeff() >= nv)
          throw std::invalid_argument("collision geometry '" + o.name + "': mesh '" + m.uri +
                                      "' has a triangle with a vertex index out of range");
        triangles.emplace_back(t[0], t[1], t[2]);
      }
      auto bvh = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
      bvh->beginModel(static_cast<int>(triangles.size()), nv);
      bvh->addSubModel(vertices, triangles);
      bvh->endModel();
      g.fcl = bvh;
      g.isMesh = true;
      g.hull = std::make_shared<const HullPoints>(convexHull(mesh.vertices));
      g.convex.kind = ConvexShape::Kind::Points;
      g.convex.points = g.hull.get();
      Vector3 lo = mesh.vertices[0], hi = mesh.vertices[0];
      for (const Vector3& v : mesh.vertices) {
        lo = lo.cwiseMin(v);
        hi = hi.cwiseMax(v);
      }
      g.localCenter = 0.5 * (lo + hi);
      g.localHalf = 0.5 * (hi - lo);
    }
  };
  std::visit(Visitor{g, o}, o.shape);
  g.fcl->computeLocalAABB();
}

// Builds the tree over nodes [begin, end) of `ids` (static geometry indices); returns the node.
int buildTree(StaticTree& tree, const std::vector<Aabb>& boxes, std::vector<int>& ids,
              std::size_t begin, std::size_t end, const std::vector<int>& geometryOfSlot) {
  const int index = static_cast<int>(tree.nodes.size());
  tree.nodes.emplace_back();
  Aabb box = boxes[ids[begin]];
  for (std::size_t k = begin + 1; k < end; ++k) {
    box.lo = box.lo.cwiseMin(boxes[ids[k]].lo);
    box.hi = box.hi.cwiseMax(boxes[ids[k]].hi);
  }
  tree.nodes[index].box = box;
  if (end - begin == 1) {
    tree.nodes[index].geometry = geometryOfSlot[ids[begin]];
    return index;
  }
  int axis = 0;
  (box.hi - box.lo).maxCoeff(&axis);
  const std::size_t mid = (begin + end) / 2;
  std::nth_element(ids.begin() + begin, ids.begin() + mid, ids.begin() + end, [&](int a, int b) {
    return boxes[a].lo[axis] + boxes[a].hi[axis] < boxes[b].lo[axis] + boxes[b].hi[axis];
  });
  const int left = buildTree(tree, boxes, ids, begin, mid, geometryOfSlot);
  const int right = buildTree(tree, boxes, ids, mid, end, geometryOfSlot);
  tree.nodes[index].left = left;
  tree.nodes[index].right = right;
  return index;
}

std::pair<FrameIndex, FrameIndex> ordered(FrameIndex a, FrameIndex b) {
  return a < b ? std::make_pair(a, b) : std::make_pair(b, a);
}

/// A name of a margin statement resolved: a body frame, or a part.
struct BodyOrPart {
  FrameIndex body = -1;
  int part = -1;
};

std::vector<std::string> bodyNames(const Model& model) {
  std::vector<std::string> out;
  for (const Frame& f : model.frames)
    if (f.type == FrameType::Body && f.part >= 0) out.push_back(f.name);
  return out;
}

/// Resolves `name` as a part prefix, else a body (link) name; nullopt when it is neither.
std::optional<BodyOrPart> resolveName(const Model& model, const std::string& name) {
  for (int p = 0; p < static_cast<int>(model.parts.size()); ++p)
    if (model.parts[p].prefix == name) return BodyOrPart{-1, p};
  if (const auto f = model.findFrame(name);
      f && model.frames[*f].type == FrameType::Body && model.frames[*f].part >= 0)
    return BodyOrPart{*f, -1};
  return std::nullopt;
}

bool names(const Model& model, const BodyOrPart& n, FrameIndex body) {
  return n.body >= 0 ? n.body == body : model.frames[body].part == n.part;
}

std::string unknownName(const Model& model, const std::string& name, bool partsToo) {
  std::vector<std::string> valid = bodyNames(model);
  std::vector<std::string> parts;
  for (const Part& p : model.parts) parts.push_back(p.prefix);
  if (partsToo) valid.insert(valid.end(), parts.begin(), parts.end());
  std::string closest = closestName(name, valid, 4);
  std::string out =
      "'" + name + "' is not " + (partsToo ? "a part or a link of the cell" : "a link of the cell");
  if (!closest.empty()) out += " (did you mean '" + closest + "'?)";
  out += partsToo ? "; parts: " + joined(parts) + "; links are named part/link"
                  : "; links are named part/link, the parts are " + joined(parts);
  return out;
}

}  // namespace

PairType CollisionModel::Impl::pairType(int g1, int g2) const {
  PartKind a = geometries[g1].kind, b = geometries[g2].kind;
  if (static_cast<int>(a) > static_cast<int>(b)) std::swap(a, b);
  if (a == PartKind::Robot) {
    if (b == PartKind::Robot) return PairType::RobotRobot;
    if (b == PartKind::Object) return PairType::RobotObject;
    return PairType::RobotEnvironment;
  }
  if (b == PartKind::Object) return PairType::ObjectObject;
  return PairType::ObjectEnvironment;
}

double CollisionModel::Impl::pairMargin(const Model& model, const CollisionOptions& options, int g1,
                                        int g2) const {
  const FrameIndex b1 = geometries[g1].body, b2 = geometries[g2].body;
  int best = -1;
  double margin = options.margins.of(pairType(g1, g2));
  for (const MarginOverride& s : options.marginOverrides) {
    const int rank = marginSpecificity(model, s, b1, b2);
    if (rank > best)
      best = rank, margin = s.margin;
    else if (rank == best && rank >= 0)
      margin = std::max(margin, s.margin);
  }
  return margin;
}

PairFilter CollisionModel::Impl::classify(const Model& model, const CollisionOptions& options,
                                          int g1, int g2) const {
  const Geometry& a = geometries[g1];
  const Geometry& b = geometries[g2];
  if (a.body == b.body) return PairFilter::SameBody;
  if (a.kind == PartKind::Environment && b.kind == PartKind::Environment)
    return PairFilter::Environment;
  if (a.joint == b.joint) return PairFilter::SameJoint;
  const auto key = ordered(a.body, b.body);
  if (options.skipAdjacent && std::binary_search(adjacent.begin(), adjacent.end(), key))
    return PairFilter::Adjacent;
  if (options.useSrdf && std::binary_search(srdf.begin(), srdf.end(), key)) return PairFilter::Srdf;
  if (std::binary_search(disabled.begin(), disabled.end(), key)) return PairFilter::Task;
  if (options.acm && options.acm->isAllowed(model.frames[a.body].name, model.frames[b.body].name))
    return PairFilter::Acm;
  return PairFilter::None;
}

int marginSpecificity(const Model& model, const MarginOverride& statement, FrameIndex body1,
                      FrameIndex body2) {
  const auto a = resolveName(model, statement.first);
  if (!a) return -1;
  if (statement.second.empty()) {
    if (!names(model, *a, body1) && !names(model, *a, body2)) return -1;
    return a->body >= 0 ? 1 : 0;
  }
  const auto b = resolveName(model, statement.second);
  if (!b) return -1;
  const bool direct = names(model, *a, body1) && names(model, *b, body2);
  const bool swapped = names(model, *a, body2) && names(model, *b, body1);
  if (!direct && !swapped) return -1;
  return 2 + (a->body >= 0) + (b->body >= 0);
}

void checkMarginOverrides(const Model& model, const std::vector<MarginOverride>& statements,
                          const std::string& what) {
  std::set<std::pair<std::string, std::string>> seen;
  for (std::size_t k = 0; k < statements.size(); ++k) {
    const MarginOverride& s = statements[k];
    const std::string at = what + ", statement " + std::to_string(k + 1) + " (" + s.first +
                           (s.second.empty() ? "" : " / " + s.second) + "): ";
    if (s.first.empty())
      throw std::invalid_argument(at + "no part or link named; give one or two names");
    for (const std::string* n : {&s.first, &s.second})
      if (!n->empty() && !resolveName(model, *n))
        throw std::invalid_argument(at + unknownName(model, *n, true));
    if (!(s.margin >= 0.0) || !std::isfinite(s.margin))
      throw std::invalid_argument(at + "margin " + shortNumber(s.margin) +
                                  " (must be finite and >= 0, metres)");
    const auto key = s.second.empty() || s.first < s.second ? std::pair(s.first, s.second)
                                                            : std::pair(s.second, s.first);
    if (!seen.insert(key).second)
      throw std::invalid_argument(at + "these bodies already have a margin statement; keep one");
  }
}

void checkDisabledPairs(const Model& model, const std::vector<DisabledPair>& pairs,
                        const std::string& what) {
  std::set<std::pair<FrameIndex, FrameIndex>> seen;
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    const DisabledPair& d = pairs[k];
    const std::string at =
        what + ", pair " + std::to_string(k + 1) + " (" + d.link1 + " / " + d.link2 + "): ";
    FrameIndex bodies[2];
    for (int i = 0; i < 2; ++i) {
      const std::string& n = i == 0 ? d.link1 : d.link2;
      const auto r = resolveName(model, n);
      if (!r || r->body < 0) throw std::invalid_argument(at + unknownName(model, n, false));
      bodies[i] = r->body;
    }
    if (bodies[0] == bodies[1])
      throw std::invalid_argument(at + "the same link twice; name two links");
    if (!seen.insert(ordered(bodies[0], bodies[1])).second)
      throw std::invalid_argument(at + "the pair is given twice; keep one");
  }
}

CollisionModel::CollisionModel(std::shared_ptr<const Model> model, CollisionOptions options)
    : model_(std::move(model)), options_(std::move(options)) {
  if (!model_) throw std::invalid_argument("CollisionModel: the model is null");
  const SecurityMargins& mg = options_.margins;
  for (PairType t : kPairTypes)
    if (!(mg.of(t) >= 0.0) || !std::isfinite(mg.of(t)))
      throw std::invalid_argument("CollisionModel: the " + std::string(toString(t)) +
                                  " security margin " + shortNumber(mg.of(t)) +
                                  " must be finite and >= 0");
  const Model& m = *model_;
  checkMarginOverrides(m, options_.marginOverrides, "CollisionModel: margin overrides");
  checkDisabledPairs(m, options_.disabledPairs, "CollisionModel: disabled pairs");
  auto impl = std::make_unique<Impl>();
  const int n = static_cast<int>(m.collisionGeometries.size());
  impl->geometries.resize(n);
  for (int i = 0; i < n; ++i) {
    const GeometryObject& o = m.collisionGeometries[i];
    Geometry& g = impl->geometries[i];
    makeGeometry(o, g);
    g.joint = o.parentJoint;
    g.body = o.body;
    const int part = m.frames.at(o.body).part;
    g.kind = part >= 0 ? m.parts.at(part).kind : PartKind::Environment;
    g.placement = o.placement;
    g.isStatic = o.parentJoint == 0;
    if (g.isStatic) {
      g.slot = static_cast<int>(impl->statics.size());
      impl->statics.push_back(i);
    } else {
      g.slot = static_cast<int>(impl->moving.size());
      impl->moving.push_back(i);
    }
  }

  // Adjacent bodies: a body on joint j and a body of the same part on j's parent joint.
  std::map<JointIndex, std::vector<FrameIndex>> bodiesOnJoint;
  for (FrameIndex f = 0; f < static_cast<FrameIndex>(m.frames.size()); ++f)
    if (m.frames[f].type == FrameType::Body) bodiesOnJoint[m.frames[f].parentJoint].push_back(f);
  std::set<std::pair<FrameIndex, FrameIndex>> adjacent;
  for (JointIndex j = 1; j < static_cast<JointIndex>(m.joints.size()); ++j) {
    const auto child = bodiesOnJoint.find(j);
    const auto parent = bodiesOnJoint.find(m.joints[j].parent);
    if (child == bodiesOnJoint.end() || parent == bodiesOnJoint.end()) continue;
    for (FrameIndex c : child->second)
      for (FrameIndex p : parent->second)
        if (m.frames[p].part == m.joints[j].part) adjacent.insert(ordered(c, p));
  }
  impl->adjacent.assign(adjacent.begin(), adjacent.end());
  std::set<std::pair<FrameIndex, FrameIndex>> srdf;
  for (const DisabledCollision& d : m.disabledCollisions) {
    const auto a = m.findFrame(d.link1), b = m.findFrame(d.link2);
    if (a && b && *a != *b) srdf.insert(ordered(*a, *b));
  }
  impl->srdf.assign(srdf.begin(), srdf.end());
  std::set<std::pair<FrameIndex, FrameIndex>> disabled;
  for (const DisabledPair& d : options_.disabledPairs)
    disabled.insert(ordered(*m.findFrame(d.link1), *m.findFrame(d.link2)));
  impl->disabled.assign(disabled.begin(), disabled.end());

  // Static geometry: world transforms, boxes and the tree.
  const std::size_t ns = impl->statics.size(), nm = impl->moving.size();
  for (int gi : impl->statics) {
    const Geometry& g = impl->geometries[gi];
    impl->staticTransforms.push_back(toFcl(g.placement));
    impl->staticBoxes.push_back(worldBox(g, g.placement));
  }
  if (ns > 0) {
    std::vector<int> ids(ns);
    std::iota(ids.begin(), ids.end(), 0);
    buildTree(impl->tree, impl->staticBoxes, ids, 0, ns, impl->statics);
  }

  // Active pairs.
  impl->movingStatic.assign(nm * ns, -1);
  impl->staticMargin.assign(nm, 0.0);
  impl->hasStaticPair.assign(nm, 0);
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) {
      if (impl->classify(m, options_, i, j) != PairFilter::None) continue;
      CollisionPair p;
      p.geometry1 = i;
      p.geometry2 = j;
      p.body1 = impl->geometries[i].body;
      p.body2 = impl->geometries[j].body;
      p.type = impl->pairType(i, j);
      p.margin = impl->pairMargin(m, options_, i, j);
      const int index = static_cast<int>(impl->active.size());
      impl->active.push_back(p);
      const Geometry& a = impl->geometries[i];
      const Geometry& b = impl->geometries[j];
      if (!a.isStatic && !b.isStatic) {
        impl->movingPairs.push_back(index);
      } else {
        const Geometry& mv = a.isStatic ? b : a;
        const Geometry& st = a.isStatic ? a : b;
        impl->movingStatic[mv.slot * ns + st.slot] = index;
        impl->staticMargin[mv.slot] = std::max(impl->staticMargin[mv.slot], p.margin);
        impl->hasStaticPair[mv.slot] = 1;
      }
    }
  impl_ = std::move(impl);
}

CollisionModel::~CollisionModel() = default;

int CollisionModel::numGeometries() const {
  return static_cast<int>(impl_->geometries.size());
}

const std::vector<CollisionPair>& CollisionModel::activePairs() const {
  return impl_->active;
}

PairFilter CollisionModel::filter(int g1, int g2) const {
  const int n = numGeometries();
  if (g1 < 0 || g2 < 0 || g1 >= n || g2 >= n || g1 == g2)
    throw std::out_of_range("CollisionModel::filter: geometry pair (" + std::to_string(g1) + ", " +
                            std::to_string(g2) + ") is invalid for " + std::to_string(n) +
                            " geometries");
  return impl_->classify(*model_, options_, std::min(g1, g2), std::max(g1, g2));
}

double CollisionModel::pairMargin(int g1, int g2) const {
  filter(g1, g2);  // throws std::out_of_range for a bad pair
  return impl_->pairMargin(*model_, options_, std::min(g1, g2), std::max(g1, g2));
}

const std::vector<std::pair<FrameIndex, FrameIndex>>& CollisionModel::adjacentBodies() const {
  return impl_->adjacent;
}

CollisionData::CollisionData(const CollisionModel& cmodel) : impl_(std::make_unique<Impl>()) {
  const CollisionModel::Impl& m = cmodel.impl();
  impl_->owner = &m;
  const std::size_t n = m.geometries.size();
  impl_->transforms.assign(n, fcl::Transform3d::Identity());
  impl_->boxes.resize(n);
  for (std::size_t s = 0; s < m.statics.size(); ++s) {
    impl_->transforms[m.statics[s]] = m.staticTransforms[s];
    impl_->boxes[m.statics[s]] = m.staticBoxes[s];
  }
  impl_->stack.reserve(64);
}
CollisionData::~CollisionData() = default;
CollisionData::CollisionData(CollisionData&&) noexcept = default;
CollisionData& CollisionData::operator=(CollisionData&&) noexcept = default;

void CollisionResult::clear() {
  collision = false;
  contacts.clear();
  aabbTests = narrowphaseTests = 0;
}

void DistanceResult::clear() {
  pairs.clear();
  closest = -1;
  minClearance = std::numeric_limits<double>::infinity();
}

namespace collision_detail {

void placeGeometries(const CollisionModel::Impl& impl, CollisionData::Impl& d, const Data& data) {
  for (int gi : impl.moving) {
    const Geometry& g = impl.geometries[gi];
    const SE3 oMg = data.oMi[g.joint] * g.placement;
    fcl::Transform3d& T = d.transforms[gi];
    T.linear() = oMg.R;
    T.translation() = oMg.t;
    d.boxes[gi] = worldBox(g, oMg);
  }
}

bool narrowphase(const CollisionModel::Impl& impl, CollisionData::Impl& d, int g1, int g2,
                 double margin, bool enableContact, CollisionContact* contact) {
  const Geometry& a = impl.geometries[g1];
  const Geometry& b = impl.geometries[g2];
  fcl::CollisionRequestd request(1, enableContact && contact != nullptr);
  fcl::CollisionResultd result;
  fcl::collide(a.fcl.get(), d.transforms[g1], b.fcl.get(), d.transforms[g2], request, result);
  if (result.isCollision()) {
    if (contact) {
      contact->withinMarginOnly = false;
      if (request.enable_contact && result.numContacts() > 0) {
        const auto& c = result.getContact(0);
        contact->point = c.pos;
        contact->normal = c.normal;
        contact->penetrationDepth = c.penetration_depth;
        contact->distance = -c.penetration_depth;
      }
    }
    return true;
  }
  if (margin <= 0.0) return false;
  fcl::DistanceRequestd dreq(contact != nullptr && enableContact);
  fcl::DistanceResultd dres;
  const double dist =
      fcl::distance(a.fcl.get(), d.transforms[g1], b.fcl.get(), d.transforms[g2], dreq, dres);
  if (dist >= margin) return false;
  if (contact) {
    contact->withinMarginOnly = true;
    contact->distance = dist;
    if (dreq.enable_nearest_points) {
      contact->point = 0.5 * (dres.nearest_points[0] + dres.nearest_points[1]);
      const Vector3 n = dres.nearest_points[1] - dres.nearest_points[0];
      if (n.norm() > 0.0) contact->normal = n.normalized();
    }
  }
  return true;
}

double pairHullClearance(const CollisionModel::Impl& impl, const CollisionData::Impl& d, int pair) {
  const CollisionPair& p = impl.active[pair];
  const Geometry& a = impl.geometries[p.geometry1];
  const Geometry& b = impl.geometries[p.geometry2];
  const fcl::Transform3d& Ta = d.transforms[p.geometry1];
  const fcl::Transform3d& Tb = d.transforms[p.geometry2];
  return distanceLowerBound(a.convex, Ta.linear(), Ta.translation(), b.convex, Tb.linear(),
                            Tb.translation()) -
         p.margin;
}

void pairDistance(const CollisionModel::Impl& impl, CollisionData::Impl& d, int pair,
                  bool nearestPoints, PairDistance& out) {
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

}  // namespace collision_detail

namespace {

void fillContact(const Model& model, const CollisionPair& p, CollisionContact& c) {
  c.geometry1 = p.geometry1;
  c.geometry2 = p.geometry2;
  c.geometryName1 = model.collisionGeometries[p.geometry1].name;
  c.geometryName2 = model.collisionGeometries[p.geometry2].name;
  c.body1 = p.body1;
  c.body2 = p.body2;
  c.bodyName1 = model.frames[p.body1].name;
  c.bodyName2 = model.frames[p.body2].name;
  c.type = p.type;
  c.margin = p.margin;
}

void checkModels(const CollisionModel& cmodel, CollisionData& cdata, const Model& model,
                 const Data& data, const char* what) {
  if (&cmodel.model() != &model)
    throw std::invalid_argument(std::string(what) +
                                ": the Model is not the one the CollisionModel was built on");
  if (cdata.impl().owner != &cmodel.impl())
    throw std::invalid_argument(std::string(what) +
                                ": the CollisionData was made for another CollisionModel");
  if (data.oMi.size() != model.joints.size())
    throw std::invalid_argument(std::string(what) + ": the Data was made for another Model");
}

}  // namespace

bool checkCollision(const CollisionModel& cmodel, CollisionData& cdata, const Model& model,
                    Data& data, const Vector& q, const CollisionRequest& request,
                    CollisionResult& result) {
  result.clear();
  checkModels(cmodel, cdata, model, data, "checkCollision");
  if (request.validateConfiguration) checkConfiguration(model, q);
  forwardKinematics(model, data, q);
  const CollisionModel::Impl& impl = cmodel.impl();
  CollisionData::Impl& d = cdata.impl();
  placeGeometries(impl, d, data);

  CollisionContact scratch;
  const std::vector<char>* ignored = request.ignoredPairs;
  if (ignored && ignored->size() != impl.active.size())
    throw std::invalid_argument("checkCollision: ignoredPairs has " +
                                std::to_string(ignored->size()) + " entries, the model " +
                                std::to_string(impl.active.size()) + " active pairs");
  auto test = [&](int index) {
    if (ignored && (*ignored)[index]) return false;
    const CollisionPair& p = impl.active[index];
    ++result.narrowphaseTests;
    if (!narrowphase(impl, d, p.geometry1, p.geometry2, p.margin, request.enableContact, &scratch))
      return false;
    result.collision = true;
    fillContact(model, p, scratch);
    result.contacts.push_back(std::move(scratch));
    scratch = CollisionContact();
    return request.stopAtFirstCollision;
  };

  // Moving geometry against the static tree.
  const std::size_t ns = impl.statics.size();
  if (ns > 0) {
    const auto& nodes = impl.tree.nodes;
    for (std::size_t slot = 0; slot < impl.moving.size(); ++slot) {
      if (!impl.hasStaticPair[slot]) continue;
      const int gi = impl.moving[slot];
      const Aabb& box = d.boxes[gi];
      const double inflate = impl.staticMargin[slot];
      const int* row = impl.movingStatic.data() + slot * ns;
      d.stack.clear();
      d.stack.push_back(0);
      while (!d.stack.empty()) {
        const StaticTree::Node& node = nodes[d.stack.back()];
        d.stack.pop_back();
        ++result.aabbTests;
        if (!overlap(node.box, box, inflate)) continue;
        if (node.geometry < 0) {
          d.stack.push_back(node.left);
          d.stack.push_back(node.right);
          continue;
        }
        const int index = row[impl.geometries[node.geometry].slot];
        if (index < 0) continue;
        if (impl.active[index].margin < inflate &&
            !overlap(node.box, box, impl.active[index].margin))
          continue;
        if (test(index)) return true;
      }
    }
  }
  // Moving against moving.
  for (int index : impl.movingPairs) {
    const CollisionPair& p = impl.active[index];
    ++result.aabbTests;
    if (!overlap(d.boxes[p.geometry1], d.boxes[p.geometry2], p.margin)) continue;
    if (test(index)) return true;
  }
  std::sort(result.contacts.begin(), result.contacts.end(),
            [](const CollisionContact& a, const CollisionContact& b) {
              return std::tie(a.geometry1, a.geometry2) < std::tie(b.geometry1, b.geometry2);
            });
  return result.collision;
}

void computeDistance(const CollisionModel& cmodel, CollisionData& cdata, const Model& model,
                     Data& data, const Vector& q, const DistanceRequest& request,
                     DistanceResult& result) {
  result.clear();
  checkModels(cmodel, cdata, model, data, "computeDistance");
  if (request.validateConfiguration) checkConfiguration(model, q);
  forwardKinematics(model, data, q);
  const CollisionModel::Impl& impl = cmodel.impl();
  placeGeometries(impl, cdata.impl(), data);

  std::map<std::pair<FrameIndex, FrameIndex>, int> byBody;
  for (int k = 0; k < static_cast<int>(impl.active.size()); ++k) {
    const CollisionPair& p = impl.active[k];
    PairDistance pd;
    pairDistance(impl, cdata.impl(), k, request.nearestPoints, pd);
    if (request.perBodyPair) {
      const auto [it, inserted] =
          byBody.emplace(ordered(p.body1, p.body2), static_cast<int>(result.pairs.size()));
      if (!inserted) {
        if (pd.clearance < result.pairs[it->second].clearance) result.pairs[it->second] = pd;
        continue;
      }
    }
    result.pairs.push_back(pd);
  }
  for (std::size_t k = 0; k < result.pairs.size(); ++k)
    if (result.pairs[k].clearance < result.minClearance) {
      result.minClearance = result.pairs[k].clearance;
      result.closest = static_cast<int>(k);
    }
}

}  // namespace afford
