// The task diagnostics' checker (diagnostics.hpp): one Diagnoser per diagnose() call holds the
// cell, its problem and the findings so far. Its checks are split by what they look at:
//  - diagnostics.cpp: the public entry points, the order of the checks (run) and findings;
//  - diagnose_configurations.cpp: joint values and limits, collisions and support of the
//    initial and goal configurations;
//  - diagnose_graph.cpp: annotations the graph rules make useless, and the constraint graph's
//    states and paths from the initial state to the goal;
//  - diagnose_reachability.cpp: gripper frames turned the wrong way, and whether a gripper
//    reaches each handle.
#pragma once

#include <cstdint>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "afford/collision/collision.hpp"
#include "afford/graph/factory.hpp"
#include "afford/graph/graph.hpp"
#include "afford/model/contact_polygons.hpp"
#include "afford/planning/diagnostics.hpp"

namespace afford::diagnostics_detail {

inline std::string quoted(const std::string& name) {
  return "'" + name + "'";
}

inline std::string joinQuoted(const std::vector<std::string>& names) {
  std::string out;
  for (std::size_t k = 0; k < names.size(); ++k) out += (k ? ", " : "") + quoted(names[k]);
  return out;
}

inline int partOfLink(const Model& model, const std::string& link) {
  return model.frames[model.frameIndex(link)].part;
}

inline bool hasFreeRoot(const Part& part) {
  return part.rootJoint == JointType::Floating || part.rootJoint == JointType::Planar;
}

/// The two configurations the checks look at.
enum class Moment { Initial, Goal };
inline const char* nameOf(Moment m) {
  return m == Moment::Initial ? "initial" : "goal";
}
/// "initial-collision", "goal-floating", ...
inline std::string codeOf(Moment m, const char* what) {
  return std::string(nameOf(m)) + "-" + what;
}

/// Runs the checks of diagnose() in the order diagnostics.hpp lists them.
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
  std::vector<Diagnostic> run();

 private:
  void add(Severity severity, std::string code, std::string message,
           std::vector<std::string> subjects, std::string fix);

  // Joint values (diagnose_configurations.cpp)
  /// Reports non-finite and malformed values of the description, builds the goal
  /// configuration and checks both against the joint limits. Returns false when
  /// Problem::initial itself is unusable (the configuration checks are then skipped).
  bool checkJointValues();
  void checkLimits(Moment m, const Vector& q, const std::vector<JointIndex>& joints);

  // What holds what at a configuration (diagnose_configurations.cpp)
  SE3 annotationPlacement(const Data& data, const std::string& link, const SE3& position) const;
  /// The (gripper, handle) pairs whose frames coincide on the handle's constrained DoF.
  /// Requires forwardKinematics.
  std::vector<GraspPair> heldGrasps(const Data& data) const;
  /// Bodies allowed to touch part `object` because a gripper holds it: the gripper's link and
  /// its disabledCollisionLinks (the fingers).
  std::set<FrameIndex> fingersOn(int object, const std::vector<GraspPair>& held) const;

  // Collisions (diagnose_configurations.cpp)
  void checkCollisions(Moment m, const Vector& q);
  /// An object resting on the body it touches (shallow), or a held object against its
  /// gripper's fingers (any depth: fingers close on it).
  bool tolerated(const CollisionContact& c, int p1, int p2, const std::vector<GraspPair>& held,
                 const std::vector<WorldContactPolygon>& polygons) const;
  std::string collisionFix(Moment m, int p1, int p2) const;

  // Support: held, resting, floating or unstable (diagnose_configurations.cpp)
  /// Whether the task's initial or goal state (TaskModel::initialGrasps / goalGrasps) has a
  /// gripper on a handle of part p.
  bool taskHolds(Moment m, int p) const;
  void checkSupport(Moment m, const Vector& q);
  void reportUnsupported(Moment m, int p, const std::vector<WorldContactPolygon>& polygons);

  // Annotations and rules (diagnose_graph.cpp)
  bool mayGrasp(int g, int h) const;
  void checkRules();
  static std::string ruleName(int r) { return "rule " + std::to_string(r); }

  // The constraint graph (diagnose_graph.cpp)
  /// States reachable from `from` along transitions (reverse: states that reach `from`).
  std::vector<char> reachable(const std::vector<StateIndex>& from, bool reverse) const;
  void checkGraph();
  void reportCannotMove(int p);

  // Reachability (diagnose_reachability.cpp)
  /// Whether gripper g can hold handle h with the object where q0 has it: Newton on the
  /// grasp (the object's own joints locked) from q0 and from random configurations of the
  /// joints carrying the gripper; a solution must be within bounds and collision-free for
  /// every pair involving the gripper's robot but the object against the fingers.
  bool reaches(Moment m, int g, int h, const Vector& q0, std::uint64_t seed, int samples) const;
  /// Whether the handle is farther from the first joint of `chain` than the chain can
  /// stretch: the sum of the distances between consecutive joint origins and to the gripper
  /// (at q0; revolute joints keep them), plus the range of prismatic joints. No bound for
  /// chains with a planar or floating joint (a mobile base). Saves the Newton starts on
  /// handles far out of reach.
  bool beyondReach(const std::vector<JointIndex>& chain, const GripperAnnotation& gripper,
                   const HandleAnnotation& handle, const Vector& q0) const;
  void randomize(const std::vector<JointIndex>& joints, Vector& q, std::mt19937_64& rng,
                 std::uniform_real_distribution<double>& unit) const;
  // A gripper approaches along its frame's x-axis (HPP's convention), out between its fingers,
  // away from the link that carries it: an x-axis pointing back from the frame's origin
  // towards the link's origin (by more than 60 degrees) is a frame turned the wrong way, and
  // no handle can be approached with it.
  bool pointsBack(const GripperAnnotation& g) const;
  static constexpr const char* kReversedFix =
      "the gripper frame points away (gripper-frame-reversed): turn it so that its x-axis "
      "points out of the hand, then diagnose again";
  void checkGripperFrames();
  void checkReachability();
  /// The handles of part p some allowed robot gripper reaches (`reached`) or none does
  /// (`missed`), with `samples` random starts per (handle, gripper); handles no robot gripper
  /// may grasp are in neither. `grippers`: the grippers tried.
  void sortHandles(Moment m, int p, int samples, std::vector<std::string>& reached,
                   std::vector<std::string>& missed, std::set<std::string>& grippers) const;
  void checkObjectReachability(Moment m, int p);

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

}  // namespace afford::diagnostics_detail
