#include "roadmap.hpp"

#include <algorithm>
#include <stdexcept>

#include "afford/graph/membership.hpp"

namespace afford::mrrt {

Vector flattenLeaf(const std::vector<Vector>& parts) {
  Eigen::Index n = 0;
  for (const Vector& v : parts) n += v.size();
  Vector rhs(n);
  n = 0;
  for (const Vector& v : parts) {
    rhs.segment(n, v.size()) = v;
    n += v.size();
  }
  return rhs;
}

Roadmap::Roadmap(const Graph& graph, std::shared_ptr<const ConfigurationMetric> metric)
    : graph_(&graph), metric_(std::move(metric)) {}

int Roadmap::leafIndex(StateIndex state, const Vector& q) {
  const Vector rhs = flattenLeaf(graph_->leafOf(graph_->state(state).parametrization, q));
  for (int i = 0; i < static_cast<int>(leaves_.size()); ++i)
    if (leaves_[i].state == state && leaves_[i].rhs.size() == rhs.size() &&
        (leaves_[i].rhs - rhs).norm() <= membershipTolerance(*graph_))
      return i;
  leaves_.push_back(RoadmapLeaf{state, rhs, -1, 0});
  return static_cast<int>(leaves_.size()) - 1;
}

int Roadmap::addNode(const Vector& q, StateIndex state, int goal) {
  const int id = static_cast<int>(nodes_.size());
  RoadmapNode n;
  n.q = q;
  n.state = state;
  n.goal = goal;
  n.leaf = leafIndex(state, q);
  RoadmapLeaf& leaf = leaves_[n.leaf];
  if (leaf.representative < 0) leaf.representative = id;
  ++leaf.nodes;
  nodes_.push_back(std::move(n));
  parent_.push_back(id);
  members_.push_back({id});
  adjacency_.emplace_back();
  index_.push_back(std::make_unique<GnatNearestNeighbors>(metric_));
  index_.back()->add(id, q);
  return id;
}

void Roadmap::addEdge(int a, int b, PathPtr forward, PathPtr backward) {
  RoadmapEdge e;
  e.a = a;
  e.b = b;
  e.forward = std::move(forward);
  e.backward = std::move(backward);
  const int id = static_cast<int>(edges_.size());
  edges_.push_back(std::move(e));
  adjacency_[a].push_back(id);
  adjacency_[b].push_back(id);
  unite(a, b);
}

int Roadmap::root(int c) {
  while (parent_[c] != c) c = parent_[c] = parent_[parent_[c]];
  return c;
}

void Roadmap::unite(int a, int b) {
  a = root(a);
  b = root(b);
  if (a == b) return;
  if (b < a) std::swap(a, b);  // the smaller root stays: the start's component is root 0
  parent_[b] = a;
  members_[a].insert(members_[a].end(), members_[b].begin(), members_[b].end());
  members_[b].clear();
  // The smaller index goes into the larger: O(n log n) insertions over all merges.
  if (index_[b]->size() > index_[a]->size()) std::swap(index_[a], index_[b]);
  for (int n : index_[b]->ids()) index_[a]->add(n, nodes_[n].q);
  index_[b].reset();
}

std::vector<int> Roadmap::roots() const {
  std::vector<int> out;
  for (int i = 0; i < static_cast<int>(parent_.size()); ++i)
    if (parent_[i] == i) out.push_back(i);
  return out;
}

std::size_t Roadmap::componentCount() const {
  std::size_t n = 0;
  for (int i = 0; i < static_cast<int>(parent_.size()); ++i)
    if (parent_[i] == i) ++n;
  return n;
}

std::size_t Roadmap::statesReached() const {
  std::vector<char> seen(graph_->states().size(), 0);
  for (const RoadmapNode& n : nodes_) seen[n.state] = 1;
  return static_cast<std::size_t>(std::count(seen.begin(), seen.end(), 1));
}

std::vector<std::size_t> Roadmap::nodesPerLeaf() const {
  std::vector<std::size_t> out;
  for (const RoadmapLeaf& l : leaves_) out.push_back(l.nodes);
  return out;
}

Neighbor Roadmap::nearest(int root, const Vector& q, const NeighborFilter& keep) const {
  if (root < 0 || root >= static_cast<int>(index_.size()) || !index_[root])
    throw std::invalid_argument("roadmap: " + std::to_string(root) + " is not a component root");
  return index_[root]->nearest(q, keep);
}

void Roadmap::visitByDistance(int root, const Vector& q, const NeighborVisitor& visit,
                              const NeighborFilter& keep) const {
  if (root < 0 || root >= static_cast<int>(index_.size()) || !index_[root])
    throw std::invalid_argument("roadmap: " + std::to_string(root) + " is not a component root");
  index_[root]->visitInOrder(q, visit, keep);
}

PathVector::Ptr Roadmap::solutionPath() {
  if (nodes_.empty()) return nullptr;
  const int r0 = root(0);
  int goalNode = -1;
  for (int n : members_[r0])
    if (nodes_[n].goal >= 0 && (goalNode < 0 || n < goalNode)) goalNode = n;
  if (goalNode < 0) return nullptr;
  // Breadth-first search from the start over traversable edge directions, in index order.
  std::vector<int> via(nodes_.size(), -2);
  std::vector<int> queue{0};
  via[0] = -1;
  for (std::size_t k = 0; k < queue.size(); ++k) {
    const int n = queue[k];
    if (n == goalNode) break;
    for (int e : adjacency_[n]) {
      const RoadmapEdge& ed = edges_[e];
      const int other = ed.a == n ? ed.b : ed.a;
      const bool usable = ed.a == n ? true : ed.backward != nullptr;
      if (!usable || via[other] != -2) continue;
      via[other] = e;
      queue.push_back(other);
    }
  }
  if (via[goalNode] == -2) return nullptr;  // connected only through irreversible edges
  std::vector<PathPtr> segments;
  for (int n = goalNode; n != 0;) {
    const RoadmapEdge& ed = edges_[via[n]];
    if (ed.b == n) {
      segments.push_back(ed.forward);
      n = ed.a;
    } else {
      segments.push_back(ed.backward);
      n = ed.b;
    }
  }
  std::reverse(segments.begin(), segments.end());
  try {
    return PathVector::create(std::move(segments), 1e-5);
  } catch (const std::invalid_argument&) {
    return nullptr;
  }
}

}  // namespace afford::mrrt
