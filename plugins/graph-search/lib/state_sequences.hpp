/// @file state_sequences.hpp
/// Candidate sequences of graph states from the initial configuration's state to a goal state,
/// shortest first. A loop transition is a hop only after a motion that did not lie in its
/// state: elsewhere the leg of the transition leaving the state already moves in it (after a
/// pick's lift, the transfer to the preplacement lies in the holding state), while after a grasp
/// whose approach lies in the state without it (an articulated object, not placed) the loop is
/// the only motion that moves the object. Waypoint chains are expanded: every waypoint state is a
/// node and each chain edge a hop, so every state of a sequence is a waypoint configuration of
/// the stacked solve.
///
/// Why walks and not loopless paths (Yen, "Finding the k shortest loopless paths in a
/// network", 1971): a grasp and the release that follows it run through the same waypoint
/// states (the release chain is the grasp chain backwards), with the object elsewhere, and a
/// regrasp comes back to a grasp state already visited, so the solutions of pick-place are not
/// loopless in the state graph. The k shortest *walks* are enumerated instead, exactly and in
/// order, by best-first search over partial walks (a priority queue on (cost, transitions)),
/// with two pruning rules that lose no solution: at a waypoint state, a walk does not go back
/// to the state it came from (out to a pregrasp and back moves nothing the leg of one
/// transition could not), and the loop rule above. Walks longer than maxLength are not formed.
///
/// Cost of a transition t leaving state s: 1 + ε·(−log p_t), p_t = weight(t) / Σ weight of the
/// non-loop transitions leaving s, ε = kProbabilityTieBreak. The hop count dominates because
/// each hop is one waypoint of the Newton problem and one leg to plan (what the time goes to);
/// the transition probabilities only order sequences of equal length, as the graph's weights
/// rank alternatives. Transitions of weight 0 are never used. Penalties (leg failures) are
/// added per transition; an excluded transition is left out.
///
/// Thread safety: immutable after construction; queries are const and reentrant.
#pragma once

#include <functional>
#include <optional>
#include <set>
#include <vector>

#include "afford/graph/graph.hpp"

namespace afford::graph_search {

/// ε of the file comment: at most about 1000 tie-broken hops before probabilities outweigh one
/// hop.
constexpr double kProbabilityTieBreak = 1e-3;
/// Partial walks expanded by one query before it gives up (a graph whose sequences to the goal
/// are all longer than a few dozen hops).
constexpr std::size_t kMaxPartialWalks = 200000;

/// transitions[k] goes states[k] → states[k + 1]; states.front() is the start, states.back()
/// a goal state. Empty transitions: the start is a goal state.
struct StateSequence {
  std::vector<TransitionIndex> transitions;
  std::vector<StateIndex> states;
  double cost = 0.0;
};

struct SequenceOptions {
  bool levelSets = false;  ///< level-set transitions usable as edges
  int maxLength = 40;      ///< most transitions per sequence
  /// Whether the empty sequence (the start's state is a goal state, the goal reached in its
  /// loop) is a candidate: true for a goal configuration in the start's state, false when the
  /// goal moves something the start's leaf keeps fixed (goal joint values).
  bool emptySequence = false;
};

class SequenceFinder {
 public:
  /// Throws std::invalid_argument naming the index when `start` or a goal is not a state of
  /// `graph`, or when `goals` is empty. `graph` must outlive the finder.
  SequenceFinder(const Graph& graph, StateIndex start, std::vector<StateIndex> goals,
                 SequenceOptions options = SequenceOptions());

  /// The base cost of a transition (file comment); +inf for unusable transitions (loops, weight
  /// 0, level sets when not enabled).
  double baseCost(TransitionIndex t) const { return base_[t]; }

  /// The shortest sequence under base cost + penalty[t] (penalty: one per transition,
  /// or empty) that avoids the `excluded` transitions and is not in `skip`, or an empty optional
  /// when there is none within maxLength (or within kMaxPartialWalks). Deterministic: equal costs
  /// are ordered by their transition indices. Throws std::invalid_argument when penalty has the
  /// wrong size. Sequences `accept` refuses (when given) are passed over like skipped ones.
  std::optional<StateSequence> shortest(
      const std::vector<double>& penalty, const std::vector<char>& excluded,
      const std::set<std::vector<TransitionIndex>>& skip,
      const std::function<bool(const StateSequence&)>& accept = {}) const;

  /// The first k sequences in order, under base costs, among those `accept` takes (all when
  /// not given).
  std::vector<StateSequence> kShortest(
      std::size_t k, const std::function<bool(const StateSequence&)>& accept = {}) const;

 private:
  std::vector<StateSequence> enumerate(const std::vector<double>& cost,
                                       const std::set<std::vector<TransitionIndex>>& skip,
                                       const std::function<bool(const StateSequence&)>& accept,
                                       std::size_t k) const;

  const Graph* graph_;
  StateIndex start_;
  SequenceOptions options_;
  std::vector<char> isGoal_;
  std::vector<double> base_;
  std::vector<std::vector<TransitionIndex>> out_;  ///< per state, usable transitions
};

/// The object parts (indices into Model::parts) whose joints differ between `from` and `to`
/// (Lie-group difference over the part's velocity slice above `tolerance`).
std::vector<int> objectsMoved(const Model& model, const Vector& from, const Vector& to,
                              double tolerance = 1e-9);

/// Whether every part of `parts` can move along the sequence: some transition of it lies in a
/// state (its containing state) where a gripper holds one of the part's handles. An object is
/// otherwise held by its placement or locked joints in every leaf of the sequence, so a goal
/// that moves it cannot be met: the waypoint solve is not even tried (HPP's StatesPathFinder
/// rejects such sequences by the same analysis of which constraints stay constant).
bool canMoveObjects(const Graph& graph, const StateSequence& sequence,
                    const std::vector<int>& parts);

}  // namespace afford::graph_search
