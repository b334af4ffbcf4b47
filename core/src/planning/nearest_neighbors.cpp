#include "afford/planning/nearest_neighbors.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <queue>
#include <stdexcept>
#include <string>

#include "afford/model/configuration.hpp"

namespace afford {

namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();
/// Allowance for rounding in the pruning bounds: lowerBound and distance are different
/// formulas (quaternion angle against log6 of rotation matrices) and differ by up to ~1e-13
/// where they should agree; a bound is lowered by this much plus this fraction of the
/// distances it is made of, so that no point is ranked after one that a scan ranks after it.
constexpr double kRelativeSlack = 1e-9;
constexpr double kAbsoluteSlack = 1e-9;

bool before(const Neighbor& a, const Neighbor& b) {
  return a.distance < b.distance || (a.distance == b.distance && a.id < b.id);
}

/// Rotation angle in [0, pi] between unit quaternions a and b (x, y, z, w at q[i]): twice the
/// atan2 of the vector and scalar parts of conj(a) * b, accurate near 0 and near pi.
double quaternionAngle(const Vector& a, const Vector& b, int i) {
  const Eigen::Vector3d va(a[i], a[i + 1], a[i + 2]), vb(b[i], b[i + 1], b[i + 2]);
  const double wa = a[i + 3], wb = b[i + 3];
  const double w = wa * wb + va.dot(vb);
  const Eigen::Vector3d v = wa * vb - wb * va - va.cross(vb);
  return 2.0 * std::atan2(v.norm(), std::abs(w));
}

}  // namespace

// --- ConfigurationMetric -------------------------------------------------------------------

ConfigurationMetric::ConfigurationMetric(std::shared_ptr<const Model> model, Vector weights)
    : model_(std::move(model)), weights_(std::move(weights)) {
  if (!model_) throw std::invalid_argument("ConfigurationMetric: the model is null");
  if (weights_.size() != 0 && weights_.size() != model_->nv)
    throw std::invalid_argument("ConfigurationMetric: " + std::to_string(weights_.size()) +
                                " weights for a model with nv = " + std::to_string(model_->nv));
  auto w = [&](int iv) { return weights_.size() == 0 ? 1.0 : std::abs(weights_[iv]); };
  auto smallest = [&](int iv, int n) {
    double m = kInfinity;
    for (int k = 0; k < n; ++k) m = std::min(m, w(iv + k));
    return m;
  };
  for (const Joint& j : model_->joints) {
    if (j.nq == 0) continue;
    Block b;
    b.idxQ = j.idxQ;
    switch (j.type) {
      case JointType::Revolute:
      case JointType::Prismatic:
        b.kind = Block::Kind::Line;
        b.weight = w(j.idxV);
        break;
      case JointType::Continuous:
        b.kind = Block::Kind::Angle;
        b.weight = w(j.idxV);
        break;
      case JointType::Planar:
        b.kind = Block::Kind::Planar;
        b.linearWeight = smallest(j.idxV, 2);
        b.angularWeight = w(j.idxV + 2);
        break;
      case JointType::Floating:
        b.kind = Block::Kind::Floating;
        b.linearWeight = smallest(j.idxV, 3);
        b.angularWeight = smallest(j.idxV + 3, 3);
        break;
      case JointType::Fixed:
        continue;
    }
    blocks_.push_back(b);
  }
}

double ConfigurationMetric::distance(const Vector& a, const Vector& b) const {
  return afford::distance(*model_, a, b, weights_);
}

double ConfigurationMetric::lowerBound(const Vector& a, const Vector& b) const {
  double sum = 0.0;
  for (const Block& k : blocks_) {
    const int i = k.idxQ;
    switch (k.kind) {
      case Block::Kind::Line: {
        const double d = k.weight * (b[i] - a[i]);
        sum += d * d;
        break;
      }
      case Block::Kind::Angle: {
        const double d = k.weight * std::atan2(a[i] * b[i + 1] - a[i + 1] * b[i],
                                               a[i] * b[i] + a[i + 1] * b[i + 1]);
        sum += d * d;
        break;
      }
      case Block::Kind::Planar: {
        const double dx = b[i] - a[i], dy = b[i + 1] - a[i + 1];
        const double theta = std::atan2(a[i + 2] * b[i + 3] - a[i + 3] * b[i + 2],
                                        a[i + 2] * b[i + 2] + a[i + 3] * b[i + 3]);
        const double l = k.linearWeight, r = k.angularWeight * theta;
        sum += l * l * (dx * dx + dy * dy) + r * r;
        break;
      }
      case Block::Kind::Floating: {
        const double dx = b[i] - a[i], dy = b[i + 1] - a[i + 1], dz = b[i + 2] - a[i + 2];
        const double l = k.linearWeight, r = k.angularWeight * quaternionAngle(a, b, i + 3);
        sum += l * l * (dx * dx + dy * dy + dz * dz) + r * r;
        break;
      }
    }
  }
  return std::sqrt(sum);
}

// --- NearestNeighbors ----------------------------------------------------------------------

NearestNeighbors::NearestNeighbors(std::shared_ptr<const ConfigurationMetric> metric)
    : metric_(std::move(metric)) {
  if (!metric_) throw std::invalid_argument("NearestNeighbors: the metric is null");
}

void NearestNeighbors::checkQuery(const Vector& q) const {
  if (q.size() != metric_->model().nq)
    throw std::invalid_argument("nearest neighbours: a configuration of size " +
                                std::to_string(q.size()) +
                                " for a model with nq = " + std::to_string(metric_->model().nq));
}

void NearestNeighbors::add(int id, const Vector& q) {
  if (id < 0) throw std::invalid_argument("nearest neighbours: negative id " + std::to_string(id));
  checkQuery(q);
  if (contains(id))
    throw std::invalid_argument("nearest neighbours: id " + std::to_string(id) +
                                " is already stored");
  const int slot = static_cast<int>(slotIds_.size());
  if (static_cast<std::size_t>(id) >= slotOf_.size()) slotOf_.resize(id + 1, -1);
  slotOf_[id] = slot;
  slotIds_.push_back(id);
  ++size_;
  doAdd(slot, id, q);
}

bool NearestNeighbors::contains(int id) const {
  return id >= 0 && static_cast<std::size_t>(id) < slotOf_.size() && slotOf_[id] >= 0;
}

bool NearestNeighbors::remove(int id) {
  if (!contains(id)) return false;
  const int slot = slotOf_[id];
  slotOf_[id] = -1;
  slotIds_[slot] = -1;
  --size_;
  doRemove(slot);
  return true;
}

void NearestNeighbors::clear() {
  slotIds_.clear();
  slotOf_.clear();
  size_ = 0;
  doClear();
}

std::vector<int> NearestNeighbors::ids() const {
  std::vector<int> out;
  out.reserve(size_);
  for (int id : slotIds_)
    if (id >= 0) out.push_back(id);
  return out;
}

Neighbor NearestNeighbors::nearest(const Vector& q, const NeighborFilter& keep) const {
  checkQuery(q);
  Neighbor best;
  doVisit(
      q,
      [&](const Neighbor& n) {
        best = n;
        return false;
      },
      keep);
  return best;
}

std::vector<Neighbor> NearestNeighbors::nearestK(const Vector& q, std::size_t k,
                                                 const NeighborFilter& keep) const {
  checkQuery(q);
  std::vector<Neighbor> out;
  if (k == 0) return out;
  out.reserve(std::min(k, size_));
  doVisit(
      q,
      [&](const Neighbor& n) {
        out.push_back(n);
        return out.size() < k;
      },
      keep);
  return out;
}

std::vector<Neighbor> NearestNeighbors::withinRadius(const Vector& q, double radius,
                                                     const NeighborFilter& keep) const {
  checkQuery(q);
  if (!(radius >= 0.0))
    throw std::invalid_argument("nearest neighbours: radius " + std::to_string(radius) +
                                " (expected a number >= 0)");
  std::vector<Neighbor> out;
  doVisit(
      q,
      [&](const Neighbor& n) {
        if (n.distance > radius) return false;
        out.push_back(n);
        return true;
      },
      keep);
  return out;
}

void NearestNeighbors::visitInOrder(const Vector& q, const NeighborVisitor& visit,
                                    const NeighborFilter& keep) const {
  checkQuery(q);
  if (!visit) throw std::invalid_argument("nearest neighbours: visitInOrder without a visitor");
  doVisit(q, visit, keep);
}

// --- LinearNearestNeighbors ----------------------------------------------------------------

void LinearNearestNeighbors::doAdd(int slot, int id, const Vector& q) {
  assert(slot == static_cast<int>(points_.size()));
  (void)slot;
  points_.push_back({id, q});
}

void LinearNearestNeighbors::doRemove(int slot) {
  points_[slot].removed = true;
  points_[slot].q = Vector();
}

void LinearNearestNeighbors::doClear() {
  points_.clear();
}

void LinearNearestNeighbors::doRebuild() {}

void LinearNearestNeighbors::doVisit(const Vector& q, const NeighborVisitor& visit,
                                     const NeighborFilter& keep) const {
  std::vector<Neighbor> all;
  all.reserve(points_.size());
  for (const Point& p : points_)
    if (!p.removed && (!keep || keep(p.id))) all.push_back({p.id, metric().distance(p.q, q)});
  // One pass for the nearest (the common query), a sort only when more are asked for.
  if (all.empty()) return;
  auto best = std::min_element(all.begin(), all.end(), before);
  std::iter_swap(all.begin(), best);
  if (!visit(all.front())) return;
  std::sort(all.begin() + 1, all.end(), before);
  for (std::size_t k = 1; k < all.size(); ++k)
    if (!visit(all[k])) return;
}

// --- GnatNearestNeighbors ------------------------------------------------------------------

GnatNearestNeighbors::GnatNearestNeighbors(std::shared_ptr<const ConfigurationMetric> metric)
    : GnatNearestNeighbors(std::move(metric), Options()) {}

GnatNearestNeighbors::GnatNearestNeighbors(std::shared_ptr<const ConfigurationMetric> metric,
                                           Options options)
    : NearestNeighbors(std::move(metric)), options_(options) {
  if (options_.degree < 2)
    throw std::invalid_argument("GNAT degree " + std::to_string(options_.degree) +
                                " (expected >= 2)");
  if (options_.leafCapacity < options_.degree)
    throw std::invalid_argument("GNAT leaf capacity " + std::to_string(options_.leafCapacity) +
                                " (expected >= the degree, " + std::to_string(options_.degree) +
                                ")");
}

void GnatNearestNeighbors::doAdd(int slot, int id, const Vector& q) {
  assert(slot == static_cast<int>(points_.size()));
  (void)slot;
  points_.push_back({id, q});
  insert(slot);
}

void GnatNearestNeighbors::insert(int point) {
  if (nodes_.empty()) nodes_.emplace_back();
  const Vector& x = points_[point].q;
  int n = 0;
  while (!nodes_[n].leaf()) {
    Node& node = nodes_[n];
    const int k = static_cast<int>(node.pivots.size());
    std::vector<double> d(k);
    int closest = 0;
    for (int i = 0; i < k; ++i) {
      d[i] = metric().lowerBound(points_[node.pivots[i]].q, x);
      if (d[i] < d[closest]) closest = i;
    }
    for (int i = 0; i < k; ++i) {
      double& lo = node.low[i * k + closest];
      double& hi = node.high[i * k + closest];
      lo = std::min(lo, d[i]);
      hi = std::max(hi, d[i]);
    }
    n = node.children[closest];
  }
  Node& leaf = nodes_[n];
  leaf.bucket.push_back(point);
  if (static_cast<int>(leaf.bucket.size()) > std::max(options_.leafCapacity, leaf.splitSize))
    split(n);
}

void GnatNearestNeighbors::split(int n) {
  std::vector<int> bucket = std::move(nodes_[n].bucket);
  nodes_[n].bucket.clear();
  const int m = static_cast<int>(bucket.size());
  // Farthest-first pivots: each the point farthest from those chosen, so the children cover
  // the leaf's spread.
  std::vector<int> pivots{0};
  std::vector<double> gap(m);
  for (int p = 0; p < m; ++p)
    gap[p] = metric().lowerBound(points_[bucket[0]].q, points_[bucket[p]].q);
  while (static_cast<int>(pivots.size()) < std::min(options_.degree, m)) {
    const int far = static_cast<int>(std::max_element(gap.begin(), gap.end()) - gap.begin());
    if (gap[far] <= 0.0) break;  // the rest coincide with pivots
    pivots.push_back(far);
    for (int p = 0; p < m; ++p)
      gap[p] = std::min(gap[p], metric().lowerBound(points_[bucket[far]].q, points_[bucket[p]].q));
  }
  const int k = static_cast<int>(pivots.size());
  if (k < 2) {
    // Coincident points: no split separates them; try again when the leaf has doubled.
    nodes_[n].bucket = std::move(bucket);
    nodes_[n].splitSize = 2 * m;
    return;
  }
  // Every point to its closest pivot, and the (pivot, child) ranges.
  std::vector<double> low(k * k, kInfinity), high(k * k, -kInfinity);
  std::vector<std::vector<int>> members(k);
  std::vector<double> d(k);
  for (int p = 0; p < m; ++p) {
    int closest = 0;
    for (int i = 0; i < k; ++i) {
      d[i] = metric().lowerBound(points_[bucket[pivots[i]]].q, points_[bucket[p]].q);
      if (d[i] < d[closest]) closest = i;
    }
    members[closest].push_back(bucket[p]);
    for (int i = 0; i < k; ++i) {
      low[i * k + closest] = std::min(low[i * k + closest], d[i]);
      high[i * k + closest] = std::max(high[i * k + closest], d[i]);
    }
  }
  std::vector<int> children(k);
  for (int i = 0; i < k; ++i) {
    children[i] = static_cast<int>(nodes_.size());
    nodes_.emplace_back();
    nodes_.back().bucket = std::move(members[i]);
  }
  Node& node = nodes_[n];
  node.pivots.resize(k);
  for (int i = 0; i < k; ++i) node.pivots[i] = bucket[pivots[i]];
  node.children = children;
  node.low = std::move(low);
  node.high = std::move(high);
  for (int c : children)
    if (static_cast<int>(nodes_[c].bucket.size()) > options_.leafCapacity) split(c);
}

void GnatNearestNeighbors::doRemove(int slot) {
  points_[slot].removed = true;
  ++removed_;
  if (removed_ > size()) doRebuild();
}

void GnatNearestNeighbors::doClear() {
  points_.clear();
  nodes_.clear();
  removed_ = 0;
}

void GnatNearestNeighbors::doRebuild() {
  nodes_.clear();
  removed_ = 0;
  for (int p = 0; p < static_cast<int>(points_.size()); ++p) {
    if (points_[p].removed) {
      points_[p].q = Vector();  // no longer a pivot
      continue;
    }
    insert(p);
  }
}

void GnatNearestNeighbors::doVisit(const Vector& q, const NeighborVisitor& visit,
                                   const NeighborFilter& keep) const {
  if (nodes_.empty()) return;
  // Best-first: nodes keyed by a lower bound of their points' distances; points first by
  // their lowerBound (cheaper than the distance), then, once that is the smallest key, by
  // their distance. At equal keys nodes come first, then bounded points, then points by id,
  // so points come out in (distance, id) order and only those that could be next are
  // measured.
  enum class Kind { Node, Bounded, Point };
  struct Entry {
    double key;
    Kind kind;
    int index;  ///< node or point index
    int id;     ///< point id (0 for nodes)
  };
  auto later = [](const Entry& a, const Entry& b) {
    if (a.key != b.key) return a.key > b.key;
    if (a.kind != b.kind) return a.kind > b.kind;
    return a.id > b.id;
  };
  std::priority_queue<Entry, std::vector<Entry>, decltype(later)> queue(later);
  queue.push({0.0, Kind::Node, 0, 0});
  std::vector<double> d;
  while (!queue.empty()) {
    const Entry e = queue.top();
    queue.pop();
    if (e.kind == Kind::Point) {
      if (!visit({e.id, e.key})) return;
      continue;
    }
    if (e.kind == Kind::Bounded) {
      queue.push({metric().distance(points_[e.index].q, q), Kind::Point, e.index, e.id});
      continue;
    }
    const Node& node = nodes_[e.index];
    if (node.leaf()) {
      for (int p : node.bucket) {
        const Point& point = points_[p];
        if (point.removed || (keep && !keep(point.id))) continue;
        const double bound = metric().lowerBound(point.q, q);
        queue.push({std::max(e.key, bound - kRelativeSlack * bound - kAbsoluteSlack), Kind::Bounded,
                    p, point.id});
      }
      continue;
    }
    const int k = static_cast<int>(node.pivots.size());
    d.resize(k);
    for (int i = 0; i < k; ++i) d[i] = metric().lowerBound(points_[node.pivots[i]].q, q);
    for (int j = 0; j < k; ++j) {
      if (node.high[j * k + j] < 0.0) continue;  // an empty child
      double bound = e.key;
      for (int i = 0; i < k; ++i) {
        const double lo = node.low[i * k + j], hi = node.high[i * k + j];
        const double slack = kRelativeSlack * (d[i] + hi) + kAbsoluteSlack;
        bound = std::max(bound, std::max(d[i] - hi, lo - d[i]) - slack);
      }
      queue.push({bound, Kind::Node, node.children[j], 0});
    }
  }
}

}  // namespace afford
