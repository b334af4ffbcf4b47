#include "afford/planning/diagnostics.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <map>
#include <random>
#include <set>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "afford/collision/collision.hpp"
#include "afford/constraints/constraint.hpp"
#include "afford/constraints/solver.hpp"
#include "afford/graph/factory.hpp"
#include "afford/graph/graph.hpp"
#include "afford/model/configuration.hpp"
#include "afford/model/contact_polygons.hpp"
#include "afford/model/kinematics.hpp"
#include "short_number.hpp"

namespace afford {

const char* toString(Severity severity) {
  switch (severity) {
    case Severity::Error:
      return "error";
    case Severity::Warning:
      return "warning";
    case Severity::Info:
      return "info";
  }
  return "?";
}

std::string toString(const Diagnostic& d) {
  std::string out = std::string(toString(d.severity)) + " " + d.code + ": " + d.message;
  if (!d.subjects.empty()) {
    out += " [";
    for (std::size_t k = 0; k < d.subjects.size(); ++k) out += (k ? ", " : "") + d.subjects[k];
    out += "]";
  }
  if (!d.fix.empty()) out += " (fix: " + d.fix + ")";
  return out;
}

bool CellDiagnosis::hasErrors() const {
  return std::any_of(diagnostics.begin(), diagnostics.end(),
                     [](const Diagnostic& d) { return d.severity == Severity::Error; });
}

namespace {

std::string quoted(const std::string& name) {
  return "'" + name + "'";
}

std::string joinQuoted(const std::vector<std::string>& names) {
  std::string out;
  for (std::size_t k = 0; k < names.size(); ++k) out += (k ? ", " : "") + quoted(names[k]);
  return out;
}

int partOfLink(const Model& model, const std::string& link) {
  return model.frames[model.frameIndex(link)].part;
}

bool hasFreeRoot(const Part& part) {
  return part.rootJoint == JointType::Floating || part.rootJoint == JointType::Planar;
}

/// The two configurations the checks look at.
enum class Moment { Initial, Goal };
const char* nameOf(Moment m) {
  return m == Moment::Initial ? "initial" : "goal";
}
/// "initial-collision", "goal-floating", ...
std::string codeOf(Moment m, const char* what) {
  return std::string(nameOf(m)) + "-" + what;
}

class Diagnoser {
 public:
  Diagnoser(const CellDescription& cell, const Problem& problem, const DiagnosticOptions& options)
      : cell_(cell),
        problem_(problem),
        model_(*problem.model),
        graph_(*problem.graph),
        collision_(*problem.collision),
        o_(options),
        rules_(cell.graphRules) {}

  std::vector<Diagnostic> run() {
    const bool configurationsValid = checkJointValues();
    if (configurationsValid) {
      checkCollisions(Moment::Initial, initial_);
      if (!goalJoints_.empty()) checkCollisions(Moment::Goal, goal_);
      checkSupport(Moment::Initial, initial_);
      if (!goalJoints_.empty()) checkSupport(Moment::Goal, goal_);
    }
    checkRules();
    checkGripperFrames();
    if (configurationsValid) {
      checkGraph();
      if (o_.checkReachability) checkReachability();
    }
    return std::move(out_);
  }

 private:
  void add(Severity severity, std::string code, std::string message,
           std::vector<std::string> subjects, std::string fix) {
    out_.push_back(
        {severity, std::move(code), std::move(message), std::move(subjects), std::move(fix)});
  }

  // -------------------------------------------------------------------------------------------
  // Joint values

  /// Reports non-finite and malformed values of the description, builds the goal
  /// configuration and checks both against the joint limits. Returns false when
  /// Problem::initial itself is unusable (the configuration checks are then skipped).
  bool checkJointValues() {
    initial_ = problem_.initial;
    if (initial_.size() != model_.nq)
      throw std::invalid_argument("diagnose: the problem's initial configuration has " +
                                  std::to_string(initial_.size()) + " values, its model " +
                                  std::to_string(model_.nq));
    goal_ = initial_;
    for (Moment m : {Moment::Initial, Moment::Goal}) {
      const auto& values = m == Moment::Initial ? cell_.initialJointValues : cell_.goalJointValues;
      for (const auto& [name, v] : values) {
        const auto bad =
            std::find_if(v.begin(), v.end(), [](double x) { return !std::isfinite(x); });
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

  void checkLimits(Moment m, const Vector& q, const std::vector<JointIndex>& joints) {
    for (JointIndex j : joints) {
      const Joint& joint = model_.joints[j];
      for (int i = joint.idxQ; i < joint.idxQ + joint.nq; ++i) {
        const double lo = model_.lowerPositionLimit[i], hi = model_.upperPositionLimit[i];
        if (q[i] >= lo - o_.boundTolerance && q[i] <= hi + o_.boundTolerance) continue;
        const std::string what =
            joint.nq == 1 ? "joint " + quoted(joint.name) : model_.describeQIndex(i);
        add(Severity::Error, codeOf(m, "out-of-limits"),
            "the " + std::string(nameOf(m)) + " value of " + what + " is " + shortNumber(q[i]) +
                ", outside its limits [" + shortNumber(lo) + ", " + shortNumber(hi) + "]",
            {joint.name},
            "set " + quoted(joint.name) + " within [" + shortNumber(lo) + ", " + shortNumber(hi) +
                "] in the " + nameOf(m) + " configuration, or widen its limits in the model");
        break;  // one finding per joint
      }
    }
  }

  // -------------------------------------------------------------------------------------------
  // What holds what at a configuration

  SE3 annotationPlacement(const Data& data, const std::string& link, const SE3& position) const {
    return framePlacement(model_, data, model_.frameIndex(link)) * position;
  }

  /// The (gripper, handle) pairs whose frames coincide on the handle's constrained DoF.
  /// Requires forwardKinematics.
  std::vector<GraspPair> heldGrasps(const Data& data) const {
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

  /// Bodies allowed to touch part `object` because a gripper holds it: the gripper's link and
  /// its disabledCollisionLinks (the fingers).
  std::set<FrameIndex> fingersOn(int object, const std::vector<GraspPair>& held) const {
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

  // -------------------------------------------------------------------------------------------
  // Collisions

  void checkCollisions(Moment m, const Vector& q) {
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
          c.withinMarginOnly
              ? "are closer (" + shortNumber(c.distance) + " m) than their security margin (" +
                    shortNumber(c.margin) + " m)"
              : "collide (penetration " + shortNumber(c.penetrationDepth) + " m)";
      add(Severity::Error, codeOf(m, "collision"),
          "in the " + std::string(nameOf(m)) + " configuration " + quoted(c.bodyName1) + " and " +
              quoted(c.bodyName2) + " " + what,
          {c.bodyName1, c.bodyName2, model_.parts[p1].prefix, model_.parts[p2].prefix},
          collisionFix(m, p1, p2));
    }
  }

  /// An object resting on the body it touches (shallow), or a held object against its
  /// gripper's fingers (any depth: fingers close on it).
  bool tolerated(const CollisionContact& c, int p1, int p2, const std::vector<GraspPair>& held,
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

  std::string collisionFix(Moment m, int p1, int p2) const {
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

  // -------------------------------------------------------------------------------------------
  // Support: held, resting, floating or unstable

  /// Whether the task's initial or goal state (TaskModel::initialGrasps / goalGrasps) has a
  /// gripper on a handle of part p.
  bool taskHolds(Moment m, int p) const {
    const auto& grasps = m == Moment::Initial ? cell_.task.initialGrasps : cell_.task.goalGrasps;
    return std::any_of(grasps.begin(), grasps.end(), [&](const HeldHandle& g) {
      const auto h = std::find_if(model_.handles.begin(), model_.handles.end(),
                                  [&](const auto& a) { return a.name == g.handle; });
      return h != model_.handles.end() && partOfLink(model_, h->link) == p;
    });
  }

  void checkSupport(Moment m, const Vector& q) {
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
      if (partRests(model_, polygons, p, -1, o_.placementTolerance, o_.placementTolerance))
        continue;
      unsupported_[static_cast<int>(m)].insert(p);
      reportUnsupported(m, p, polygons);
    }
  }

  void reportUnsupported(Moment m, int p, const std::vector<WorldContactPolygon>& polygons) {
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
      const bool ownContact =
          std::any_of(polygons.begin(), polygons.end(),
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
                            where + ": " + contact + " is " + shortNumber(best.height) +
                            " m above " + quoted(bestSupport->contact);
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

  // -------------------------------------------------------------------------------------------
  // Annotations and rules

  bool mayGrasp(int g, int h) const {
    return partOfLink(model_, model_.grippers[g].link) !=
               partOfLink(model_, model_.handles[h].link) &&
           rules_.allows(model_.grippers[g].name, model_.handles[h].name);
  }

  void checkRules() {
    const int ng = static_cast<int>(model_.grippers.size());
    const int nh = static_cast<int>(model_.handles.size());
    for (int h = 0; h < nh; ++h) {
      const std::string& handle = model_.handles[h].name;
      std::set<int> forbidding;
      bool allowed = false, candidate = false;
      for (int g = 0; g < ng; ++g) {
        if (partOfLink(model_, model_.grippers[g].link) ==
            partOfLink(model_, model_.handles[h].link))
          continue;
        candidate = true;
        if (mayGrasp(g, h)) {
          allowed = true;
          break;
        }
        forbidding.insert(rules_.decidingRule(model_.grippers[g].name, handle));
      }
      if (allowed) continue;
      std::vector<std::string> subjects = {handle};
      std::string because = "the cell has no gripper";
      if (candidate) {
        because = "forbidden by ";
        for (int r : forbidding) {
          because += (subjects.size() > 1 ? ", " : "") + ruleName(r);
          subjects.push_back(ruleName(r));
        }
      }
      add(Severity::Warning, "handle-not-graspable",
          "no gripper may grasp handle " + quoted(handle) + ": " + because, subjects,
          candidate ? "allow a gripper to grasp it (a graph rule with allow: true before the "
                      "forbidding one), or remove the handle"
                    : "add a robot with a gripper annotation");
    }
    for (int g = 0; g < ng; ++g) {
      bool any = false, candidate = false;
      for (int h = 0; h < nh && !any; ++h) {
        candidate = candidate || partOfLink(model_, model_.grippers[g].link) !=
                                     partOfLink(model_, model_.handles[h].link);
        any = mayGrasp(g, h);
      }
      if (any) continue;
      const std::string& gripper = model_.grippers[g].name;
      add(Severity::Warning, "gripper-grasps-nothing",
          "gripper " + quoted(gripper) + " may grasp no handle: " +
              (candidate ? "the graph rules forbid every handle for it"
                         : "the cell has no handle it could hold"),
          {gripper},
          candidate ? "allow it some handles (graph rules), or remove the gripper annotation"
                    : "annotate handles on the objects to manipulate");
    }
    for (std::size_t r = 0; r < rules_.size(); ++r) {
      const bool grippers =
          std::any_of(model_.grippers.begin(), model_.grippers.end(),
                      [&](const auto& g) { return rules_.matchesGripper(r, g.name); });
      const bool handles =
          std::any_of(model_.handles.begin(), model_.handles.end(),
                      [&](const auto& h) { return rules_.matchesHandle(r, h.name); });
      if (grippers && handles) continue;
      const GraphRule& rule = cell_.graphRules[r];
      add(Severity::Warning, "rule-matches-nothing",
          ruleName(static_cast<int>(r)) + " ('" + rule.grippers + "', '" + rule.handles +
              "'): its " + (grippers ? "handle" : "gripper") + " pattern matches no " +
              (grippers ? "handle" : "gripper") + " of the cell, so it decides nothing",
          {ruleName(static_cast<int>(r))},
          "correct the pattern (a full match on prefixed names, e.g. 'box/.*'), or remove the "
          "rule");
    }
  }

  static std::string ruleName(int r) { return "rule " + std::to_string(r); }

  // -------------------------------------------------------------------------------------------
  // The constraint graph

  /// States reachable from `from` along transitions (reverse: states that reach `from`).
  std::vector<char> reachable(const std::vector<StateIndex>& from, bool reverse) const {
    const std::size_t n = graph_.states().size();
    std::vector<std::vector<StateIndex>> next(n);
    for (const Transition& t : graph_.transitions())
      reverse ? next[t.to].push_back(t.from) : next[t.from].push_back(t.to);
    std::vector<char> seen(n, 0);
    std::deque<StateIndex> queue;
    for (StateIndex s : from)
      if (!seen[s]) seen[s] = 1, queue.push_back(s);
    while (!queue.empty()) {
      const StateIndex s = queue.front();
      queue.pop_front();
      for (StateIndex t : next[s])
        if (!seen[t]) seen[t] = 1, queue.push_back(t);
    }
    return seen;
  }

  void checkGraph() {
    const auto start = graph_.stateOf(initial_, o_.placementTolerance, false);
    if (!start) {
      add(Severity::Error, "initial-state-unknown",
          "the initial configuration is in no state of the constraint graph: some object is "
          "neither resting on a support (placement) nor held, or a locked joint is off",
          {}, "fix the placement and collision findings of the initial configuration");
      return;
    }
    if (cell_.goalJointValues.empty()) return;
    std::vector<StateIndex> targets = problem_.goalStates;  // a goal state the task names
    if (targets.empty())
      for (StateIndex s = 0; s < static_cast<StateIndex>(graph_.states().size()); ++s)
        if (!graph_.state(s).isWaypoint() && graph_.contains(s, goal_, o_.placementTolerance))
          targets.push_back(s);
    const bool goalInState = !targets.empty();
    if (!goalInState)  // the goal pose is reported above; aim at any grasp-free state
      for (StateIndex s = 0; s < static_cast<StateIndex>(graph_.states().size()); ++s) {
        const State& state = graph_.state(s);
        if (!state.isWaypoint() && state.numberOfGrasps() == 0) targets.push_back(s);
      }
    const std::vector<char> forward = reachable({*start}, false);
    const std::vector<char> backward = reachable(targets, true);
    std::vector<std::string> targetNames;
    for (StateIndex s : targets) targetNames.push_back(graph_.state(s).name);
    const std::string& startName = graph_.state(*start).name;
    if (std::none_of(targets.begin(), targets.end(), [&](StateIndex s) { return forward[s]; })) {
      std::vector<std::string> subjects = {startName};
      subjects.insert(subjects.end(), targetNames.begin(), targetNames.end());
      add(Severity::Error, "goal-state-unreachable",
          "no sequence of transitions of the constraint graph leads from the initial state " +
              quoted(startName) + " to " +
              (goalInState ? "a state of the goal (" : "a grasp-free state (") +
              joinQuoted(targetNames) + ")",
          subjects, "allow the grasps the task needs (graph rules), or change the goal");
      return;
    }
    for (int p : movingParts_) {
      if (model_.parts[p].kind != PartKind::Object) continue;
      bool grasped = false;
      for (StateIndex s = 0; s < static_cast<StateIndex>(graph_.states().size()) && !grasped; ++s) {
        if (!forward[s] || !backward[s]) continue;
        for (int h : graph_.state(s).assignment)
          if (h >= 0 && partOfLink(model_, model_.handles[h].link) == p) grasped = true;
      }
      if (!grasped) reportCannotMove(p);
    }
  }

  void reportCannotMove(int p) {
    const std::string& prefix = model_.parts[p].prefix;
    std::vector<std::string> handles;
    bool anyAllowed = false;
    for (int h = 0; h < static_cast<int>(model_.handles.size()); ++h) {
      if (partOfLink(model_, model_.handles[h].link) != p) continue;
      handles.push_back(model_.handles[h].name);
      for (int g = 0; g < static_cast<int>(model_.grippers.size()); ++g)
        anyAllowed = anyAllowed || mayGrasp(g, h);
    }
    std::string why =
        handles.empty() ? "it has no handle"
        : anyAllowed
            ? "the states grasping it are not on a path from the initial state to "
              "the goal"
            : "the graph rules forbid every grasp of its handles (" + joinQuoted(handles) + ")";
    std::vector<std::string> subjects = {prefix};
    subjects.insert(subjects.end(), handles.begin(), handles.end());
    add(Severity::Error, "object-cannot-move",
        quoted(prefix) +
            " must move to its goal but no path of the constraint graph grasps it: " + why,
        subjects,
        handles.empty() ? "annotate a handle on " + quoted(prefix)
                        : "allow a gripper to grasp one of its handles (graph rules)");
  }

  // -------------------------------------------------------------------------------------------
  // Reachability

  /// Whether gripper g can hold handle h with the object where q0 has it: Newton on the
  /// grasp (the object's own joints locked) from q0 and from random configurations of the
  /// joints carrying the gripper; a solution must be within bounds and collision-free for
  /// every pair involving the gripper's robot but the object against the fingers.
  bool reaches(Moment m, int g, int h, const Vector& q0, std::uint64_t seed, int samples) const {
    const GripperAnnotation& gripper = model_.grippers[g];
    const HandleAnnotation& handle = model_.handles[h];
    const int object = partOfLink(model_, handle.link);
    const int robot = partOfLink(model_, gripper.link);
    ConstraintSet constraints = grasp(model_, gripper.name, handle.name, true);
    for (JointIndex j : model_.parts[object].joints)
      if (model_.joints[j].nq > 0) constraints.merge(lockedJoint(model_, model_.joints[j].name));
    SolverOptions so = problem_.projection;
    so.maxIterations = o_.reachabilityIterations;
    Solver solver(problem_.model, constraints, so);
    solver.setRightHandSideFromConfiguration(q0);
    SolverData sdata(solver);

    // The joints that move the gripper: those of its robot that support the gripper's link.
    const JointIndex tip = model_.frames[model_.frameIndex(gripper.link)].parentJoint;
    std::vector<JointIndex> chain;
    for (JointIndex j : model_.parts[robot].joints)
      if (model_.supports(j, tip) && model_.joints[j].nq > 0) chain.push_back(j);
    if (beyondReach(chain, gripper, handle, q0)) return false;

    std::vector<char> ignored(collision_.activePairs().size(), 0);
    std::set<FrameIndex> fingers = {model_.frameIndex(gripper.link)};
    for (const std::string& l : gripper.disabledCollisionLinks)
      if (const auto f = model_.findFrame(l)) fingers.insert(*f);
    for (std::size_t k = 0; k < ignored.size(); ++k) {
      const CollisionPair& pair = collision_.activePairs()[k];
      const int p1 = model_.frames[pair.body1].part, p2 = model_.frames[pair.body2].part;
      // Pairs without the robot are the same as in the initial configuration (checked there).
      const bool withRobot = p1 == robot || p2 == robot;
      const bool objectOnFingers = (p1 == object && fingers.count(pair.body2)) ||
                                   (p2 == object && fingers.count(pair.body1));
      // When the object is released at its goal, the other objects that move may be anywhere
      // (the cube above it in a tower comes later): only the still ones count.
      const bool otherMoving =
          m == Moment::Goal && ((p1 != object && p1 != robot && movingParts_.count(p1)) ||
                                (p2 != object && p2 != robot && movingParts_.count(p2)));
      ignored[k] = !withRobot || objectOnFingers || otherMoving;
    }
    CollisionData cdata(collision_);
    Data data(model_);
    CollisionRequest request;
    request.validateConfiguration = false;
    request.ignoredPairs = &ignored;
    CollisionResult result;

    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    for (int start = 0; start <= samples; ++start) {
      Vector q = q0;
      if (start > 0) randomize(chain, q, rng, unit);
      if (!solver.solve(sdata, q).converged()) continue;
      if (!withinBounds(model_, q, o_.boundTolerance)) continue;
      if (!checkCollision(collision_, cdata, model_, data, q, request, result)) return true;
    }
    return false;
  }

  /// Whether the handle is farther from the first joint of `chain` than the chain can
  /// stretch: the sum of the distances between consecutive joint origins and to the gripper
  /// (at q0; revolute joints keep them), plus the range of prismatic joints. No bound for
  /// chains with a planar or floating joint (a mobile base). Saves the Newton starts on
  /// handles far out of reach.
  bool beyondReach(const std::vector<JointIndex>& chain, const GripperAnnotation& gripper,
                   const HandleAnnotation& handle, const Vector& q0) const {
    if (chain.empty()) return false;
    Data data(model_);
    forwardKinematics(model_, data, q0);
    double reach = 0.0;
    for (std::size_t k = 0; k < chain.size(); ++k) {
      const Joint& joint = model_.joints[chain[k]];
      if (joint.type == JointType::Planar || joint.type == JointType::Floating) return false;
      if (joint.type == JointType::Prismatic)
        reach += std::max(std::abs(model_.lowerPositionLimit[joint.idxQ]),
                          std::abs(model_.upperPositionLimit[joint.idxQ]));
      const Vector3 next = k + 1 < chain.size()
                               ? data.oMi[chain[k + 1]].t
                               : annotationPlacement(data, gripper.link, gripper.position).t;
      reach += (next - data.oMi[chain[k]].t).norm();
    }
    const Vector3 target = annotationPlacement(data, handle.link, handle.position).t;
    if (!std::isfinite(reach)) return false;  // an unbounded prismatic joint
    return (target - data.oMi[chain.front()].t).norm() > reach + o_.placementTolerance;
  }

  void randomize(const std::vector<JointIndex>& joints, Vector& q, std::mt19937_64& rng,
                 std::uniform_real_distribution<double>& unit) const {
    for (JointIndex j : joints) {
      const Joint& joint = model_.joints[j];
      if (joint.type == JointType::Continuous) {
        const double a = 2.0 * M_PI * unit(rng);
        q[joint.idxQ] = std::cos(a);
        q[joint.idxQ + 1] = std::sin(a);
      } else if (joint.nq == 1) {
        const double lo = model_.lowerPositionLimit[joint.idxQ];
        const double hi = model_.upperPositionLimit[joint.idxQ];
        // Unbounded 1-DoF joints keep their value: there is no range to sample.
        if (std::isfinite(lo) && std::isfinite(hi)) q[joint.idxQ] = lo + (hi - lo) * unit(rng);
      }
    }
  }

  // A gripper approaches along its frame's x-axis (HPP's convention), out between its fingers,
  // away from the link that carries it: an x-axis pointing back from the frame's origin
  // towards the link's origin (by more than 60 degrees) is a frame turned the wrong way, and
  // no handle can be approached with it.
  bool pointsBack(const GripperAnnotation& g) const {
    const Vector3 out = g.position.t;
    if (out.norm() < 0.01) return false;  // at the link origin: no direction to compare with
    return g.position.R.col(0).dot(out.normalized()) < -0.5;
  }

  static constexpr const char* kReversedFix =
      "the gripper frame points away (gripper-frame-reversed): turn it so that its x-axis "
      "points out of the hand, then diagnose again";

  void checkGripperFrames() {
    for (const GripperAnnotation& g : model_.grippers) {
      if (model_.parts[partOfLink(model_, g.link)].kind != PartKind::Robot || !pointsBack(g))
        continue;
      add(Severity::Warning, "gripper-frame-reversed",
          "the frame of gripper " + quoted(g.name) +
              " points away from where it grasps: its x-axis (the approach direction) goes back "
              "into " +
              quoted(g.link) + " instead of out between the fingers",
          {g.name, g.link},
          "turn the gripper frame so that its x-axis points out of the hand (e.g. yaw 180 "
          "degrees), in the Inspector or the SRDF <gripper> position; y is the closing "
          "direction");
    }
  }

  void checkReachability() {
    for (int p = 0; p < static_cast<int>(model_.parts.size()); ++p) {
      if (model_.parts[p].kind != PartKind::Object) continue;
      for (Moment m : {Moment::Initial, Moment::Goal}) {
        if (m == Moment::Goal && !movingParts_.count(p)) continue;
        // The goal state holds it: goal generation puts a gripper on it, no handle to reach.
        if (m == Moment::Goal && taskHolds(m, p)) continue;
        // An object that does not rest there gets its placement finding, not this one.
        if (unsupported_[static_cast<int>(m)].count(p)) continue;
        checkObjectReachability(m, p);
      }
    }
  }

  /// The handles of part p some allowed robot gripper reaches (`reached`) or none does
  /// (`missed`), with `samples` random starts per (handle, gripper); handles no robot gripper
  /// may grasp are in neither. `grippers`: the grippers tried.
  void sortHandles(Moment m, int p, int samples, std::vector<std::string>& reached,
                   std::vector<std::string>& missed, std::set<std::string>& grippers) const {
    reached.clear();
    missed.clear();
    const Vector& q = m == Moment::Initial ? initial_ : goal_;
    for (int h = 0; h < static_cast<int>(model_.handles.size()); ++h) {
      if (partOfLink(model_, model_.handles[h].link) != p) continue;
      bool tried = false, ok = false;
      for (int g = 0; g < static_cast<int>(model_.grippers.size()) && !ok; ++g) {
        const int robot = partOfLink(model_, model_.grippers[g].link);
        if (model_.parts[robot].kind != PartKind::Robot || !mayGrasp(g, h)) continue;
        tried = true;
        grippers.insert(model_.grippers[g].name);
        const std::uint64_t seed =
            o_.seed + 1000003ull * static_cast<std::uint64_t>(m == Moment::Goal) +
            7919ull * static_cast<std::uint64_t>(h) + static_cast<std::uint64_t>(g);
        ok = reaches(m, g, h, q, seed, samples);
      }
      if (tried) (ok ? reached : missed).push_back(model_.handles[h].name);
    }
  }

  void checkObjectReachability(Moment m, int p) {
    std::vector<std::string> reached, missed;
    std::set<std::string> grippersTried;
    int samples = o_.reachabilitySamples;
    sortHandles(m, p, samples, reached, missed, grippersTried);
    // Sampling can miss a narrow set of solutions: before calling an object unreachable (an
    // Error refuses the solve), look again with the larger budget.
    if (reached.empty() && !missed.empty() &&
        o_.reachabilityConfirmationSamples > o_.reachabilitySamples) {
      samples = o_.reachabilityConfirmationSamples;
      sortHandles(m, p, samples, reached, missed, grippersTried);
    }
    if (missed.empty()) return;
    const std::string& prefix = model_.parts[p].prefix;
    const std::vector<std::string> grippers(grippersTried.begin(), grippersTried.end());
    const std::string pose = "with " + quoted(prefix) + " at its " + nameOf(m) + " pose";
    const std::string tries = std::to_string(samples + 1) + " starts per gripper";
    const std::string code =
        m == Moment::Initial ? "handle-unreachable" : "goal-handle-unreachable";
    // When every gripper tried is turned the wrong way, that is what to fix, not the pose.
    bool allReversed = !grippers.empty();
    for (const std::string& name : grippers)
      for (const GripperAnnotation& g : model_.grippers)
        if (g.name == name) allReversed = allReversed && pointsBack(g);
    if (!reached.empty()) {
      for (const std::string& handle : missed)
        add(Severity::Info, code,
            "no gripper (" + joinQuoted(grippers) + ") reaches handle " + quoted(handle) +
                " collision-free " + pose + " (" + tries + "); " + quoted(prefix) +
                " has reachable handles (" + joinQuoted(reached) + ")",
            {handle, prefix},
            allReversed ? std::string(kReversedFix)
                        : "none needed; to save planning time, forbid this handle with a graph "
                          "rule");
      return;
    }
    const bool needed = movingParts_.count(p) > 0;
    std::vector<std::string> subjects = {prefix};
    subjects.insert(subjects.end(), missed.begin(), missed.end());
    subjects.insert(subjects.end(), grippers.begin(), grippers.end());
    add(needed ? Severity::Error : Severity::Warning, code,
        "no gripper (" + joinQuoted(grippers) + ") reaches any handle of " + quoted(prefix) +
            " collision-free " + pose + " (" + joinQuoted(missed) + "; " + tries + ")" +
            (needed ? ", so it cannot be " +
                          std::string(m == Moment::Initial ? "picked" : "placed there")
                    : ""),
        subjects,
        allReversed ? std::string(kReversedFix)
        : m == Moment::Initial
            ? "move " + quoted(prefix) +
                  " within reach of a robot, or annotate a "
                  "handle the gripper can approach"
            : "choose a goal pose of " + quoted(prefix) + " within reach of a robot");
  }

  const CellDescription& cell_;
  const Problem& problem_;
  const Model& model_;
  const Graph& graph_;
  const CollisionModel& collision_;
  const DiagnosticOptions& o_;
  const RuleMatcher rules_;
  Vector initial_, goal_;
  std::vector<JointIndex> goalJoints_;  ///< well-formed finite goal entries
  std::set<int> movingParts_;           ///< parts with a goal joint away from its initial value
  std::set<int> unsupported_[2];        ///< per Moment: objects found floating or unstable
  std::vector<Diagnostic> out_;
};

void checkOptions(const DiagnosticOptions& o) {
  if (o.reachabilitySamples < 0 || o.reachabilityConfirmationSamples < 0 ||
      o.reachabilityIterations < 1)
    throw std::invalid_argument(
        "diagnose: reachabilitySamples and reachabilityConfirmationSamples must be >= 0 and "
        "reachabilityIterations >= 1, got " +
        std::to_string(o.reachabilitySamples) + " and " + std::to_string(o.reachabilityIterations));
  for (double t : {o.placementTolerance, o.restingDepth, o.boundTolerance})
    if (!(t >= 0.0) || !std::isfinite(t))
      throw std::invalid_argument("diagnose: tolerances must be finite and >= 0, got " +
                                  std::to_string(t));
}

}  // namespace

std::vector<Diagnostic> diagnose(const CellDescription& cell, const Problem& problem,
                                 const DiagnosticOptions& options) {
  if (!problem.model || !problem.collision || !problem.graph)
    throw std::invalid_argument("diagnose: the problem has no model, collision model or graph");
  if (&problem.collision->model() != problem.model.get() ||
      &problem.graph->model() != problem.model.get())
    throw std::invalid_argument(
        "diagnose: the problem's collision model and graph are not built on its model");
  checkOptions(options);
  return Diagnoser(cell, problem, options).run();
}

CellDiagnosis diagnoseCell(const CellDescription& cell, const ProblemFactory& factory,
                           const DiagnosticOptions& options) {
  if (!factory) throw std::invalid_argument("diagnoseCell: no problem factory");
  checkOptions(options);
  CellDescription buildable = cell;
  for (auto* values : {&buildable.initialJointValues, &buildable.goalJointValues})
    std::erase_if(*values, [](const auto& entry) {
      return std::any_of(entry.second.begin(), entry.second.end(),
                         [](double x) { return !std::isfinite(x); });
    });
  CellDiagnosis out;
  try {
    out.problem = factory(buildable);
  } catch (const std::exception& e) {
    out.diagnostics.push_back({Severity::Error,
                               "cell-does-not-build",
                               std::string("the cell does not build: ") + e.what(),
                               {},
                               "correct the model, joint value or rule the message names"});
    return out;
  }
  if (!out.problem) throw std::invalid_argument("diagnoseCell: the factory returned no problem");
  out.diagnostics = diagnose(cell, *out.problem, options);
  return out;
}

}  // namespace afford
