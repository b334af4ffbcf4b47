/// @file leg_planner.hpp
/// One leg of a graph-search solution: a motion from q_a to q_b inside the leaf of transition t
/// (t's path constraints with the right-hand sides of q_a), planned by a constrained
/// bidirectional RRT in the manner of RRT-Connect (Kuffner & LaValle, ICRA 2000): two trees
/// rooted at q_a and q_b take turns; one extends from its nearest node (GnatNearestNeighbors)
/// towards a sample projected into the leaf, at most `range` away; the other then steers from
/// its nearest node straight to the new node. Every steer is the continuous projected path of
/// mrrt's TransitionExtender (progressive or dichotomy projector, certified continuity) cut at
/// its longest valid prefix under t's collision masks, so a leg is certified exactly as an mrrt
/// extension is. The direct path q_a → q_b is tried first (the only motion short transitions —
/// approach, lift — usually need).
///
/// The solution is one ConstrainedPath labelled t through every projected sample, on one
/// solver (the leaf of q_a): it starts in t's `from` state and ends at q_b, in t's `to` state.
///
/// Thread safety: one thread (the extender's scratch).
#pragma once

#include <functional>
#include <memory>
#include <random>

#include "afford/planning/nearest_neighbors.hpp"
#include "afford/planning/path.hpp"
#include "graph_search_settings.hpp"
#include "transition_extension.hpp"

namespace afford::graph_search {

struct LegResult {
  ConstrainedPath::Ptr path;  ///< null when the leg failed
  std::int64_t iterations = 0;
  std::size_t nodes = 0;  ///< in both trees
  bool stopped = false;   ///< the stop callback asked to stop
};

class LegPlanner {
 public:
  /// Preconditions: `problem` and `extender` outlive this; the extender is built on `problem`.
  LegPlanner(const Problem& problem, mrrt::TransitionExtender& extender, const Settings& settings);

  /// Plans a → b along t within maxIterations extensions, checking stop() every iteration.
  /// Preconditions: a and b are in t's leaf of a (b ends t: in t.to), both valid.
  LegResult plan(TransitionIndex t, const Vector& a, const Vector& b, std::int64_t maxIterations,
                 std::mt19937_64& rng, const std::function<bool()>& stop);

 private:
  struct Node {
    Vector q;
    int parent = -1;
    /// Projected samples from the parent's configuration to q (empty for a root).
    std::vector<Vector> piece;
  };
  struct Tree {
    explicit Tree(const std::shared_ptr<const ConfigurationMetric>& metric) : index(metric) {}
    std::vector<Node> nodes;
    GnatNearestNeighbors index;
    int add(Node node);
  };
  struct Steer {
    std::vector<Vector> samples;
    bool reached = false;
    bool certified = true;
  };
  /// The valid prefix of the projected path q0 → q1 (at least kMinProgress long), or nullopt.
  std::optional<Steer> steer(TransitionIndex t, const Solver& solver, const Vector& q0,
                             const Vector& q1);
  /// Samples from the root of `tree` to node n.
  static std::vector<Vector> samplesFromRoot(const Tree& tree, int n);

  const Problem* problem_;
  mrrt::TransitionExtender* extender_;
  Settings settings_;
  std::shared_ptr<const ConfigurationMetric> metric_;
};

}  // namespace afford::graph_search
