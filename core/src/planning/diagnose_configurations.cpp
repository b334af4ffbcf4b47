// The diagnostics of the initial and goal configurations: joint values and limits, collisions
// (an object resting on its support or held against the fingers tolerated) and support.
#include <algorithm>
#include <cmath>
#include <limits>

#include "afford/model/configuration.hpp"
#include "afford/model/kinematics.hpp"
#include "diagnoser.hpp"
#include "short_number.hpp"

namespace afford::diagnostics_detail {

// ----------------------------------------------------------------------------------------------
// Joint values

bool Diagnoser::checkJointValues() {
  initial_ = problem_.initial;
  if (initial_.size() != model_.nq)
    throw std::invalid_argument("diagnose: the problem's initial configuration has " +
                                std::to_string(initial_.size()) + " values, its model " +
                                std::to_string(model_.nq));
  goal_ = initial_;
  for (Moment m : {Moment::Initial, Moment::Goal}) {
    const auto& values = m == Moment::Initial ? cell_.initialJointValues : cell_.goalJointValues;
    for (const auto& [name, v] : values) {
      const auto bad = std::find_if(v.begin(), v.end(), [](double x) { return !std::isfinite(x); });
      if (bad != v.end()) {
        add(Severity::Error, "joint-value-not-finite",
            "the " + std::string(nameOf(m)) + " value of joint " + quoted(name) + " is " +
                shortNumber(*bad) + " (value " + std::to_string(bad - v.begin()) +
                "), not a finite number",
            {name}, "give " + quoted(name) + " a finite " + nameOf(m) + " value");
        continue;
      }
      const auto joint = model_.findJoint(name);
      if (!joint) {
        add(Severity::Error, "joint-value-invalid",
            "the " + std::string(nameOf(m)) + " configuration names joint " + quoted(name) +
                ", which the cell has not",
            {name}, "remove it or correct its name (names are prefixed, 'part/joint')");
        continue;
      }
      Vector scratch = m == Moment::Initial ? initial_ : goal_;
      try {
        setJointConfiguration(model_, *joint, v, scratch);
      } catch (const std::invalid_argument& e) {
        add(Severity::Error, "joint-value-invalid",
            std::string("the ") + nameOf(m) + " value of " + e.what(), {name},
            "give " + quoted(name) + " as many values as its layout takes");
        continue;
      }
      if (m == Moment::Goal) {
        goal_ = scratch;
        goalJoints_.push_back(*joint);
      }
    }
  }
  if (!initial_.allFinite()) {
    for (int i = 0; i < model_.nq; ++i)
      if (!std::isfinite(initial_[i])) {
        const std::string& joint = model_.joints[model_.jointOfQ[i]].name;
        add(Severity::Error, "joint-value-not-finite",
            "the problem's initial configuration has " + model_.describeQIndex(i) + " = " +
                shortNumber(initial_[i]),
            {joint}, "give " + quoted(joint) + " a finite initial value");
        break;
      }
    return false;
  }
  std::vector<JointIndex> all;
  for (JointIndex j = 1; j < static_cast<JointIndex>(model_.joints.size()); ++j) all.push_back(j);
  checkLimits(Moment::Initial, initial_, all);
  checkLimits(Moment::Goal, goal_, goalJoints_);
  for (JointIndex j : goalJoints_) {
    const Joint& joint = model_.joints[j];
    const Vector d = difference(model_, initial_, goal_).segment(joint.idxV, joint.nv);
    if (d.norm() > o_.placementTolerance) movingParts_.insert(joint.part);
  }
  return true;
}

void Diagnoser::checkLimits(Moment m, const Vector& q, const std::vector<JointIndex>& joints) {
  for (JointIndex j : joints) {
    const Joint& joint = model_.joints[j];
    for (int i = joint.idxQ; i < joint.idxQ + joint.nq; ++i) {
      const double lo = model_.lowerPositionLimit[i], hi = model_.upperPositionLimit[i];
      if (q[i] >= lo - o_.boundTolerance && q[i] <= hi + o_.boundTolerance) continue;
      const std::string what =
          joint.nq == 1 ? "joint " + quoted(joint.name) : model_.describeQIndex(i);
      const auto& overrides = cell_.task.jointLimits;
      const bool overridden = std::any_of(
          overrides.begin(), overrides.end(),
          [&](const JointLimitOverride& o) { return o.joint == joint.name && !o.lower.empty(); });
      add(Severity::Error, codeOf(m, "out-of-limits"),
          "the " + std::string(nameOf(m)) + " value of " + what + " is " + shortNumber(q[i]) +
              ", outside its limits [" + shortNumber(lo) + ", " + shortNumber(hi) + "]",
          {joint.name},
          "set " + quoted(joint.name) + " within [" + shortNumber(lo) + ", " + shortNumber(hi) +
              "] in the " + nameOf(m) + " configuration, or " +
              (overridden ? "widen the task's override of its limits (joint_limits)"
                          : "widen its limits in the model"));
      break;  // one finding per joint
    }
  }
}

// ----------------------------------------------------------------------------------------------
// What holds what at a configuration

SE3 Diagnoser::annotationPlacement(const Data& data, const std::string& link,
                                   const SE3& position) const {
  return framePlacement(model_, data, model_.frameIndex(link)) * position;
}

std::vector<GraspPair> Diagnoser::heldGrasps(const Data& data) const {
  std::vector<GraspPair> out;
  for (int g = 0; g < static_cast<int>(model_.grippers.size()); ++g) {
    const GripperAnnotation& gripper = model_.grippers[g];
    const SE3 oMg = annotationPlacement(data, gripper.link, gripper.position);
    for (int h = 0; h < static_cast<int>(model_.handles.size()); ++h) {
      const HandleAnnotation& handle = model_.handles[h];
      if (partOfLink(model_, handle.link) == partOfLink(model_, gripper.link)) continue;
      const Vector6 e =
          log6(annotationPlacement(data, handle.link, handle.position).inverse() * oMg);
      double norm = 0.0;
      for (int r = 0; r < 6; ++r)
        if (handle.mask[r]) norm = std::max(norm, std::abs(e[r]));
      if (norm <= o_.placementTolerance) out.push_back({g, h});
    }
  }
  return out;
}

std::set<FrameIndex> Diagnoser::fingersOn(int object, const std::vector<GraspPair>& held) const {
  std::set<FrameIndex> out;
  for (const GraspPair& g : held) {
    if (partOfLink(model_, model_.handles[g.handle].link) != object) continue;
    const GripperAnnotation& gripper = model_.grippers[g.gripper];
    out.insert(model_.frameIndex(gripper.link));
    for (const std::string& l : gripper.disabledCollisionLinks)
      if (const auto f = model_.findFrame(l)) out.insert(*f);
  }
  return out;
}

// ----------------------------------------------------------------------------------------------
// Collisions

void Diagnoser::checkCollisions(Moment m, const Vector& q) {
  CollisionData cdata(collision_);
  Data data(model_);
  CollisionRequest request;
  request.stopAtFirstCollision = false;
  request.enableContact = true;
  request.validateConfiguration = false;
  CollisionResult result;
  if (!checkCollision(collision_, cdata, model_, data, q, request, result)) return;
  const std::vector<GraspPair> held = heldGrasps(data);
  const std::vector<WorldContactPolygon> polygons = worldContactPolygons(model_, data);
  // In the goal, robots whose joints the goal leaves free will be elsewhere.
  std::vector<char> freeRobot(model_.parts.size(), 0);
  if (m == Moment::Goal) {
    for (std::size_t p = 0; p < model_.parts.size(); ++p)
      freeRobot[p] = model_.parts[p].kind == PartKind::Robot;
    for (JointIndex j : goalJoints_) freeRobot[model_.joints[j].part] = 0;
  }
  std::set<std::pair<FrameIndex, FrameIndex>> reported;
  for (const CollisionContact& c : result.contacts) {
    const int p1 = model_.frames[c.body1].part, p2 = model_.frames[c.body2].part;
    if (freeRobot[p1] || freeRobot[p2]) continue;
    if (tolerated(c, p1, p2, held, polygons)) continue;
    if (!reported.insert({c.body1, c.body2}).second) continue;
    const std::string what =
        c.withinMarginOnly ? "are closer (" + shortNumber(c.distance) +
                                 " m) than their security margin (" + shortNumber(c.margin) + " m)"
                           : "collide (penetration " + shortNumber(c.penetrationDepth) + " m)";
    add(Severity::Error, codeOf(m, "collision"),
        "in the " + std::string(nameOf(m)) + " configuration " + quoted(c.bodyName1) + " and " +
            quoted(c.bodyName2) + " " + what,
        {c.bodyName1, c.bodyName2, model_.parts[p1].prefix, model_.parts[p2].prefix},
        collisionFix(m, p1, p2));
  }
}

bool Diagnoser::tolerated(const CollisionContact& c, int p1, int p2,
                          const std::vector<GraspPair>& held,
                          const std::vector<WorldContactPolygon>& polygons) const {
  for (const auto& [part, other] : {std::pair(p1, c.body2), std::pair(p2, c.body1)}) {
    if (model_.parts[part].kind != PartKind::Object) continue;
    if (fingersOn(part, held).count(other)) return true;
    if (!c.withinMarginOnly && c.penetrationDepth <= o_.restingDepth &&
        partRests(model_, polygons, part, other, o_.placementTolerance, o_.placementTolerance))
      return true;
  }
  return false;
}

std::string Diagnoser::collisionFix(Moment m, int p1, int p2) const {
  const Part &a = model_.parts[p1], &b = model_.parts[p2];
  if (p1 == p2)
    return "change the " + std::string(nameOf(m)) + " joint values of " + quoted(a.prefix) +
           ", or disable the pair in its SRDF if these links always touch";
  const Part& moved = a.kind == PartKind::Object ? a : b;
  if (moved.kind == PartKind::Object)
    return m == Moment::Initial
               ? "move " + quoted(moved.prefix) +
                     " so that it rests on a support without penetrating it (its root joint "
                     "in the initial configuration)"
               : "choose a goal pose of " + quoted(moved.prefix) + " clear of " +
                     quoted(moved.prefix == a.prefix ? b.prefix : a.prefix);
  return "change the initial joint values of the robot (" + quoted(a.prefix) + " / " +
         quoted(b.prefix) + ") so that they are apart";
}

// ----------------------------------------------------------------------------------------------
// Support: held, resting, floating or unstable

bool Diagnoser::taskHolds(Moment m, int p) const {
  const auto& grasps = m == Moment::Initial ? cell_.task.initialGrasps : cell_.task.goalGrasps;
  return std::any_of(grasps.begin(), grasps.end(), [&](const HeldHandle& g) {
    const auto h = std::find_if(model_.handles.begin(), model_.handles.end(),
                                [&](const auto& a) { return a.name == g.handle; });
    return h != model_.handles.end() && partOfLink(model_, h->link) == p;
  });
}

void Diagnoser::checkSupport(Moment m, const Vector& q) {
  Data data(model_);
  forwardKinematics(model_, data, q);
  const std::vector<GraspPair> held = heldGrasps(data);
  const std::vector<WorldContactPolygon> polygons = worldContactPolygons(model_, data);
  for (int p = 0; p < static_cast<int>(model_.parts.size()); ++p) {
    const Part& part = model_.parts[p];
    if (part.kind != PartKind::Object || !hasFreeRoot(part)) continue;
    // In the goal only objects the goal moves: the others are where they start.
    if (m == Moment::Goal && !movingParts_.count(p)) continue;
    if (taskHolds(m, p)) continue;  // held by the task's state, not resting
    if (std::any_of(held.begin(), held.end(), [&](const GraspPair& g) {
          return partOfLink(model_, model_.handles[g.handle].link) == p;
        }))
      continue;
    if (partRests(model_, polygons, p, -1, o_.placementTolerance, o_.placementTolerance)) continue;
    unsupported_[static_cast<int>(m)].insert(p);
    reportUnsupported(m, p, polygons);
  }
}

void Diagnoser::reportUnsupported(Moment m, int p,
                                  const std::vector<WorldContactPolygon>& polygons) {
  const std::string& prefix = model_.parts[p].prefix;
  const std::string where = "in the " + std::string(nameOf(m)) + " configuration";
  const std::string poseFix = m == Moment::Initial
                                  ? "set the initial pose of " + quoted(prefix) +
                                        " (its root joint) so that a contact face of it lies "
                                        "flat on a support, or so that a gripper holds it"
                                  : "set the goal pose of " + quoted(prefix) +
                                        " so that a contact face of it lies flat on a support, "
                                        "its centre inside the support";
  const WorldContactPolygon *bestObject = nullptr, *bestSupport = nullptr;
  PolygonSeat best;
  double bestScore = std::numeric_limits<double>::infinity();
  for (const WorldContactPolygon& a : polygons) {
    if (a.part != p) continue;
    for (const WorldContactPolygon& s : polygons) {
      if (!isSupportFor(model_, s, p)) continue;
      const PolygonSeat seat = seatOf(a, s);
      // How far from resting: height, outside distance and tilt (1 + cos, ~ angle²/2).
      const double score =
          std::abs(seat.height) + std::max(seat.outside, 0.0) + 1.0 + seat.alignment;
      if (score < bestScore) bestScore = score, best = seat, bestObject = &a, bestSupport = &s;
    }
  }
  if (!bestObject) {
    const bool ownContact = std::any_of(polygons.begin(), polygons.end(),
                                        [&](const WorldContactPolygon& c) { return c.part == p; });
    add(Severity::Error, codeOf(m, "floating"),
        quoted(prefix) + " is held by no gripper " + where + " and cannot rest anywhere: " +
            (ownContact ? "the cell has no support surface for it" : "it has no contact surface"),
        {prefix},
        ownContact
            ? "annotate a contact surface on the support it stands on (e.g. the table)"
            : "annotate a contact surface on " + quoted(prefix) + " (the face it stands on)");
    return;
  }
  // In the air: every vertex of the best contact polygon above the support's plane.
  double lowest = std::numeric_limits<double>::infinity();
  for (const Vector3& v : bestObject->vertices)
    lowest = std::min(lowest, bestSupport->normal.dot(v - bestSupport->centroid));
  const std::vector<std::string> subjects = {prefix, bestObject->contact, bestSupport->contact};
  const std::string contact = "its contact " + quoted(bestObject->contact);
  if (lowest > o_.placementTolerance) {
    std::string message = quoted(prefix) + " is held by no gripper and rests on no support " +
                          where + ": " + contact + " is " + shortNumber(best.height) + " m above " +
                          quoted(bestSupport->contact);
    if (best.outside > o_.placementTolerance)
      message += " and " + shortNumber(best.outside) + " m beside it";
    add(Severity::Error, codeOf(m, "floating"), message, subjects, poseFix);
    return;
  }
  std::vector<std::string> why;
  const double tilt = std::acos(std::clamp(-best.alignment, -1.0, 1.0));
  if (tilt > o_.placementTolerance)
    why.push_back("tilted by " + shortNumber(tilt * 180.0 / M_PI) + " deg");
  if (best.height < -o_.placementTolerance)
    why.push_back("its centre " + shortNumber(-best.height) + " m below its surface");
  else if (best.height > o_.placementTolerance)
    why.push_back("its centre " + shortNumber(best.height) + " m above its surface");
  if (best.outside > o_.placementTolerance)
    why.push_back("its centre " + shortNumber(best.outside) + " m outside its edge");
  std::string reasons;
  for (std::size_t k = 0; k < why.size(); ++k)
    reasons += (k == 0 ? "" : k + 1 == why.size() ? " and " : ", ") + why[k];
  add(Severity::Error, codeOf(m, "unstable"),
      quoted(prefix) + " does not rest stably " + where + ": " + contact + " touches " +
          quoted(bestSupport->contact) + " but is " + reasons,
      subjects, poseFix);
}

}  // namespace afford::diagnostics_detail
