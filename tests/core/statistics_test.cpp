#include "afford/math/statistics.hpp"

#include <gtest/gtest.h>

namespace afford {
namespace {

TEST(Statistics, MeanAndMedianOfOddEvenAndEmptySamples) {
  EXPECT_DOUBLE_EQ(mean({}), 0.0);
  EXPECT_DOUBLE_EQ(median({}), 0.0);
  EXPECT_DOUBLE_EQ(mean({1.0, 2.0, 6.0}), 3.0);
  EXPECT_DOUBLE_EQ(median({6.0, 1.0, 2.0}), 2.0);        // unsorted input
  EXPECT_DOUBLE_EQ(median({4.0, 1.0, 3.0, 10.0}), 3.5);  // mean of the middle two
}

}  // namespace
}  // namespace afford
