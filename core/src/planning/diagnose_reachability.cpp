// The reachability diagnostics: gripper frames turned the wrong way, and whether an allowed
// gripper reaches each handle of an object collision-free at its initial and goal poses.
#include <algorithm>
#include <cmath>

#include "afford/constraints/constraint.hpp"
#include "afford/constraints/solver.hpp"
#include "afford/model/configuration.hpp"
#include "afford/model/kinematics.hpp"
#include "diagnoser.hpp"

namespace afford::diagnostics_detail {

bool Diagnoser::reaches(Moment m, int g, int h, const Vector& q0, std::uint64_t seed,
                        int samples) const {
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
    const bool objectOnFingers =
        (p1 == object && fingers.count(pair.body2)) || (p2 == object && fingers.count(pair.body1));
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

bool Diagnoser::beyondReach(const std::vector<JointIndex>& chain, const GripperAnnotation& gripper,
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

void Diagnoser::randomize(const std::vector<JointIndex>& joints, Vector& q, std::mt19937_64& rng,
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

bool Diagnoser::pointsBack(const GripperAnnotation& g) const {
  const Vector3 out = g.position.t;
  if (out.norm() < 0.01) return false;  // at the link origin: no direction to compare with
  return g.position.R.col(0).dot(out.normalized()) < -0.5;
}

void Diagnoser::checkGripperFrames() {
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

void Diagnoser::checkReachability() {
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

void Diagnoser::sortHandles(Moment m, int p, int samples, std::vector<std::string>& reached,
                            std::vector<std::string>& missed,
                            std::set<std::string>& grippers) const {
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

void Diagnoser::checkObjectReachability(Moment m, int p) {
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
  const std::string code = m == Moment::Initial ? "handle-unreachable" : "goal-handle-unreachable";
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

}  // namespace afford::diagnostics_detail
