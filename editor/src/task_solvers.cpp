#include "afford/editor/task_solvers.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <random>
#include <set>
#include <sstream>
#include <stdexcept>

#include "afford/collision/collision.hpp"
#include "afford/constraints/solver.hpp"
#include "afford/model/configuration.hpp"
#include "afford/model/kinematics.hpp"
#include "afford/planning/problem_builder.hpp"
#include "cell_access.hpp"

namespace afford::editor {
namespace {

constexpr double kPi = 3.141592653589793;

const ContactAnnotation& contactNamed(const Model& model, const std::string& name,
                                      const char* what) {
  for (const ContactAnnotation& c : model.contacts)
    if (c.name == name) return c;
  std::string known;
  for (const ContactAnnotation& c : model.contacts) known += (known.empty() ? "" : ", ") + c.name;
  throw std::invalid_argument(std::string(what) + " '" + name +
                              "' is not a contact surface of the cell (its contact surfaces: " +
                              (known.empty() ? std::string("none") : known) + ")");
}

/// Whether `p` (on the contact's plane, link frame) lies inside one of its polygons, by the
/// crossing rule in the plane spanned by two directions orthogonal to `normal`.
bool insideContact(const ContactAnnotation& c, const Vector3& normal, const Vector3& p) {
  const Vector3 u = normal.unitOrthogonal(), v = normal.cross(u);
  for (const auto& polygon : c.polygons) {
    bool inside = false;
    for (std::size_t k = 0, l = polygon.size() - 1; k < polygon.size(); l = k++) {
      const Vector3& a = c.points.at(std::size_t(polygon[k]));
      const Vector3& b = c.points.at(std::size_t(polygon[l]));
      const double ay = (a - p).dot(v), by = (b - p).dot(v);
      if ((ay > 0) == (by > 0)) continue;
      const double ax = (a - p).dot(u), bx = (b - p).dot(u);
      if (ax + (bx - ax) * (0 - ay) / (by - ay) > 0) inside = !inside;
    }
    if (inside) return true;
  }
  return false;
}

/// Centroid and unit normal (right-hand rule over the vertex order) of a contact's first
/// polygon, in its link frame.
std::pair<Vector3, Vector3> polygonPlane(const ContactAnnotation& c) {
  if (c.polygons.empty() || c.polygons[0].size() < 3)
    throw std::invalid_argument("contact '" + c.name + "' has no polygon");
  Vector3 centroid = Vector3::Zero(), normal = Vector3::Zero();
  const auto& poly = c.polygons[0];
  for (std::size_t k = 0; k < poly.size(); ++k) {
    const Vector3& a = c.points.at(std::size_t(poly[k]));
    const Vector3& b = c.points.at(std::size_t(poly[(k + 1) % poly.size()]));
    centroid += a;
    normal += a.cross(b);  // Newell: robust for any planar polygon
  }
  if (normal.norm() < 1e-12) throw std::invalid_argument("contact '" + c.name + "' is degenerate");
  return {centroid / double(poly.size()), normal.normalized()};
}

/// The index of the model part with this prefix.
int modelPart(const Model& model, const std::string& prefix) {
  for (std::size_t k = 0; k < model.parts.size(); ++k)
    if (model.parts[k].prefix == prefix) return int(k);
  throw std::invalid_argument("the cell has no part '" + prefix + "'");
}

/// Every joint with a configuration except `keep`, locked at its value in q.
void lockAllBut(const Model& model, const std::set<JointIndex>& keep, ConstraintSet& set) {
  for (JointIndex j = 1; j < JointIndex(model.joints.size()); ++j)
    if (!keep.count(j) && model.joints[j].nv > 0)
      set.merge(lockedJoint(model, model.joints[j].name));
}

std::string describePair(const Model& model, const CollisionContact& c) {
  return "'" + model.frames.at(std::size_t(c.body1)).name + "' and '" +
         model.frames.at(std::size_t(c.body2)).name + "'";
}

}  // namespace

PlacementResult solvePlacement(const CellDescription& cell, const PlaceRequest& r) {
  const CellPart& part = cell.parts[partIndex(cell, r.object)];
  if (part.rootJoint != JointType::Floating)
    throw std::invalid_argument("part '" + r.object + "' is not a free-flying object");
  if (!std::isfinite(r.x) || !std::isfinite(r.y) || !std::isfinite(r.yaw))
    throw std::invalid_argument("placement (" + std::to_string(r.x) + ", " + std::to_string(r.y) +
                                ", " + std::to_string(r.yaw) + ") is not finite");
  const Cell built = buildCell(cell, importOptions());
  const Model& model = *built.model;
  const JointIndex root = model.jointIndex(r.object + "/root_joint");
  std::string objectContactName = r.objectContact;
  if (objectContactName.empty()) {
    for (const ContactAnnotation& c : model.contacts)
      if (c.name.starts_with(r.object + "/")) {
        objectContactName = c.name;
        break;
      }
    if (objectContactName.empty())
      throw std::invalid_argument("object '" + r.object + "' has no contact surface to stand on");
  }
  const ContactAnnotation& objectContact = contactNamed(model, objectContactName, "object contact");
  const ContactAnnotation& support = contactNamed(model, r.support, "support");
  const FrameIndex objectLink = model.frameIndex(objectContact.link);
  const FrameIndex supportLink = model.frameIndex(support.link);
  const int objectPart = modelPart(model, r.object);
  if (model.frames[std::size_t(objectLink)].part != objectPart)
    throw std::invalid_argument("contact '" + objectContactName + "' is not on object '" +
                                r.object + "'");
  if (model.frames[std::size_t(supportLink)].part == objectPart)
    throw std::invalid_argument("support '" + r.support + "' is on the object itself");

  Data data(model);
  Vector q = built.initialConfiguration;
  framesForwardKinematics(model, data, q);
  // The pose that puts the contact polygons face to face at (x, y, yaw): the object contact's
  // normal turned onto the opposite of the support normal, then turned by yaw about it; its
  // centroid on the support plane above (x, y).
  const auto [objectCentroid, objectNormal] = polygonPlane(objectContact);
  const auto [supportCentroidLocal, supportNormalLocal] = polygonPlane(support);
  const SE3& world_M_support = data.oMf[std::size_t(supportLink)];
  const Vector3 supportNormal = world_M_support.R * supportNormalLocal;
  const Vector3 supportCentroid = world_M_support.act(supportCentroidLocal);
  const Matrix3 turn = Eigen::AngleAxisd(r.yaw, supportNormal).toRotationMatrix() *
                       Quaternion::FromTwoVectors(objectNormal, -supportNormal).toRotationMatrix();
  const Vector3 above(r.x, r.y, supportCentroid.z());
  const Vector3 onPlane = above - (above - supportCentroid).dot(supportNormal) * supportNormal;
  // The projection below would pull a point off the support back onto it: a position the user
  // did not ask for. Refuse it instead, saying where the support is.
  if (!insideContact(support, supportNormalLocal, world_M_support.inverse().act(onPlane))) {
    Vector3 lo = Vector3::Constant(INFINITY), hi = Vector3::Constant(-INFINITY);
    for (const Vector3& p : support.points) {
      lo = lo.cwiseMin(world_M_support.act(p));
      hi = hi.cwiseMax(world_M_support.act(p));
    }
    std::ostringstream os;
    os << "position (" << r.x << ", " << r.y << ") is off support '" << r.support
       << "', which spans x " << lo.x() << " .. " << hi.x() << " and y " << lo.y() << " .. "
       << hi.y() << " (world); give a position on it";
    throw std::invalid_argument(os.str());
  }
  const SE3 world_M_link(turn, onPlane - turn * objectCentroid);
  const SE3 root_M_link = data.oMi[std::size_t(root)].inverse() * data.oMf[std::size_t(objectLink)];
  setJointConfiguration(model, root, rootJointValues(part, world_M_link * root_M_link.inverse()),
                        q);

  // Project onto the placement constraint of the graph (everything else locked), which also
  // pulls the centroid inside the support polygon.
  ConstraintSet set = placement(model, objectContactName, {r.support});
  lockAllBut(model, {root}, set);
  Solver solver(built.model, set, projectionOptions(cell.task));
  solver.setRightHandSideFromConfiguration(q);
  SolverData sd(solver);
  const SolverResult result = solver.solve(sd, q);
  if (!result.converged())
    throw std::invalid_argument("cannot place '" + r.object + "' on '" + r.support + "' at (" +
                                std::to_string(r.x) + ", " + std::to_string(r.y) +
                                "): the placement projection ended " + toString(result.status));

  // The object moved: check it against everything but its support's part.
  const CollisionModel collision(built.model);
  const int supportPart = model.frames[std::size_t(supportLink)].part;
  std::vector<char> ignored(collision.activePairs().size(), 0);
  for (std::size_t k = 0; k < ignored.size(); ++k) {
    const CollisionPair& p = collision.activePairs()[k];
    const int part1 = model.frames[std::size_t(p.body1)].part;
    const int part2 = model.frames[std::size_t(p.body2)].part;
    const bool involvesObject = part1 == objectPart || part2 == objectPart;
    const bool withSupport = part1 == supportPart || part2 == supportPart;
    ignored[k] = !involvesObject || withSupport;
  }
  CollisionData cdata(collision);
  CollisionRequest request;
  request.ignoredPairs = &ignored;
  CollisionResult collided;
  if (checkCollision(collision, cdata, model, data, q, request, collided))
    throw std::invalid_argument(
        "placing '" + r.object + "' on '" + r.support + "' at (" + std::to_string(r.x) + ", " +
        std::to_string(r.y) +
        ") puts it in collision: " + describePair(model, collided.contacts.front()));

  PlacementResult out;
  out.rootJoint = model.joints[std::size_t(root)].name;
  const Joint& j = model.joints[std::size_t(root)];
  out.jointValues.assign(q.data() + j.idxQ, q.data() + j.idxQ + j.nq);
  out.worldPose = part.basePose * floatingPose(q, j.idxQ);
  return out;
}

GraspResult solveGrasp(const CellDescription& cell, const GraspRequest& r) {
  if (r.attempts < 0) throw std::invalid_argument("grasp attempts " + std::to_string(r.attempts));
  const Cell built = buildCell(cell, importOptions());
  const Model& model = *built.model;
  const GripperAnnotation* gripper = nullptr;
  const HandleAnnotation* handle = nullptr;
  for (const auto& g : model.grippers)
    if (g.name == r.gripper) gripper = &g;
  for (const auto& h : model.handles)
    if (h.name == r.handle) handle = &h;
  if (!gripper) throw std::invalid_argument("the cell has no gripper '" + r.gripper + "'");
  if (!handle) throw std::invalid_argument("the cell has no handle '" + r.handle + "'");
  const Frame& gripperLink = model.frames[std::size_t(model.frameIndex(gripper->link))];
  const int robotPart = gripperLink.part;
  const int objectPart = model.frames[std::size_t(model.frameIndex(handle->link))].part;
  if (robotPart == objectPart)
    throw std::invalid_argument("gripper '" + r.gripper + "' and handle '" + r.handle +
                                "' are on the same part");
  // The joints that move the gripper: the robot's own joints on its link's path to the root.
  std::set<JointIndex> chain;
  for (JointIndex j = 1; j < JointIndex(model.joints.size()); ++j)
    if (model.joints[j].part == robotPart && model.joints[j].nv > 0 &&
        model.supports(j, gripperLink.parentJoint))
      chain.insert(j);
  if (chain.empty())
    throw std::invalid_argument("gripper '" + r.gripper + "' is on a part without joints");

  ConstraintSet set = grasp(model, r.gripper, r.handle, /*implicit=*/true);
  lockAllBut(model, chain, set);
  Solver solver(built.model, set, projectionOptions(cell.task));
  solver.setRightHandSideFromConfiguration(built.initialConfiguration);
  SolverData sd(solver);

  // Only the robot moves: check the pairs with one of its bodies, except the held object
  // against the gripper's link and the links allowed to touch it.
  const CollisionModel collision(built.model);
  std::set<FrameIndex> touching = {model.frameIndex(gripper->link)};
  for (const std::string& l : gripper->disabledCollisionLinks) touching.insert(model.frameIndex(l));
  std::vector<char> ignored(collision.activePairs().size(), 0);
  for (std::size_t k = 0; k < ignored.size(); ++k) {
    const CollisionPair& p = collision.activePairs()[k];
    const int part1 = model.frames[std::size_t(p.body1)].part;
    const int part2 = model.frames[std::size_t(p.body2)].part;
    const bool held = (part1 == objectPart && touching.count(p.body2)) ||
                      (part2 == objectPart && touching.count(p.body1));
    ignored[k] = (part1 != robotPart && part2 != robotPart) || held;
  }
  CollisionData cdata(collision);
  Data data(model);
  CollisionRequest request;
  request.ignoredPairs = &ignored;

  std::mt19937_64 rng(r.seed);
  std::string lastFailure = "no start converged";
  for (int attempt = 0; attempt <= r.attempts; ++attempt) {
    Vector q = built.initialConfiguration;
    if (attempt > 0)
      for (JointIndex j : chain) {
        const Joint& joint = model.joints[std::size_t(j)];
        for (int k = 0; k < joint.nq; ++k) {
          double lo = model.lowerPositionLimit[joint.idxQ + k];
          double hi = model.upperPositionLimit[joint.idxQ + k];
          if (!std::isfinite(lo) || !std::isfinite(hi)) lo = -kPi, hi = kPi;
          q[joint.idxQ + k] = std::uniform_real_distribution<double>(lo, hi)(rng);
        }
      }
    normalize(model, q);
    const SolverResult result = solver.solve(sd, q);
    if (!result.converged() || !withinBounds(model, q, 1e-9)) continue;
    CollisionResult collided;
    if (checkCollision(collision, cdata, model, data, q, request, collided)) {
      lastFailure =
          "the solutions found collide, e.g. " + describePair(model, collided.contacts.front());
      continue;
    }
    GraspResult out;
    out.attempt = attempt;
    for (JointIndex j : chain) {
      const Joint& joint = model.joints[std::size_t(j)];
      if (joint.type == JointType::Continuous)
        out.jointValues[joint.name] = {std::atan2(q[joint.idxQ + 1], q[joint.idxQ])};
      else
        out.jointValues[joint.name] =
            std::vector<double>(q.data() + joint.idxQ, q.data() + joint.idxQ + joint.nq);
    }
    return out;
  }
  throw std::invalid_argument("cannot put gripper '" + r.gripper + "' on handle '" + r.handle +
                              "' in " + std::to_string(r.attempts + 1) + " starts: " + lastFailure);
}

}  // namespace afford::editor
