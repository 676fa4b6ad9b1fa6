/// The one set of sample statistics (core/statistics.hpp): median, type-7 quantile, maximum.
#include <gtest/gtest.h>

#include <limits>
#include <stdexcept>
#include <vector>

#include "motomu/core/statistics.hpp"

namespace motomu {
namespace {

TEST(Statistics, MedianOfOddAndEvenCounts) {
  EXPECT_FALSE(median({}).has_value());
  EXPECT_EQ(*median({3.0, 1.0, 2.0}), 2.0);
  EXPECT_EQ(*median({4.0, 1.0, 2.0, 3.0}), 2.5);  // the mean of the two middle values
  EXPECT_EQ(*median({5.0}), 5.0);
}

TEST(Statistics, MaxOf) {
  EXPECT_FALSE(maxOf({}).has_value());
  EXPECT_EQ(*maxOf({1.0, 7.0, 2.0}), 7.0);
}

TEST(Statistics, QuantileInterpolatesLinearlyBetweenOrderStatistics) {
  // Sorted 10, 20, 30, 40, 50 (given unsorted): h = q (n - 1).
  const std::vector<double> v = {40.0, 10.0, 50.0, 30.0, 20.0};
  EXPECT_EQ(*quantile(v, 0.0), 10.0);
  EXPECT_EQ(*quantile(v, 1.0), 50.0);
  EXPECT_EQ(*quantile(v, 0.5), 30.0);
  EXPECT_DOUBLE_EQ(*quantile(v, 0.9), 46.0);   // h = 3.6: 40 + 0.6 (50 - 40)
  EXPECT_DOUBLE_EQ(*quantile(v, 0.1), 14.0);   // h = 0.4: 10 + 0.4 (20 - 10)
  EXPECT_DOUBLE_EQ(*quantile(v, 0.99), 49.6);  // h = 3.96, not rounded to the nearest rank
  EXPECT_EQ(*quantile({7.0}, 0.3), 7.0);
  EXPECT_FALSE(quantile({}, 0.5).has_value());
}

TEST(Statistics, QuantileAtOneHalfIsTheMedian) {
  const std::vector<double> even = {0.3, 1.7, 0.9, 2.2, 5.1, 0.4};
  const std::vector<double> odd = {0.3, 1.7, 0.9, 2.2, 5.1};
  EXPECT_DOUBLE_EQ(*quantile(even, 0.5), *median(even));
  EXPECT_DOUBLE_EQ(*quantile(odd, 0.5), *median(odd));
}

TEST(Statistics, QuantileRefusesAProbabilityOutsideTheUnitInterval) {
  EXPECT_THROW(quantile({1.0, 2.0}, -0.1), std::invalid_argument);
  EXPECT_THROW(quantile({1.0, 2.0}, 1.5), std::invalid_argument);
  EXPECT_THROW(quantile({1.0, 2.0}, std::numeric_limits<double>::quiet_NaN()),
               std::invalid_argument);
}

}  // namespace
}  // namespace motomu
