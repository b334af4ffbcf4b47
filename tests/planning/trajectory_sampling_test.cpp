// Sampling a trajectory between its samples (planning/trajectory_sampling.hpp) on a model with
// every joint type: between two samples the configuration lies on the Lie-group geodesic
// (q0 ⊕ α·v with v = q1 ⊖ q0, checked through difference), samples are hit exactly, times
// are clamped, a repeated time gives the later sample, and bad input throws.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "afford/planning/trajectory_sampling.hpp"
#include "test_support.hpp"

namespace afford {
namespace {

struct Samples {
  std::vector<double> times;
  std::vector<Vector> configurations;
  std::vector<Vector> steps;  ///< steps[k] = configurations[k + 1] ⊖ configurations[k]
};

// Three samples at 0, 0.4 and 1.4 s, each step a random tangent vector small enough for the
// geodesic to be unique (rotations well below pi).
Samples threeSamples(const Model& model, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-0.3, 0.3);
  Samples s;
  s.times = {0.0, 0.4, 1.4};
  Vector q = randomConfiguration(model, rng);
  s.configurations.push_back(q);
  for (int k = 0; k < 2; ++k) {
    Vector v(model.nv);
    for (int i = 0; i < model.nv; ++i) v[i] = u(rng);
    q = integrate(model, q, v);
    s.configurations.push_back(q);
    s.steps.push_back(v);
  }
  return s;
}

TEST(TrajectorySampling, BetweenSamplesTheConfigurationIsOnTheLieGroupGeodesic) {
  const auto model = test::allJointTypesModel();
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    SCOPED_TRACE(seed);
    const Samples s = threeSamples(*model, seed);
    for (std::size_t k = 0; k < 2; ++k)
      for (double alpha : {0.1, 0.25, 0.5, 0.9}) {
        const double t = s.times[k] + alpha * (s.times[k + 1] - s.times[k]);
        const Vector q = configurationAt(*model, s.times, s.configurations, t);
        EXPECT_TRUE(isNormalized(*model, q, 1e-12));
        // q0 ⊖ q(t) is alpha times the step: the interpolation moves along the geodesic at
        // constant speed, including the rotations of the planar, continuous and floating
        // joints (a component-wise interpolation of cos/sin or quaternions would not).
        const Vector moved = difference(*model, s.configurations[k], q);
        EXPECT_LT((moved - alpha * s.steps[k]).norm(), 1e-10) << "k " << k << " alpha " << alpha;
      }
  }
}

TEST(TrajectorySampling, SamplesAreHitExactlyAndTimesAreClampedToTheTrajectory) {
  const auto model = test::allJointTypesModel();
  const Samples s = threeSamples(*model, 7);
  for (std::size_t k = 0; k < s.times.size(); ++k)
    EXPECT_LT(difference(*model, s.configurations[k],
                         configurationAt(*model, s.times, s.configurations, s.times[k]))
                  .norm(),
              1e-12)
        << k;
  EXPECT_EQ(configurationAt(*model, s.times, s.configurations, -5.0), s.configurations.front());
  EXPECT_EQ(configurationAt(*model, s.times, s.configurations, 99.0), s.configurations.back());
  // One sample: that sample at every time.
  const std::vector<double> one{0.0};
  const std::vector<Vector> q{s.configurations[1]};
  EXPECT_EQ(configurationAt(*model, one, q, 3.0), s.configurations[1]);
}

TEST(TrajectorySampling, AtARepeatedTimeTheLaterSampleHolds) {
  const auto model = test::allJointTypesModel();
  const Samples s = threeSamples(*model, 11);
  // A dwell of zero duration repeats its time: the motion jumps there (a finger snapping).
  const std::vector<double> times{0.0, 0.5, 0.5, 1.0};
  const std::vector<Vector> qs{s.configurations[0], s.configurations[1], s.configurations[2],
                               s.configurations[0]};
  EXPECT_EQ(sampleIndexAt(times, 0.5), 2u);
  EXPECT_LT(difference(*model, s.configurations[2], configurationAt(*model, times, qs, 0.5)).norm(),
            1e-12);
}

TEST(TrajectorySampling, TheSampleIndexIsTheLastSampleAtOrBeforeTheTime) {
  const std::vector<double> times{0.0, 0.4, 1.4};
  EXPECT_EQ(sampleIndexAt(times, -1.0), 0u);
  EXPECT_EQ(sampleIndexAt(times, 0.0), 0u);
  EXPECT_EQ(sampleIndexAt(times, 0.39), 0u);
  EXPECT_EQ(sampleIndexAt(times, 0.4), 1u);
  EXPECT_EQ(sampleIndexAt(times, 1.0), 1u);
  EXPECT_EQ(sampleIndexAt(times, 1.4), 2u);
  EXPECT_EQ(sampleIndexAt(times, std::numeric_limits<double>::infinity()), 2u);
  EXPECT_EQ(sampleIndexAt(times, -std::numeric_limits<double>::infinity()), 0u);
}

TEST(TrajectorySampling, BadInputIsRefusedNamingWhatIsWrong) {
  const auto model = test::allJointTypesModel();
  const Samples s = threeSamples(*model, 5);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_THROW(sampleIndexAt(s.times, nan), std::invalid_argument);
  EXPECT_THROW(sampleIndexAt(std::vector<double>(), 0.0), std::invalid_argument);
  EXPECT_THROW(configurationAt(*model, s.times, s.configurations, nan), std::invalid_argument);
  EXPECT_THROW(configurationAt(*model, s.times, s.configurations, inf), std::invalid_argument);
  EXPECT_THROW(configurationAt(*model, {}, {}, 0.0), std::invalid_argument);
  try {
    configurationAt(*model, s.times,
                    std::vector<Vector>(s.configurations.begin(), s.configurations.begin() + 2),
                    0.1);
    FAIL() << "a configuration count unlike the time count was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("2 configurations for 3 sample times"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace afford
