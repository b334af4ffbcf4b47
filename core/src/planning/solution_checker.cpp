#include "afford/planning/solution_checker.hpp"
#include "afford/model/contact_polygons.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "afford/cell/cell.hpp"
#include "afford/collision/collision.hpp"
#include "afford/graph/graph.hpp"
#include "afford/graph/membership.hpp"
#include "afford/model/configuration.hpp"
#include "afford/model/kinematics.hpp"
#include "afford/planning/path.hpp"
#include "short_number.hpp"

namespace afford {

const char* toString(ViolationKind kind) {
  switch (kind) {
    case ViolationKind::InvalidPath:
      return "invalid path";
    case ViolationKind::WrongStart:
      return "wrong start";
    case ViolationKind::GoalNotReached:
      return "goal not reached";
    case ViolationKind::Unlabelled:
      return "unlabelled";
    case ViolationKind::StartNotInState:
      return "start not in state";
    case ViolationKind::EndNotInState:
      return "end not in state";
    case ViolationKind::StateSequence:
      return "state sequence";
    case ViolationKind::Discontinuity:
      return "discontinuity";
    case ViolationKind::Jump:
      return "jump";
    case ViolationKind::NotFinite:
      return "not finite";
    case ViolationKind::OutOfBounds:
      return "out of bounds";
    case ViolationKind::Collision:
      return "collision";
    case ViolationKind::PathConstraint:
      return "path constraint";
    case ViolationKind::GraspDrift:
      return "grasp drift";
    case ViolationKind::ObjectMoved:
      return "object moved";
    case ViolationKind::UnstableRelease:
      return "unstable release";
  }
  return "?";
}

std::size_t SolutionReport::count(ViolationKind kind) const {
  return static_cast<std::size_t>(std::count_if(
      violations.begin(), violations.end(), [&](const Violation& v) { return v.kind == kind; }));
}

std::string SolutionReport::toString() const {
  std::ostringstream os;
  if (valid()) {
    os << "valid (" << segments << " segments, " << samples << " samples)";
    return os.str();
  }
  for (const Violation& v : violations) {
    os << afford::toString(v.kind);
    if (v.segment >= 0) os << ", segment " << v.segment << " at t = " << v.parameter;
    if (v.occurrences > 1) os << " (" << v.occurrences << " samples)";
    os << ": " << v.details << "\n";
  }
  return os.str();
}

namespace {

// ---------------------------------------------------------------------------------------------
// Which objects are held or placed in a state

int partOfLink(const Model& model, const std::string& link) {
  return model.frames[model.frameIndex(link)].part;
}

/// The grasps that hold in `state`: its assignment, plus the waypoint's grasp in a
/// grasp-while-placed or preplace state (pregrasp: not yet).
std::vector<GraspPair> heldGrasps(const State& state) {
  std::vector<GraspPair> out;
  for (int g = 0; g < static_cast<int>(state.assignment.size()); ++g)
    if (state.assignment[g] >= 0) out.push_back({g, state.assignment[g]});
  if (state.waypoint == WaypointKind::GraspWhilePlaced || state.waypoint == WaypointKind::Preplace)
    out.push_back(state.waypointGrasp);
  return out;
}

std::set<int> heldParts(const Model& model, const std::vector<GraspPair>& grasps) {
  std::set<int> out;
  for (const GraspPair& g : grasps) out.insert(partOfLink(model, model.handles.at(g.handle).link));
  return out;
}

bool hasContact(const Model& model, int part) {
  return std::any_of(model.contacts.begin(), model.contacts.end(),
                     [&](const ContactAnnotation& c) { return partOfLink(model, c.link) == part; });
}

/// Object parts with a contact annotation and a free (floating or planar) root that `state` has
/// placed: none of their handles held by the assignment, and not the object lifted in a
/// preplace waypoint. (Objects on a fixed root, a drawer's cabinet, are locked, not placed.)
std::set<int> placedParts(const Model& model, const State& state) {
  std::vector<GraspPair> assigned;
  for (int g = 0; g < static_cast<int>(state.assignment.size()); ++g)
    if (state.assignment[g] >= 0) assigned.push_back({g, state.assignment[g]});
  std::set<int> held = heldParts(model, assigned);
  if (state.waypoint == WaypointKind::Preplace)
    held.insert(partOfLink(model, model.handles.at(state.waypointGrasp.handle).link));
  std::set<int> out;
  for (int p = 0; p < static_cast<int>(model.parts.size()); ++p)
    if (model.parts[p].kind == PartKind::Object && !held.count(p) && hasContact(model, p) &&
        (model.parts[p].rootJoint == JointType::Floating ||
         model.parts[p].rootJoint == JointType::Planar))
      out.insert(p);
  return out;
}

// ---------------------------------------------------------------------------------------------
// Contact polygons in the world, from the annotations

using WorldPolygon = WorldContactPolygon;

/// Requires forwardKinematics(model, data, q).
std::vector<WorldPolygon> worldPolygons(const Model& model, const Data& data) {
  return worldContactPolygons(model, data);
}

SE3 annotatedPlacement(const Model& model, const Data& data, const std::string& link,
                       const SE3& position) {
  return framePlacement(model, data, model.frameIndex(link)) * position;
}

// ---------------------------------------------------------------------------------------------
// Collecting violations once per (segment, kind)

class Collector {
 public:
  explicit Collector(SolutionReport& report) : report_(report) {}
  void add(ViolationKind kind, int segment, double parameter, std::string details) {
    const auto key = std::make_pair(segment, kind);
    const auto it = index_.find(key);
    if (it != index_.end()) {
      ++report_.violations[it->second].occurrences;
      return;
    }
    index_[key] = report_.violations.size();
    report_.violations.push_back({kind, segment, parameter, 1, std::move(details)});
  }

 private:
  SolutionReport& report_;
  std::map<std::pair<int, ViolationKind>, std::size_t> index_;
};

/// Everything fixed along one segment.
struct SegmentContext {
  int index = -1;
  const Transition* transition = nullptr;
  std::set<int> tolerantParts;           ///< placed in from, to or containing state
  std::vector<GraspPair> grasps;         ///< held along the motion (containing state)
  std::vector<GraspPair> contactGrasps;  ///< held at either end or along the motion
  std::vector<SE3> relativeGrasp;        ///< gripper^-1 * handle at the start
  std::vector<int> stillParts;
  Vector qStart;
  std::unique_ptr<Solver> solver;
  std::unique_ptr<SolverData> solverData;
};

// The state and constraint tolerances, at least the precision the graph's projections work to
// (a task's error threshold of 1e-3 leaves errors of 1e-3 in every projected configuration).
SolutionCheckOptions atGraphPrecision(SolutionCheckOptions o, const Graph& graph) {
  const double precision = membershipTolerance(graph);
  o.stateTolerance = std::max(o.stateTolerance, precision);
  o.constraintTolerance = std::max(o.constraintTolerance, precision);
  o.rigidTolerance = std::max(o.rigidTolerance, precision);
  return o;
}

class Checker {
 public:
  Checker(const Problem& problem, const SolutionCheckOptions& options, SolutionReport& report)
      : problem_(problem),
        model_(*problem.model),
        graph_(*problem.graph),
        o_(atGraphPrecision(options, *problem.graph)),
        report_(report),
        out_(report),
        cdata_(*problem.collision),
        data_(model_),
        weights_(problem.distanceWeights.size() == model_.nv ? problem.distanceWeights : Vector()) {
  }

  void run(const PathVector& path) {
    report_.segments = path.numSegments();
    checkEnds(path);
    for (std::size_t k = 0; k < path.numSegments(); ++k) {
      const PathPtr& previous = k > 0 ? path.segment(k - 1) : nullptr;
      const PathPtr& next = k + 1 < path.numSegments() ? path.segment(k + 1) : nullptr;
      checkSegment(static_cast<int>(k), *path.segment(k), previous.get(), next.get());
    }
  }

 private:
  double dist(const Vector& a, const Vector& b) const { return distance(model_, a, b, weights_); }

  /// ": j1 by d1, j2 by d2": the joints whose values differ by more than the tolerance.
  std::string jumpingJoints(const Vector& a, const Vector& b) const {
    const Vector v = difference(model_, a, b);
    std::string out;
    for (std::size_t j = 1; j < model_.joints.size(); ++j) {
      const Joint& joint = model_.joints[j];
      if (joint.nv == 0) continue;
      const double d = v.segment(joint.idxV, joint.nv).norm();
      if (d > o_.configurationTolerance)
        out += (out.empty() ? ": " : ", ") + joint.name + " by " + shortNumber(d);
    }
    return out;
  }

  std::string stateName(StateIndex s) const { return "'" + graph_.state(s).name + "'"; }

  void checkEnds(const PathVector& path) {
    const double d0 = dist(path.initial(), problem_.initial);
    if (d0 > o_.configurationTolerance)
      out_.add(ViolationKind::WrongStart, -1, 0.0,
               "starts " + shortNumber(d0) + " away from the problem's initial configuration");
    if (!o_.checkGoal || (problem_.goalConfigurations.empty() && !generatesGoals(problem_))) return;
    const Vector& end = path.end();
    for (const Vector& g : problem_.goalConfigurations)
      if (g.size() == model_.nq && dist(end, g) <= o_.configurationTolerance) return;
    std::string why;
    if (generatesGoals(problem_)) {
      bool all = true;
      std::map<std::string, std::vector<double>> required = problem_.lockedJointValues;
      for (const auto& [name, values] : problem_.goalJointValues) required[name] = values;
      for (const auto& [name, values] : required) {
        const auto j = model_.findJoint(name);
        if (!j) {
          all = false;
          why += " unknown goal joint '" + name + "';";
          continue;
        }
        Vector target = end;
        setJointConfiguration(model_, *j, values, target);
        const double d = dist(end, target);
        if (d > o_.configurationTolerance) {
          all = false;
          why += " '" + name + "' is " + shortNumber(d) + " from its goal;";
        }
      }
      if (!problem_.goalStates.empty()) {
        const auto s = graph_.stateOf(end, o_.stateTolerance, false);
        if (!s || std::find(problem_.goalStates.begin(), problem_.goalStates.end(), *s) ==
                      problem_.goalStates.end()) {
          all = false;
          why += " the end is in " + (s ? stateName(*s) : std::string("no state")) +
                 ", not in the goal state " + stateName(problem_.goalStates.front()) + ";";
        }
      }
      if (all) return;
    }
    if (!problem_.goalConfigurations.empty())
      why += " " + std::to_string(problem_.goalConfigurations.size()) +
             " goal configuration(s) not reached;";
    out_.add(ViolationKind::GoalNotReached, -1, path.length(), "the end is not a goal:" + why);
  }

  // Consecutive segments with one label are one motion of that transition cut into pieces (an
  // optimizer's shortcut inside it): only the first starts in the source state and only the
  // last ends in the target state; the joins between them lie in the containing state.
  void checkSegment(int k, const Path& segment, const Path* previous, const Path* next) {
    SegmentContext c;
    c.index = k;
    c.qStart = segment.initial();
    const Vector& qEnd = segment.end();

    if (previous) {
      const double gap = dist(previous->end(), c.qStart);
      if (gap > o_.configurationTolerance)
        out_.add(ViolationKind::Discontinuity, k, 0.0,
                 "starts " + shortNumber(gap) + " away from the end of segment " +
                     std::to_string(k - 1) + jumpingJoints(previous->end(), c.qStart));
    }

    const int t = segment.transition();
    const bool continues = t >= 0 && previous && previous->transition() == t;
    const bool continued = t >= 0 && next && next->transition() == t;
    if (t < 0 || t >= static_cast<int>(graph_.transitions().size())) {
      out_.add(ViolationKind::Unlabelled, k, 0.0,
               t < 0 ? "no transition label"
                     : "transition index " + std::to_string(t) + " is not in the graph");
    } else {
      c.transition = &graph_.transition(t);
      const Transition& tr = *c.transition;
      const std::string name = "transition '" + tr.name + "'";
      if (!continues && !graph_.contains(tr.from, c.qStart, o_.stateTolerance))
        out_.add(ViolationKind::StartNotInState, k, 0.0,
                 name + ": the start is not in its source state " + stateName(tr.from));
      if (tr.containingState != tr.from &&
          !graph_.contains(tr.containingState, c.qStart, o_.stateTolerance))
        out_.add(
            ViolationKind::StartNotInState, k, 0.0,
            name + ": the start is not in its containing state " + stateName(tr.containingState));
      if (continues && !graph_.contains(tr.containingState, c.qStart, o_.stateTolerance))
        out_.add(ViolationKind::StartNotInState, k, 0.0,
                 name + ": the start (inside the motion) is not in its containing state " +
                     stateName(tr.containingState));
      if (!continued && !graph_.contains(tr.to, qEnd, o_.stateTolerance))
        out_.add(ViolationKind::EndNotInState, k, segment.length(),
                 name + ": the end is not in its target state " + stateName(tr.to));
      if (!continues && previous && previous->transition() >= 0 &&
          previous->transition() < static_cast<int>(graph_.transitions().size())) {
        const Transition& before = graph_.transition(previous->transition());
        // States are sets of configurations: a join may pass from one state to another that
        // also contains it (a level-set release ends placed and still grasped: in 'free' and in
        // its grasp-while-placed waypoint), but never to a state that does not.
        const bool inBoth = graph_.contains(before.to, c.qStart, o_.stateTolerance) &&
                            graph_.contains(tr.from, c.qStart, o_.stateTolerance);
        if (before.to != tr.from && !inBoth)
          out_.add(ViolationKind::StateSequence, k, 0.0,
                   name + " leaves " + stateName(tr.from) + " but segment " +
                       std::to_string(k - 1) + " ('" + before.name + "') reached " +
                       stateName(before.to));
      }
      prepareGraspsAndObjects(c);
      c.solver = std::make_unique<Solver>(graph_.pathSolver(t, &c.qStart));
      c.solverData = std::make_unique<SolverData>(*c.solver);
    }

    sampleSegment(c, segment);
    if (c.transition && !continued) checkRelease(c, qEnd, segment.length());
  }

  void prepareGraspsAndObjects(SegmentContext& c) {
    const Transition& tr = *c.transition;
    for (StateIndex s : {tr.from, tr.to, tr.containingState})
      for (int p : placedParts(model_, graph_.state(s))) c.tolerantParts.insert(p);
    c.grasps = heldGrasps(graph_.state(tr.containingState));
    for (StateIndex s : {tr.from, tr.to, tr.containingState})
      for (const GraspPair& g : heldGrasps(graph_.state(s)))
        if (std::find(c.contactGrasps.begin(), c.contactGrasps.end(), g) == c.contactGrasps.end())
          c.contactGrasps.push_back(g);
    forwardKinematics(model_, data_, c.qStart);
    for (const GraspPair& g : c.grasps) c.relativeGrasp.push_back(relativeGrasp(g));
    const std::set<int> held = heldParts(model_, c.grasps);
    for (int p = 0; p < static_cast<int>(model_.parts.size()); ++p)
      if (model_.parts[p].kind == PartKind::Object && !held.count(p)) c.stillParts.push_back(p);
  }

  /// gripper^-1 * handle; requires forwardKinematics.
  SE3 relativeGrasp(const GraspPair& g) const {
    const GripperAnnotation& gr = model_.grippers.at(g.gripper);
    const HandleAnnotation& h = model_.handles.at(g.handle);
    return annotatedPlacement(model_, data_, gr.link, gr.position).inverse() *
           annotatedPlacement(model_, data_, h.link, h.position);
  }

  void sampleSegment(SegmentContext& c, const Path& segment) {
    const double L = segment.length();
    const std::size_t n = static_cast<std::size_t>(std::ceil(L / o_.step - 1e-9));
    Vector q(model_.nq), previous;
    bool evalFailed = false;
    for (std::size_t i = 0; i <= n; ++i) {
      const double t = i == n ? L : static_cast<double>(i) * o_.step;
      ++report_.samples;
      if (!segment.eval(t, q, &workspace_)) {
        if (!evalFailed)
          out_.add(ViolationKind::InvalidPath, c.index, t,
                   "the segment cannot be evaluated (projection failed)");
        evalFailed = true;
        continue;
      }
      if (previous.size() == q.size()) {
        const double d = dist(previous, q);
        if (d > o_.maxSampleDistance)
          out_.add(ViolationKind::Jump, c.index, t,
                   "consecutive samples " + shortNumber(d) + " apart (max " +
                       shortNumber(o_.maxSampleDistance) + ")");
      }
      previous = q;
      checkSample(c, q, t);
    }
  }

  void checkSample(SegmentContext& c, const Vector& q, double t) {
    if (!q.allFinite() || !isNormalized(model_, q, 1e-6)) {
      out_.add(ViolationKind::NotFinite, c.index, t,
               "a NaN or infinite coordinate, or a non-unit rotation");
      return;
    }
    for (int i = 0; i < model_.nq; ++i) {
      if (q[i] < model_.lowerPositionLimit[i] - o_.boundTolerance ||
          q[i] > model_.upperPositionLimit[i] + o_.boundTolerance) {
        out_.add(ViolationKind::OutOfBounds, c.index, t,
                 model_.describeQIndex(i) + " = " + shortNumber(q[i]) + " outside [" +
                     shortNumber(model_.lowerPositionLimit[i]) + ", " +
                     shortNumber(model_.upperPositionLimit[i]) + "]");
        break;
      }
    }
    checkCollisions(c, q, t);  // leaves forward kinematics at q in data_
    forwardKinematics(model_, data_, q);
    for (std::size_t g = 0; g < c.grasps.size(); ++g) {
      const SE3 delta = c.relativeGrasp[g].inverse() * relativeGrasp(c.grasps[g]);
      const double dt = delta.t.norm(), dr = log3(delta.R).norm();
      if (dt > o_.rigidTolerance || dr > o_.rigidTolerance)
        out_.add(ViolationKind::GraspDrift, c.index, t,
                 "'" + model_.handles[c.grasps[g].handle].name + "' moved " + shortNumber(dt) +
                     " m, " + shortNumber(dr) + " rad relative to '" +
                     model_.grippers[c.grasps[g].gripper].name + "'");
    }
    if (!c.stillParts.empty()) {
      const Vector v = difference(model_, c.qStart, q);
      for (int p : c.stillParts) {
        for (JointIndex j : model_.parts[p].joints) {
          const Joint& joint = model_.joints[j];
          if (joint.nv == 0) continue;
          const double d = v.segment(joint.idxV, joint.nv).norm();
          if (d > o_.rigidTolerance) {
            out_.add(ViolationKind::ObjectMoved, c.index, t,
                     "'" + joint.name + "' of '" + model_.parts[p].prefix +
                         "', held by no gripper, moved by " + shortNumber(d));
            break;
          }
        }
      }
    }
    if (c.solver) {
      const double e = c.solver->errorNorm(*c.solverData, q);
      if (e > o_.constraintTolerance)
        out_.add(ViolationKind::PathConstraint, c.index, t,
                 "transition '" + c.transition->name + "': error " + shortNumber(e) +
                     " on its path constraints (leaf of the segment's start)");
    }
  }

  void checkCollisions(const SegmentContext& c, const Vector& q, double t) {
    CollisionRequest request;
    request.validateConfiguration = false;
    if (!checkCollision(*problem_.collision, cdata_, model_, data_, q, request, result_)) return;
    request.stopAtFirstCollision = false;
    request.enableContact = true;
    checkCollision(*problem_.collision, cdata_, model_, data_, q, request, result_);
    std::vector<WorldPolygon> polygons;
    bool polygonsComputed = false;
    for (const CollisionContact& contact : result_.contacts) {
      if (tolerated(c, contact, polygons, polygonsComputed)) continue;
      std::string what = "'" + contact.bodyName1 + "' / '" + contact.bodyName2 + "'";
      if (contact.withinMarginOnly)
        what += " closer than their margin (distance " + shortNumber(contact.distance) + ")";
      else
        what += " (penetration " + shortNumber(contact.penetrationDepth) + ")";
      out_.add(ViolationKind::Collision, c.index, t, what);
    }
  }

  bool tolerated(const SegmentContext& c, const CollisionContact& contact,
                 std::vector<WorldPolygon>& polygons, bool& polygonsComputed) {
    if (contact.withinMarginOnly) return false;
    const int part1 = model_.frames[contact.body1].part, part2 = model_.frames[contact.body2].part;
    if (o_.tolerateGripperContacts) {
      for (const GraspPair& g : c.contactGrasps) {
        const GripperAnnotation& gr = model_.grippers[g.gripper];
        const int object = partOfLink(model_, model_.handles[g.handle].link);
        const auto touches = [&](FrameIndex body) {
          if (body == model_.frameIndex(gr.link)) return true;
          return std::any_of(gr.disabledCollisionLinks.begin(), gr.disabledCollisionLinks.end(),
                             [&](const std::string& l) {
                               const auto f = model_.findFrame(l);
                               return f && *f == body;
                             });
        };
        for (const auto& [a, b] :
             {std::pair(part1, contact.body2), std::pair(part2, contact.body1)})
          if (a == object && touches(b)) return true;
      }
    }
    if (contact.penetrationDepth > o_.restingDepth) return false;
    for (const auto& [part, on] :
         {std::pair(part1, contact.body2), std::pair(part2, contact.body1)}) {
      if (!c.tolerantParts.count(part)) continue;
      if (!polygonsComputed) {  // data_ holds forward kinematics at q (checkCollision)
        polygons = worldPolygons(model_, data_);
        polygonsComputed = true;
      }
      if (partRests(model_, polygons, part, on, o_.placementTolerance, o_.normalAngleTolerance))
        return true;
    }
    return false;
  }

  void checkRelease(const SegmentContext& c, const Vector& qEnd, double length) {
    const Transition& tr = *c.transition;
    const std::set<int> before = placedParts(model_, graph_.state(tr.from));
    std::vector<int> placedNow;
    for (int p : placedParts(model_, graph_.state(tr.to)))
      if (!before.count(p)) placedNow.push_back(p);
    if (placedNow.empty()) return;
    forwardKinematics(model_, data_, qEnd);
    const std::vector<WorldPolygon> polygons = worldPolygons(model_, data_);
    for (int p : placedNow)
      if (!partRests(model_, polygons, p, -1, o_.placementTolerance, o_.normalAngleTolerance))
        out_.add(ViolationKind::UnstableRelease, c.index, length,
                 "transition '" + tr.name + "' places '" + model_.parts[p].prefix +
                     "' but at its end no contact polygon of it rests on a support");
  }

  const Problem& problem_;
  const Model& model_;
  const Graph& graph_;
  const SolutionCheckOptions o_;  // a copy: the tolerances are raised (atGraphPrecision)
  SolutionReport& report_;
  Collector out_;
  CollisionData cdata_;
  Data data_;
  CollisionResult result_;
  PathWorkspace workspace_;
  Vector weights_;
};

}  // namespace

SolutionReport checkSolution(const Problem& problem, const PathVector& path,
                             const SolutionCheckOptions& options) {
  if (!problem.model || !problem.collision || !problem.graph)
    throw std::invalid_argument(
        "checkSolution: the problem has no model, collision model or graph");
  if (!(options.step > 0.0) || !std::isfinite(options.step))
    throw std::invalid_argument("checkSolution: step must be positive and finite, got " +
                                std::to_string(options.step));
  SolutionReport report;
  if (&path.model() != problem.model.get() && path.model().nq != problem.model->nq) {
    report.violations.push_back({ViolationKind::InvalidPath, -1, 0.0, 1,
                                 "the path is in a configuration space of size " +
                                     std::to_string(path.model().nq) + ", the problem's is " +
                                     std::to_string(problem.model->nq)});
    return report;
  }
  const PathVector::Ptr flat = path.flatten();
  Checker checker(problem, options, report);
  checker.run(*flat);
  return report;
}

}  // namespace afford
