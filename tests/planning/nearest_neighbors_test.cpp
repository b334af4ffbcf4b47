// Nearest-neighbour indices (core/include/afford/planning/nearest_neighbors.hpp): one contract
// suite that every implementation runs against a brute-force ranking written here, on a
// composite configuration space with SE(2), R, SO(2) and SE(3) parts; the GNAT against the
// linear scan on clustered data and with degenerate tree options; the metric lower bound.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "afford/model/configuration.hpp"
#include "afford/planning/nearest_neighbors.hpp"
#include "test_support.hpp"

namespace afford {
namespace {

std::shared_ptr<const ConfigurationMetric> compositeMetric(bool weighted) {
  const auto model = test::allJointTypesModel();
  Vector weights;
  if (weighted) {
    std::mt19937_64 rng(99);
    std::uniform_real_distribution<double> u(0.2, 3.0);
    weights.resize(model->nv);
    for (int k = 0; k < model->nv; ++k) weights[k] = u(rng);
  }
  return std::make_shared<ConfigurationMetric>(model, weights);
}

/// Configurations the way a planner's tree has them: short random walks from a few seeds, so
/// the data are clustered and many distances are small.
std::vector<Vector> clusteredConfigurations(const Model& model, int n, std::mt19937_64& rng) {
  std::vector<Vector> out;
  std::uniform_real_distribution<double> step(0.0, 0.15);
  while (static_cast<int>(out.size()) < n) {
    Vector q = randomConfiguration(model, rng);
    for (int k = 0; k < 50 && static_cast<int>(out.size()) < n; ++k) {
      out.push_back(q);
      q = interpolate(model, q, randomConfiguration(model, rng), step(rng));
    }
  }
  return out;
}

/// Every point ranked by (distance, id), the distance with the stored point first.
std::vector<Neighbor> bruteForce(const ConfigurationMetric& metric, const std::vector<Vector>& qs,
                                 const Vector& q, const NeighborFilter& keep = {}) {
  std::vector<Neighbor> all;
  for (int id = 0; id < static_cast<int>(qs.size()); ++id)
    if (qs[id].size() > 0 && (!keep || keep(id)))
      all.push_back({id, distance(metric.model(), qs[id], q, metric.weights())});
  std::sort(all.begin(), all.end(), [](const Neighbor& a, const Neighbor& b) {
    return a.distance < b.distance || (a.distance == b.distance && a.id < b.id);
  });
  return all;
}

void expectSame(const std::vector<Neighbor>& expected, const std::vector<Neighbor>& got,
                const std::string& what) {
  ASSERT_EQ(expected.size(), got.size()) << what;
  for (std::size_t k = 0; k < got.size(); ++k) {
    EXPECT_EQ(expected[k].id, got[k].id) << what << " rank " << k;
    EXPECT_EQ(expected[k].distance, got[k].distance) << what << " rank " << k;
  }
}

template <class Index>
std::unique_ptr<NearestNeighbors> makeIndex(std::shared_ptr<const ConfigurationMetric> metric) {
  return std::make_unique<Index>(std::move(metric));
}

template <class Index>
class NearestNeighborsContract : public ::testing::Test {};
using Implementations = ::testing::Types<LinearNearestNeighbors, GnatNearestNeighbors>;
TYPED_TEST_SUITE(NearestNeighborsContract, Implementations);

TYPED_TEST(NearestNeighborsContract, EmptyIndexHasNoNeighbours) {
  const auto metric = compositeMetric(false);
  const auto index = makeIndex<TypeParam>(metric);
  const Vector q = metric->model().neutralConfiguration();
  EXPECT_TRUE(index->empty());
  EXPECT_EQ(index->nearest(q).id, -1);
  EXPECT_TRUE(index->nearestK(q, 3).empty());
  EXPECT_TRUE(index->withinRadius(q, 10.0).empty());
}

TYPED_TEST(NearestNeighborsContract, BadInputIsRefusedWithTheValue) {
  const auto metric = compositeMetric(false);
  const auto index = makeIndex<TypeParam>(metric);
  const Vector q = metric->model().neutralConfiguration();
  index->add(3, q);
  auto message = [](const std::function<void()>& f) -> std::string {
    try {
      f();
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_NE(message([&] { index->add(3, q); }).find("id 3"), std::string::npos);
  EXPECT_NE(message([&] { index->add(-1, q); }).find("-1"), std::string::npos);
  EXPECT_NE(message([&] { index->add(4, Vector::Zero(2)); }).find("size 2"), std::string::npos);
  EXPECT_NE(message([&] { index->nearest(Vector::Zero(5)); }).find("size 5"), std::string::npos);
  EXPECT_NE(message([&] { index->withinRadius(q, -1.0); }).find("radius"), std::string::npos);
  EXPECT_EQ(index->size(), 1u);
}

TYPED_TEST(NearestNeighborsContract, QueriesMatchBruteForceOnACompositeSpace) {
  for (const bool weighted : {false, true}) {
    const auto metric = compositeMetric(weighted);
    const Model& model = metric->model();
    std::mt19937_64 rng(weighted ? 5 : 4);
    const std::vector<Vector> qs = clusteredConfigurations(model, 1500, rng);
    const auto index = makeIndex<TypeParam>(metric);
    for (int id = 0; id < static_cast<int>(qs.size()); ++id) index->add(id, qs[id]);
    ASSERT_EQ(index->size(), qs.size());
    for (int trial = 0; trial < 40; ++trial) {
      // Queries off the data and on it (a stored point is its own nearest, at distance 0).
      const Vector q = trial % 4 == 0 ? qs[trial * 7] : randomConfiguration(model, rng);
      const std::vector<Neighbor> all = bruteForce(*metric, qs, q);
      const std::string what =
          std::string(weighted ? "weighted" : "unweighted") + " trial " + std::to_string(trial);
      const Neighbor n = index->nearest(q);
      EXPECT_EQ(n.id, all.front().id) << what;
      EXPECT_EQ(n.distance, all.front().distance) << what;
      for (std::size_t k : {1u, 7u, 40u})
        expectSame({all.begin(), all.begin() + k}, index->nearestK(q, k),
                   what + " k " + std::to_string(k));
      const double radius = all[25].distance;
      std::vector<Neighbor> inside;
      for (const Neighbor& x : all)
        if (x.distance <= radius) inside.push_back(x);
      expectSame(inside, index->withinRadius(q, radius), what + " radius");
    }
  }
}

TYPED_TEST(NearestNeighborsContract, FilteredQueriesAndVisitingInOrderMatchBruteForce) {
  const auto metric = compositeMetric(true);
  std::mt19937_64 rng(6);
  const std::vector<Vector> qs = clusteredConfigurations(metric->model(), 800, rng);
  const auto index = makeIndex<TypeParam>(metric);
  for (int id = 0; id < static_cast<int>(qs.size()); ++id) index->add(id, qs[id]);
  // A selective filter (one point in 13) and a broad one.
  for (const int modulus : {13, 2}) {
    const NeighborFilter keep = [modulus](int id) { return id % modulus == 1; };
    for (int trial = 0; trial < 10; ++trial) {
      const Vector q = randomConfiguration(metric->model(), rng);
      const std::vector<Neighbor> all = bruteForce(*metric, qs, q, keep);
      const std::string what = "modulus " + std::to_string(modulus);
      EXPECT_EQ(index->nearest(q, keep).id, all.front().id) << what;
      expectSame({all.begin(), all.begin() + 5}, index->nearestK(q, 5, keep), what);
      std::vector<Neighbor> visited;
      index->visitInOrder(
          q,
          [&](const Neighbor& n) {
            visited.push_back(n);
            return true;
          },
          keep);
      expectSame(all, visited, what + " visit");
    }
  }
  // Nothing kept: no neighbour.
  EXPECT_EQ(index->nearest(qs[0], [](int) { return false; }).id, -1);
}

TYPED_TEST(NearestNeighborsContract, RemovedPointsAreNotReturnedAndRebuildKeepsResults) {
  const auto metric = compositeMetric(false);
  std::mt19937_64 rng(7);
  std::vector<Vector> qs = clusteredConfigurations(metric->model(), 600, rng);
  const auto index = makeIndex<TypeParam>(metric);
  for (int id = 0; id < static_cast<int>(qs.size()); ++id) index->add(id, qs[id]);
  // Remove two points in three (past half: the GNAT rebuilds on the way).
  for (int id = 0; id < static_cast<int>(qs.size()); ++id)
    if (id % 3 != 0) {
      EXPECT_TRUE(index->remove(id));
      qs[id] = Vector();
    }
  EXPECT_FALSE(index->remove(1));
  EXPECT_FALSE(index->contains(1));
  EXPECT_TRUE(index->contains(3));
  EXPECT_EQ(index->size(), 200u);
  const std::vector<int> ids = index->ids();
  ASSERT_EQ(ids.size(), 200u);
  for (std::size_t k = 0; k < ids.size(); ++k) EXPECT_EQ(ids[k], static_cast<int>(3 * k));
  for (int pass = 0; pass < 2; ++pass) {
    for (int trial = 0; trial < 10; ++trial) {
      const Vector q = randomConfiguration(metric->model(), rng);
      const std::vector<Neighbor> all = bruteForce(*metric, qs, q);
      expectSame({all.begin(), all.begin() + 10}, index->nearestK(q, 10),
                 "pass " + std::to_string(pass));
    }
    index->rebuild();
  }
  // A removed id can be stored again; clear empties.
  index->add(1, qs[0]);
  EXPECT_LT(index->nearest(qs[0]).distance, 1e-12);
  index->clear();
  EXPECT_TRUE(index->empty());
  EXPECT_EQ(index->nearest(qs[0]).id, -1);
}

// Roadmaps hold coincident configurations (a short edge projected twice from the same node):
// ties are broken by id.
TYPED_TEST(NearestNeighborsContract, CoincidentPointsComeInIdOrder) {
  const auto metric = compositeMetric(false);
  std::mt19937_64 rng(8);
  const Vector a = randomConfiguration(metric->model(), rng);
  const Vector b = randomConfiguration(metric->model(), rng);
  const auto index = makeIndex<TypeParam>(metric);
  std::vector<Vector> qs;
  for (int id = 0; id < 300; ++id) {
    qs.push_back(id % 3 == 0 ? b : a);
    index->add(id, qs.back());
  }
  const std::vector<Neighbor> got = index->nearestK(a, 250);
  expectSame(bruteForce(*metric, qs, a), index->nearestK(a, 300), "all");
  ASSERT_EQ(got.size(), 250u);
  EXPECT_EQ(got[0].id, 1);
  EXPECT_EQ(got[1].id, 2);
  EXPECT_EQ(got[2].id, 4);
}

// The tree's own shapes: smallest degree and leaves (deep trees, many splits) and a wide one,
// on 4000 clustered points, against the linear scan.
TEST(GnatNearestNeighbors, MatchesTheLinearScanForEveryTreeShape) {
  const auto metric = compositeMetric(true);
  std::mt19937_64 rng(9);
  const std::vector<Vector> qs = clusteredConfigurations(metric->model(), 4000, rng);
  LinearNearestNeighbors linear(metric);
  for (int id = 0; id < static_cast<int>(qs.size()); ++id) linear.add(id, qs[id]);
  for (const auto& [degree, leaf] : {std::pair{2, 2}, std::pair{4, 8}, std::pair{16, 64}}) {
    GnatNearestNeighbors gnat(metric, {degree, leaf});
    for (int id = 0; id < static_cast<int>(qs.size()); ++id) gnat.add(id, qs[id]);
    for (int trial = 0; trial < 30; ++trial) {
      const Vector q = randomConfiguration(metric->model(), rng);
      const std::string what =
          "degree " + std::to_string(degree) + " trial " + std::to_string(trial);
      expectSame(linear.nearestK(q, 15), gnat.nearestK(q, 15), what);
      const double r = linear.nearestK(q, 60).back().distance;
      expectSame(linear.withinRadius(q, r), gnat.withinRadius(q, r), what + " radius");
    }
  }
  EXPECT_THROW(GnatNearestNeighbors(metric, {1, 4}), std::invalid_argument);
  EXPECT_THROW(GnatNearestNeighbors(metric, {8, 4}), std::invalid_argument);
}

// What the tree prunes with: a metric no larger than the configuration distance, including
// rotations near pi and coincident rotations.
TEST(ConfigurationMetric, LowerBoundIsAMetricBelowTheDistance) {
  for (const bool weighted : {false, true}) {
    const auto metric = compositeMetric(weighted);
    const Model& model = metric->model();
    std::mt19937_64 rng(10);
    std::vector<Vector> qs = clusteredConfigurations(model, 300, rng);
    for (int k = 0; k < 100; ++k) qs.push_back(randomConfiguration(model, rng));
    for (std::size_t k = 0; k + 2 < qs.size(); ++k) {
      const Vector &a = qs[k], &b = qs[k + 1], &c = qs[(k * 37 + 11) % qs.size()];
      const double ab = metric->lowerBound(a, b);
      // Up to rounding of the two formulas (1e-13 seen on tiny rotations), well inside the
      // allowance the tree prunes with (1e-9).
      EXPECT_LE(ab, metric->distance(a, b) + 1e-11) << k;
      EXPECT_NEAR(ab, metric->lowerBound(b, a), 1e-12 * (1 + ab)) << k;
      EXPECT_LE(metric->lowerBound(a, c), ab + metric->lowerBound(b, c) + 1e-11) << k;
      EXPECT_NEAR(metric->lowerBound(a, a), 0.0, 1e-12);
    }
  }
  // Pure R^n and SO(2) parts: the bound is the distance itself.
  const std::vector<JointType> types{JointType::Revolute, JointType::Continuous,
                                     JointType::Prismatic};
  ModelBuilder builder;
  builder.add("c", test::serialChain("c", types, {SE3(), SE3(), SE3()},
                                     {Vector3::UnitZ(), Vector3::UnitY(), Vector3::UnitX()}));
  const ConfigurationMetric chain(builder.build());
  std::mt19937_64 rng(3);
  for (int k = 0; k < 50; ++k) {
    const Vector a = randomConfiguration(chain.model(), rng),
                 b = randomConfiguration(chain.model(), rng);
    EXPECT_NEAR(chain.lowerBound(a, b), chain.distance(a, b), 1e-12);
  }
  EXPECT_THROW(ConfigurationMetric(nullptr), std::invalid_argument);
  EXPECT_THROW(ConfigurationMetric(test::allJointTypesModel(), Vector::Ones(2)),
               std::invalid_argument);
}

}  // namespace
}  // namespace afford
