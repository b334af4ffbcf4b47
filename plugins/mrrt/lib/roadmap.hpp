/// @file roadmap.hpp
/// The mrrt roadmap: nodes (configuration, state, leaf), edges (a path each way), the leaves
/// reached, connected components (union-find, the start's component rooted at node 0), one
/// nearest-neighbour index per component, and the extraction of a start-to-goal path.
///
/// Thread safety: one planner thread; no concurrent access.
#pragma once

#include <memory>
#include <vector>

#include "afford/graph/graph.hpp"
#include "afford/planning/nearest_neighbors.hpp"
#include "afford/planning/path.hpp"

namespace afford::mrrt {

struct RoadmapNode {
  Vector q;
  StateIndex state = -1;
  int leaf = -1;  ///< index into Roadmap::leaves()
  int goal = -1;  ///< index of the goal configuration it is, or -1
};

/// `forward` goes from node a to node b (labelled with its transition), `backward` from b to a
/// (labelled with the reverse transition; null when the transition has no reverse).
struct RoadmapEdge {
  int a = -1, b = -1;
  PathPtr forward, backward;
};

/// A leaf reached: a state and the rhs of its parametrization (Graph::leafOf), flattened.
struct RoadmapLeaf {
  StateIndex state = -1;
  Vector rhs;
  int representative = -1;  ///< first node inserted in this leaf (never changes)
  std::size_t nodes = 0;
};

/// Concatenation of Graph::leafOf's parts.
Vector flattenLeaf(const std::vector<Vector>& parts);

class Roadmap {
 public:
  /// `graph` outlives the roadmap; `metric` ranks nearest neighbours (the problem's weights).
  Roadmap(const Graph& graph, std::shared_ptr<const ConfigurationMetric> metric);

  /// A node in a new component of its own; its leaf is found or added. Returns its index.
  int addNode(const Vector& q, StateIndex state, int goal);
  /// An edge between existing nodes; their components merge (the smaller root stays).
  void addEdge(int a, int b, PathPtr forward, PathPtr backward);

  const RoadmapNode& node(int n) const { return nodes_[n]; }
  const std::vector<RoadmapNode>& nodes() const { return nodes_; }
  std::size_t size() const { return nodes_.size(); }
  bool empty() const { return nodes_.empty(); }
  const std::vector<RoadmapEdge>& edges() const { return edges_; }
  const std::vector<RoadmapLeaf>& leaves() const { return leaves_; }

  /// The root of n's component (compresses the path on the way).
  int root(int n);
  /// Component roots, in increasing order.
  std::vector<int> roots() const;
  /// Nodes of the component rooted at `root`.
  const std::vector<int>& members(int root) const { return members_[root]; }
  std::size_t componentCount() const;
  std::size_t statesReached() const;
  /// Per leaf: its number of nodes (the foliation estimators' input).
  std::vector<std::size_t> nodesPerLeaf() const;

  /// The node of component `root` nearest to q among those `keep` accepts (all when empty),
  /// with its distance; id -1 when none. Ties go to the smaller index.
  Neighbor nearest(int root, const Vector& q, const NeighborFilter& keep = {}) const;
  /// The nodes of component `root` that `keep` accepts, closest to q first, until `visit`
  /// returns false.
  void visitByDistance(int root, const Vector& q, const NeighborVisitor& visit,
                       const NeighborFilter& keep = {}) const;

  /// When a goal node is in the start's component and reachable through traversable edge
  /// directions: the path from node 0 to the goal node of smallest index (breadth-first in
  /// edge order), else null.
  PathVector::Ptr solutionPath();

 private:
  int leafIndex(StateIndex state, const Vector& q);
  void unite(int a, int b);

  const Graph* graph_;
  std::shared_ptr<const ConfigurationMetric> metric_;
  std::vector<RoadmapNode> nodes_;
  std::vector<RoadmapEdge> edges_;
  std::vector<RoadmapLeaf> leaves_;
  std::vector<int> parent_;
  std::vector<std::vector<int>> members_;
  std::vector<std::vector<int>> adjacency_;
  /// Per component root: the index of its nodes (null for non-roots).
  std::vector<std::unique_ptr<NearestNeighbors>> index_;
};

}  // namespace afford::mrrt
