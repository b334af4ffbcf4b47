/// @file nearest_neighbors.hpp
/// Exact nearest-neighbour queries over configurations under the Lie-group distance of
/// model/configuration.hpp (`distance(model, x, q, weights)`): the k nearest, those within a
/// radius, and all of them in order of distance, each optionally filtered by a predicate on the
/// id. Planners keep one index per tree or connected component and query it instead of
/// scanning their nodes.
///
/// Two implementations share the interface (as OMPL's NearestNeighbors does):
/// - GnatNearestNeighbors, a Geometric Near-neighbor Access Tree (Brin, "Near neighbor search
///   in large metric spaces", VLDB 1995; the structure of OMPL's NearestNeighborsGNAT), built
///   incrementally;
/// - LinearNearestNeighbors, a scan of every point: the reference the tests compare the tree
///   against, and the faster choice below a few hundred points.
///
/// Results are exact and identical between implementations: neighbours come in increasing
/// (distance, id) order, the distance being `distance(model, x, q, weights)` with the stored
/// point x first, bit for bit the value a linear scan computes.
///
/// The Lie-group distance is not a metric on SE(3) or SE(2) (the norm of log6 of the relative
/// pose breaks the triangle inequality), so the tree is built and pruned with
/// ConfigurationMetric::lowerBound, a true metric no larger than the distance, and every
/// candidate is then ranked by the distance itself.
///
/// Thread safety: const member functions (the queries) may run concurrently on one index;
/// add, remove, clear and rebuild need exclusive access.
#pragma once

#include <cstddef>
#include <functional>
#include <memory>
#include <vector>

#include "afford/model/model.hpp"

namespace afford {

/// A stored point returned by a query.
struct Neighbor {
  int id = -1;
  double distance = 0.0;
};

/// The configuration distance and a metric lower bound of it, for one model and weights.
/// Immutable; thread-safe.
class ConfigurationMetric {
 public:
  /// `weights`: per velocity coordinate (size model->nv) or empty for all ones; throws
  /// std::invalid_argument naming the sizes otherwise, or when `model` is null.
  explicit ConfigurationMetric(std::shared_ptr<const Model> model, Vector weights = Vector());

  /// distance(model, a, b, weights). Sizes are not checked here (NearestNeighbors checks).
  double distance(const Vector& a, const Vector& b) const;
  /// A metric (symmetric, triangle inequality) with lowerBound(a, b) <= distance(a, b):
  /// R^n and SO(2) coordinates count as in distance(); SE(3) and SE(2) joints count their
  /// rotation angle times the smallest of their angular weights and their translation
  /// distance times the smallest of their linear weights (the translation part of log6 is at
  /// least as long as the translation: the left Jacobian of SO(3) has singular values
  /// 1 and sinc(theta/2) <= 1).
  double lowerBound(const Vector& a, const Vector& b) const;

  const Model& model() const { return *model_; }
  const std::shared_ptr<const Model>& sharedModel() const { return model_; }
  const Vector& weights() const { return weights_; }

 private:
  struct Block {
    enum class Kind { Line, Angle, Planar, Floating } kind;
    int idxQ = 0;
    double weight = 1.0;         ///< Line, Angle
    double linearWeight = 1.0;   ///< Planar, Floating: smallest translation weight
    double angularWeight = 1.0;  ///< Planar, Floating: smallest rotation weight
  };
  std::shared_ptr<const Model> model_;
  Vector weights_;
  std::vector<Block> blocks_;
};

/// Keep-predicate of a filtered query: the point with this id is a candidate when it returns
/// true. Called at most once per stored point and query, from the querying thread.
using NeighborFilter = std::function<bool(int id)>;
/// Visitor of visitInOrder: receives neighbours in increasing (distance, id) order and returns
/// false to stop.
using NeighborVisitor = std::function<bool(const Neighbor&)>;

/// The index interface: checked non-virtual entry points over implementation hooks.
class NearestNeighbors {
 public:
  explicit NearestNeighbors(std::shared_ptr<const ConfigurationMetric> metric);
  virtual ~NearestNeighbors() = default;
  NearestNeighbors(const NearestNeighbors&) = delete;
  NearestNeighbors& operator=(const NearestNeighbors&) = delete;

  const ConfigurationMetric& metric() const { return *metric_; }
  const std::shared_ptr<const ConfigurationMetric>& sharedMetric() const { return metric_; }

  /// Stores configuration q (copied) under `id`. Throws std::invalid_argument when id is
  /// negative or already stored, or q does not have model().nq coordinates.
  void add(int id, const Vector& q);
  /// Removes the point stored under id; returns false when there is none.
  bool remove(int id);
  /// Removes every point.
  void clear();
  /// Reorganizes the index over the points it holds (the GNAT drops removed points and
  /// rebalances); queries return the same results before and after.
  void rebuild() { doRebuild(); }

  std::size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  bool contains(int id) const;
  /// Ids stored, in insertion order.
  std::vector<int> ids() const;

  /// The nearest kept point, or id -1 when there is none.
  Neighbor nearest(const Vector& q, const NeighborFilter& keep = {}) const;
  /// The k nearest kept points (fewer when fewer are kept), in (distance, id) order.
  std::vector<Neighbor> nearestK(const Vector& q, std::size_t k,
                                 const NeighborFilter& keep = {}) const;
  /// Kept points at distance <= radius, in (distance, id) order. Throws
  /// std::invalid_argument for a negative or NaN radius.
  std::vector<Neighbor> withinRadius(const Vector& q, double radius,
                                     const NeighborFilter& keep = {}) const;
  /// Visits kept points in (distance, id) order until `visit` returns false. The cost grows
  /// with the number visited: a GNAT only computes the distances it needs to be sure of the
  /// next point.
  void visitInOrder(const Vector& q, const NeighborVisitor& visit,
                    const NeighborFilter& keep = {}) const;

 protected:
  /// A point as implementations store it, by slot.
  struct Point {
    int id;
    Vector q;
    bool removed = false;
  };
  /// `slot` numbers points 0, 1, 2... in insertion order (stable until rebuild or clear).
  virtual void doAdd(int slot, int id, const Vector& q) = 0;
  virtual void doRemove(int slot) = 0;
  virtual void doClear() = 0;
  virtual void doRebuild() = 0;
  /// Preconditions: q has nq coordinates; `keep` may be empty (keep all).
  virtual void doVisit(const Vector& q, const NeighborVisitor& visit,
                       const NeighborFilter& keep) const = 0;

 private:
  void checkQuery(const Vector& q) const;
  std::shared_ptr<const ConfigurationMetric> metric_;
  std::vector<int> slotIds_;  ///< per slot: id, or -1 once removed
  std::vector<int> slotOf_;   ///< per id: slot, or -1
  std::size_t size_ = 0;
};

/// A scan of every stored point: O(n) distances per query (O(n log n) for visitInOrder, which
/// sorts), O(1) insertion.
class LinearNearestNeighbors final : public NearestNeighbors {
 public:
  using NearestNeighbors::NearestNeighbors;

 protected:
  void doAdd(int slot, int id, const Vector& q) override;
  void doRemove(int slot) override;
  void doClear() override;
  void doRebuild() override;
  void doVisit(const Vector& q, const NeighborVisitor& visit,
               const NeighborFilter& keep) const override;

 private:
  std::vector<Point> points_;
};

/// GNAT: internal nodes hold `degree` pivots, each the centre of one child, and for every
/// (pivot, child) pair the range of lowerBound distances from the pivot to the child's
/// points; leaves hold up to `leafCapacity` points and split (farthest-first pivots) when
/// they overflow. A query is a best-first search (Hjaltason & Samet) over nodes keyed by
/// the lower bound the ranges give and points keyed by their distance, so points come out in
/// exact order.
///
/// Complexity: insertion O(degree x depth) lowerBound evaluations plus an amortized split;
/// a k-nearest query on configurations of low intrinsic dimension is typically
/// O(degree x log n) bounds and a few leaves of distances, O(n) at worst (dispersed data,
/// selective filters). Memory O(n (nq + 1) + nodes x degree^2). Removal marks the point;
/// rebuild() (called automatically once half the points are removed) drops them.
class GnatNearestNeighbors final : public NearestNeighbors {
 public:
  struct Options {
    int degree = 8;         ///< pivots per internal node, >= 2
    int leafCapacity = 32;  ///< points in a leaf before it splits, >= degree
  };
  explicit GnatNearestNeighbors(std::shared_ptr<const ConfigurationMetric> metric);
  /// Throws std::invalid_argument naming the option that is out of range.
  GnatNearestNeighbors(std::shared_ptr<const ConfigurationMetric> metric, Options options);

 protected:
  void doAdd(int slot, int id, const Vector& q) override;
  void doRemove(int slot) override;
  void doClear() override;
  void doRebuild() override;
  void doVisit(const Vector& q, const NeighborVisitor& visit,
               const NeighborFilter& keep) const override;

 private:
  struct Node {
    std::vector<int> bucket;    ///< leaf: point indices
    std::vector<int> pivots;    ///< internal: point indices, one per child
    std::vector<int> children;  ///< internal: node indices
    /// internal, degree x degree row-major: [i * degree + j] bounds lowerBound(pivot i, x)
    /// over the points x of child j.
    std::vector<double> low, high;
    /// leaf: size past which it splits, when above leafCapacity (coincident points)
    int splitSize = 0;
    bool leaf() const { return children.empty(); }
  };
  void insert(int point);
  void split(int node);
  Options options_;
  std::vector<Point> points_;
  std::vector<Node> nodes_;
  std::size_t removed_ = 0;
};

}  // namespace afford
