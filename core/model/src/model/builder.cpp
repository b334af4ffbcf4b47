#include "afford/model/builder.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>

#include "afford/model/finger_joints.hpp"

namespace afford {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

std::string sourceOf(const RobotDescription& robot) {
  return robot.sourcePath.empty() ? "model '" + robot.name + "'" : robot.sourcePath;
}

[[noreturn]] void fail(const RobotDescription& robot, const std::string& message) {
  throw std::invalid_argument(sourceOf(robot) + ": " + message);
}

// Rotation taking z onto the unit vector a (used to place planar joints given by their normal).
Matrix3 alignZ(const Vector3& a) {
  const Vector3 z = Vector3::UnitZ();
  const double c = z.dot(a);
  if (c > 1.0 - 1e-12) return Matrix3::Identity();
  if (c < -1.0 + 1e-12) return exp3(M_PI * Vector3::UnitX());
  const Vector3 axis = z.cross(a).normalized();
  return exp3(std::acos(c) * axis);
}

}  // namespace

void ModelBuilder::ensureStarted() {
  if (model_) return;
  model_ = std::make_unique<Model>();
  Joint universe;
  universe.name = "universe";
  universe.type = JointType::Fixed;
  universe.parent = -1;
  model_->joints.push_back(universe);
  model_->jointByName["universe"] = 0;
  Frame world;
  world.name = "world";
  world.type = FrameType::Fixed;
  world.parentJoint = 0;
  model_->frames.push_back(world);
  model_->frameByName["world"] = 0;
}

namespace {
// Limits of the joints added by one add(), appended to the model's vectors once at the end:
// growing Eigen vectors joint by joint would copy them for every joint (quadratic).
struct LimitBuffer {
  std::vector<double> lower, upper, velocity, acceleration, effort;

  void append(const std::vector<double>& lo, const std::vector<double>& hi, int nv, double vel,
              double acc, double eff) {
    lower.insert(lower.end(), lo.begin(), lo.end());
    upper.insert(upper.end(), hi.begin(), hi.end());
    velocity.insert(velocity.end(), static_cast<std::size_t>(nv), vel);
    acceleration.insert(acceleration.end(), static_cast<std::size_t>(nv), acc);
    effort.insert(effort.end(), static_cast<std::size_t>(nv), eff);
  }

  void flushInto(Model& m) const {
    const auto grow = [](Vector& v, const std::vector<double>& more) {
      const Eigen::Index n = v.size();
      v.conservativeResize(n + static_cast<Eigen::Index>(more.size()));
      for (std::size_t k = 0; k < more.size(); ++k) v[n + static_cast<Eigen::Index>(k)] = more[k];
    };
    grow(m.lowerPositionLimit, lower);
    grow(m.upperPositionLimit, upper);
    grow(m.velocityLimit, velocity);
    grow(m.accelerationLimit, acceleration);
    grow(m.effortLimit, effort);
  }
};

void checkFinite(const RobotDescription& robot, const std::string& what, double x) {
  if (std::isnan(x)) fail(robot, what + " is NaN");
}

void checkFinitePose(const RobotDescription& robot, const std::string& what, const SE3& M) {
  if (!M.R.allFinite() || !M.t.allFinite()) fail(robot, what + " has a non-finite value");
}
}  // namespace

ModelBuilder& ModelBuilder::add(const std::string& prefix, const RobotDescription& robot,
                                const SemanticDescription* semantics, const PartOptions& options) {
  ensureStarted();
  Model& m = *model_;
  if (prefix.empty()) fail(robot, "a part needs a non-empty prefix");
  for (const Part& p : m.parts)
    if (p.prefix == prefix) fail(robot, "prefix '" + prefix + "' is already used by another part");
  if (options.rootJoint != JointType::Fixed && options.rootJoint != JointType::Planar &&
      options.rootJoint != JointType::Floating) {
    fail(robot, std::string("root joint must be fixed, planar or floating, not ") +
                    toString(options.rootJoint));
  }
  checkFinitePose(robot, "base pose", options.basePose);

  // Index the description and check its tree structure.
  std::map<std::string, const LinkDescription*> links;
  for (const auto& l : robot.links) {
    if (!links.emplace(l.name, &l).second) fail(robot, "link '" + l.name + "' is defined twice");
  }
  std::map<std::string, const JointDescription*> jointsByName;
  std::map<std::string, std::vector<const JointDescription*>> children;
  std::map<std::string, const JointDescription*> parentJointOf;
  for (const auto& j : robot.joints) {
    if (!jointsByName.emplace(j.name, &j).second)
      fail(robot, "joint '" + j.name + "' is defined twice");
    if (!links.count(j.parentLink))
      fail(robot, "joint '" + j.name + "' names unknown parent link '" + j.parentLink + "'");
    if (!links.count(j.childLink))
      fail(robot, "joint '" + j.name + "' names unknown child link '" + j.childLink + "'");
    if (parentJointOf.count(j.childLink))
      fail(robot, "link '" + j.childLink + "' is the child of two joints ('" +
                      parentJointOf[j.childLink]->name + "' and '" + j.name + "')");
    parentJointOf[j.childLink] = &j;
    children[j.parentLink].push_back(&j);
    checkFinitePose(robot, "origin of joint '" + j.name + "'", j.origin);
    if (!j.axis.allFinite()) fail(robot, "axis of joint '" + j.name + "' is not finite");
    for (double x : j.limits.lower) checkFinite(robot, "lower limit of joint '" + j.name + "'", x);
    for (double x : j.limits.upper) checkFinite(robot, "upper limit of joint '" + j.name + "'", x);
  }
  std::string root = robot.rootLink;
  if (root.empty()) {
    for (const auto& l : robot.links)
      if (!parentJointOf.count(l.name)) {
        if (!root.empty())
          fail(robot, "links '" + root + "' and '" + l.name + "' both lack a parent joint");
        root = l.name;
      }
  }
  if (root.empty() || !links.count(root)) fail(robot, "no root link (the joints form a cycle)");
  // An environment never moves: its movable joints (a kitchen's drawers and doors) are frozen
  // at their neutral value, so a model can be imported as it is and still be checked.
  const bool freezeJoints = options.kind == PartKind::Environment;
  std::vector<std::string> frozenJoints;
  auto neutralValue = [](const JointDescription& jd) {
    const double lo = jd.limits.lower.empty() ? -kInf : jd.limits.lower[0];
    const double hi = jd.limits.upper.empty() ? kInf : jd.limits.upper[0];
    return std::clamp(0.0, lo, hi);
  };
  auto frozenMotion = [&](const JointDescription& jd) {
    double x = neutralValue(jd);
    if (jd.mimic) {
      const auto found = jointsByName.find(jd.mimic->joint);
      const JointDescription* master = found == jointsByName.end() ? nullptr : found->second;
      x = jd.mimic->multiplier * (master ? neutralValue(*master) : 0.0) + jd.mimic->offset;
    }
    const Vector3 axis = jd.axis.norm() > 1e-12 ? Vector3(jd.axis.normalized()) : Vector3::UnitZ();
    if (jd.type == JointType::Revolute || jd.type == JointType::Continuous)
      return SE3(exp3(x * axis), Vector3::Zero());
    if (jd.type == JointType::Prismatic) return SE3(Matrix3::Identity(), x * axis);
    return SE3();
  };

  const int partIndex = static_cast<int>(m.parts.size());
  Part part;
  part.prefix = prefix;
  part.kind = options.kind;
  part.rootJoint = options.rootJoint;
  part.basePose = options.basePose;
  part.sourcePath = robot.sourcePath;

  auto addFrame = [&](const std::string& name, FrameType type, JointIndex parent,
                      const SE3& placement) {
    if (m.frameByName.count(name)) fail(robot, "frame name '" + name + "' is already used");
    Frame f;
    f.name = name;
    f.type = type;
    f.parentJoint = parent;
    f.placement = placement;
    f.part = partIndex;
    m.frames.push_back(f);
    const FrameIndex idx = static_cast<FrameIndex>(m.frames.size()) - 1;
    m.frameByName[name] = idx;
    return idx;
  };

  LimitBuffer limits;
  auto addJoint = [&](Joint j, const std::vector<double>& lo, const std::vector<double>& hi,
                      double vel, double acc, double eff) {
    if (m.jointByName.count(j.name)) fail(robot, "joint name '" + j.name + "' is already used");
    j.part = partIndex;
    j.idxQ = m.nq;
    j.idxV = m.nv;
    m.nq += j.nq;
    m.nv += j.nv;
    limits.append(lo, hi, j.nv, vel, acc, eff);
    for (int k = 0; k < j.nq; ++k) m.jointOfQ.push_back(static_cast<JointIndex>(m.joints.size()));
    for (int k = 0; k < j.nv; ++k) m.jointOfV.push_back(static_cast<JointIndex>(m.joints.size()));
    m.joints.push_back(j);
    const JointIndex idx = static_cast<JointIndex>(m.joints.size()) - 1;
    m.jointByName[j.name] = idx;
    part.joints.push_back(idx);
    return idx;
  };

  // Where each link is attached: (joint, joint_M_link).
  std::map<std::string, std::pair<JointIndex, SE3>> attach;
  if (options.rootJoint == JointType::Fixed) {
    attach[root] = {0, options.basePose};
  } else {
    Joint rj;
    rj.name = prefix + "/root_joint";
    rj.type = options.rootJoint;
    rj.parent = 0;
    rj.placement = options.basePose;
    const bool planar = options.rootJoint == JointType::Planar;
    rj.nq = planar ? 4 : 7;
    rj.nv = planar ? 3 : 6;
    std::vector<double> lo, hi;
    const int nt = planar ? 2 : 3;
    for (int k = 0; k < nt; ++k) {
      lo.push_back(options.rootLower[k]);
      hi.push_back(options.rootUpper[k]);
    }
    for (int k = nt; k < rj.nq; ++k) {
      lo.push_back(-1.0);
      hi.push_back(1.0);
    }
    attach[root] = {addJoint(rj, lo, hi, kInf, kInf, kInf), SE3()};
  }

  struct PendingMimic {
    JointIndex joint;
    MimicDescription mimic;
  };
  std::vector<PendingMimic> mimics;

  // Depth-first over the link tree, visiting children in file order for a stable layout.
  std::vector<std::string> stack{root};
  std::set<std::string> visited;
  std::vector<std::string> order;
  while (!stack.empty()) {
    const std::string link = stack.back();
    stack.pop_back();
    if (!visited.insert(link).second) fail(robot, "the joints form a cycle at link '" + link + "'");
    order.push_back(link);
    const auto [parentJoint, jointMlink] = attach.at(link);
    auto it = children.find(link);
    if (it == children.end()) continue;
    // Joints are created in file order; subtrees are visited in file order too (the stack
    // receives the children reversed below).
    std::vector<std::string> childLinks;
    for (const JointDescription* c : it->second) {
      const JointDescription& jd = *c;
      const SE3 jointMorigin = jointMlink * jd.origin;
      if (jd.type == JointType::Fixed) {
        attach[jd.childLink] = {parentJoint, jointMorigin};
      } else if (freezeJoints) {
        attach[jd.childLink] = {parentJoint, jointMorigin * frozenMotion(jd)};
        frozenJoints.push_back(jd.name);
      } else {
        Joint j;
        j.name = prefix + "/" + jd.name;
        j.type = jd.type;
        j.parent = parentJoint;
        j.placement = jointMorigin;
        SE3 jointMchild;
        if (jd.type == JointType::Planar || jd.type == JointType::Floating) {
          if (jd.mimic)
            fail(robot, "joint '" + jd.name + "' is " + toString(jd.type) +
                            " and cannot mimic another joint");
          if (jd.type == JointType::Planar) {
            // URDF gives a planar joint by the normal of its plane; the tree uses z.
            const Matrix3 A = alignZ(jd.axis.normalized());
            j.placement = jointMorigin * SE3(A, Vector3::Zero());
            jointMchild = SE3(A.transpose(), Vector3::Zero());
          }
          const bool planar = jd.type == JointType::Planar;
          j.nq = planar ? 4 : 7;
          j.nv = planar ? 3 : 6;
          const int nt = planar ? 2 : 3;
          std::vector<double> lo(j.nq, -1.0), hi(j.nq, 1.0);
          for (int k = 0; k < nt; ++k) {
            lo[k] = k < static_cast<int>(jd.limits.lower.size()) ? jd.limits.lower[k] : -kInf;
            hi[k] = k < static_cast<int>(jd.limits.upper.size()) ? jd.limits.upper[k] : kInf;
          }
          attach[jd.childLink] = {addJoint(j, lo, hi, kInf, kInf, kInf), jointMchild};
        } else {
          const double n = jd.axis.norm();
          if (!(n > 1e-12)) fail(robot, "joint '" + jd.name + "' has a zero axis");
          j.axis = jd.axis / n;
          std::vector<double> lo, hi;
          if (jd.mimic) {
            j.nq = j.nv = 0;
          } else if (jd.type == JointType::Continuous) {
            j.nq = 2;
            j.nv = 1;
            lo = {-1.0, -1.0};
            hi = {1.0, 1.0};
          } else {
            j.nq = j.nv = 1;
            const double l = jd.limits.lower.empty() ? -kInf : jd.limits.lower[0];
            const double u = jd.limits.upper.empty() ? kInf : jd.limits.upper[0];
            if (l > u)
              fail(robot, "joint '" + jd.name + "' has lower limit " + std::to_string(l) +
                              " above its upper limit " + std::to_string(u));
            lo = {l};
            hi = {u};
          }
          const JointIndex idx =
              addJoint(j, lo, hi, jd.limits.velocity, jd.limits.acceleration, jd.limits.effort);
          if (jd.mimic) mimics.push_back({idx, *jd.mimic});
          attach[jd.childLink] = {idx, SE3()};
        }
      }
      childLinks.push_back(jd.childLink);
    }
    stack.insert(stack.end(), childLinks.rbegin(), childLinks.rend());
  }
  limits.flushInto(m);
  if (visited.size() != robot.links.size()) {
    for (const auto& l : robot.links)
      if (!visited.count(l.name))
        fail(robot, "link '" + l.name + "' is not connected to the root '" + root + "'");
  }

  for (const PendingMimic& pm : mimics) {
    Joint& j = m.joints[pm.joint];
    const auto master = m.jointByName.find(prefix + "/" + pm.mimic.joint);
    if (master == m.jointByName.end())
      fail(robot, "joint '" + j.name + "' mimics unknown joint '" + pm.mimic.joint + "'");
    // Judged on the description, not on the joints built so far: the order of the file must
    // not decide whether a mimic of a mimic (or a joint mimicking itself) slips through.
    const auto described = jointsByName.find(pm.mimic.joint);
    const JointDescription* masterDescription =
        described == jointsByName.end() ? nullptr : described->second;
    if (masterDescription && masterDescription->mimic)
      fail(robot, "joint '" + j.name + "' mimics '" + pm.mimic.joint + "', which " +
                      (masterDescription->mimic->joint == pm.mimic.joint
                           ? std::string("mimics itself")
                           : "itself mimics '" + masterDescription->mimic->joint + "'") +
                      "; a mimic joint must follow a joint with its own configuration");
    const Joint& mj = m.joints[master->second];
    const bool oneDof = mj.type == JointType::Revolute || mj.type == JointType::Prismatic ||
                        mj.type == JointType::Continuous;
    if (!oneDof || mj.mimicMaster >= 0)
      fail(robot, "joint '" + j.name + "' mimics '" + pm.mimic.joint +
                      "', which is not a one-DoF joint with its own configuration");
    j.mimicMaster = master->second;
    j.mimicMultiplier = pm.mimic.multiplier;
    j.mimicOffset = pm.mimic.offset;
  }

  // Bodies and their geometry, in traversal order.
  for (const std::string& linkName : order) {
    const LinkDescription& link = *links.at(linkName);
    // Not a structured binding: clang before 16 cannot capture one in the lambda below.
    const JointIndex joint = attach.at(linkName).first;
    const SE3 jointMlink = attach.at(linkName).second;
    const FrameIndex body = addFrame(prefix + "/" + linkName, FrameType::Body, joint, jointMlink);
    part.bodies.push_back(body);
    if (link.mass < 0.0 || !std::isfinite(link.mass))
      fail(robot, "link '" + linkName + "' has mass " + std::to_string(link.mass) +
                      "; give a mass >= 0 in its <inertial>");
    if (link.mass > 0.0) m.inertials.push_back({body, link.mass, link.centerOfMass});
    auto addGeometry = [&](const GeometryDescription& g, std::size_t k, bool collision) {
      GeometryObject o;
      o.name =
          prefix + "/" + linkName + (collision ? "/collision_" : "/visual_") + std::to_string(k);
      o.body = body;
      o.parentJoint = joint;
      o.placement = jointMlink * g.origin;
      o.shape = g.shape;
      o.rgba = g.rgba;
      if (collision) {
        if (const auto* mesh = std::get_if<MeshShape>(&o.shape); mesh && !mesh->mesh)
          fail(robot, "collision mesh '" + mesh->uri + "' of link '" + linkName + "' is missing");
        m.collisionGeometries.push_back(std::move(o));
      } else {
        m.visualGeometries.push_back(std::move(o));
      }
    };
    for (std::size_t k = 0; k < link.collisions.size(); ++k)
      addGeometry(link.collisions[k], k, true);
    for (std::size_t k = 0; k < link.visuals.size(); ++k) addGeometry(link.visuals[k], k, false);
  }

  for (const auto& w : robot.warnings) m.warnings.push_back(w);
  if (!frozenJoints.empty()) {
    std::string names;
    for (std::size_t k = 0; k < frozenJoints.size() && k < 5; ++k)
      names += (k ? ", " : "") + frozenJoints[k];
    if (frozenJoints.size() > 5) names += ", ...";
    m.warnings.push_back(sourceOf(robot) + ": environment '" + prefix + "' has " +
                         std::to_string(frozenJoints.size()) +
                         " movable joint(s) frozen at their neutral value (" + names +
                         "); add the model as an object to move them");
  }

  if (semantics) {
    const std::string src =
        semantics->sourcePath.empty() ? "semantics of '" + prefix + "'" : semantics->sourcePath;
    auto linkOf = [&](const std::string& what, const std::string& link) {
      if (!links.count(link))
        throw std::invalid_argument(src + ": " + what + " names unknown link '" + link +
                                    "' (not in " + sourceOf(robot) + ")");
      return prefix + "/" + link;
    };
    for (const auto& d : semantics->disabledCollisions) {
      DisabledCollision p = d;
      p.link1 = linkOf("disable_collisions", d.link1);
      p.link2 = linkOf("disable_collisions", d.link2);
      m.disabledCollisions.push_back(p);
    }
    for (const auto& g : semantics->grippers) {
      GripperAnnotation a = g;
      a.name = prefix + "/" + g.name;
      a.link = linkOf("gripper '" + g.name + "'", g.link);
      for (auto& l : a.disabledCollisionLinks) l = linkOf("gripper '" + g.name + "'", l);
      for (FingerJoint& f : a.fingers) {
        checkFingerJoint(robot, f, src + ": gripper '" + g.name + "'");
        f.joint = prefix + "/" + f.joint;
        if (!m.jointByName.count(f.joint))
          throw std::invalid_argument(src + ": gripper '" + g.name + "' finger joint '" + f.joint +
                                      "' is frozen in an environment; add the model " +
                                      "as a robot to move its fingers");
      }
      const Frame& lf = m.frames[m.frameIndex(a.link)];
      addFrame(a.name, FrameType::Operational, lf.parentJoint, lf.placement * g.position);
      m.grippers.push_back(a);
    }
    for (const auto& h : semantics->handles) {
      HandleAnnotation a = h;
      a.name = prefix + "/" + h.name;
      a.link = linkOf("handle '" + h.name + "'", h.link);
      const Frame& lf = m.frames[m.frameIndex(a.link)];
      addFrame(a.name, FrameType::Operational, lf.parentJoint, lf.placement * h.position);
      m.handles.push_back(a);
    }
    for (const auto& c : semantics->contacts) {
      ContactAnnotation a = c;
      a.name = prefix + "/" + c.name;
      a.link = linkOf("contact '" + c.name + "'", c.link);
      for (const auto& poly : c.polygons)
        for (int i : poly)
          if (i < 0 || i >= static_cast<int>(c.points.size()))
            throw std::invalid_argument(src + ": contact '" + c.name + "' uses point index " +
                                        std::to_string(i) + " but has " +
                                        std::to_string(c.points.size()) + " points");
      m.contacts.push_back(a);
    }
    for (const auto& gs : semantics->groupStates) {
      GroupStateDescription s = gs;
      s.name = prefix + "/" + gs.name;
      for (auto& [joint, values] : s.jointValues) joint = prefix + "/" + joint;
      m.groupStates.push_back(s);
    }
    for (const auto& w : semantics->warnings) m.warnings.push_back(w);
  }
  m.parts.push_back(std::move(part));
  return *this;
}

ModelBuilder& ModelBuilder::addOperationalFrame(const std::string& name,
                                                const std::string& parentFrame,
                                                const SE3& parentMframe) {
  ensureStarted();
  Model& m = *model_;
  const auto parent = m.findFrame(parentFrame);
  if (!parent)
    throw std::invalid_argument("operational frame '" + name + "': no parent frame named '" +
                                parentFrame + "'");
  if (m.frameByName.count(name))
    throw std::invalid_argument("operational frame '" + name + "': the name is already used");
  const Frame& pf = m.frames[*parent];
  Frame f;
  f.name = name;
  f.type = FrameType::Operational;
  f.parentJoint = pf.parentJoint;
  f.placement = pf.placement * parentMframe;
  f.part = pf.part;
  m.frames.push_back(f);
  m.frameByName[name] = static_cast<FrameIndex>(m.frames.size()) - 1;
  return *this;
}

std::shared_ptr<const Model> ModelBuilder::build() {
  ensureStarted();
  std::shared_ptr<const Model> out(std::move(model_));
  return out;
}

}  // namespace afford
