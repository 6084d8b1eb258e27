// Statistics of aggregate.csv (src/experiments/src/statistics.cpp) on known numbers.
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "experiments/sweep.hpp"

namespace experiments {
namespace {

TEST(Statistics, StudentTQuantilesMatchTheTables) {
  // two-sided 95% critical values
  EXPECT_NEAR(student_t_quantile(0.975, 1), 12.7062, 1e-4);
  EXPECT_NEAR(student_t_quantile(0.975, 2), 4.3027, 1e-4);
  EXPECT_NEAR(student_t_quantile(0.975, 4), 2.7764, 1e-4);
  EXPECT_NEAR(student_t_quantile(0.975, 9), 2.2622, 1e-4);
  EXPECT_NEAR(student_t_quantile(0.975, 29), 2.0452, 1e-4);
  EXPECT_NEAR(student_t_quantile(0.975, 1e6), 1.9600, 1e-4);
  EXPECT_NEAR(student_t_quantile(0.995, 5), 4.0321, 1e-4);
  EXPECT_NEAR(student_t_quantile(0.5, 3), 0.0, 1e-9);
  EXPECT_NEAR(student_t_quantile(0.025, 9), -2.2622, 1e-4);
}

TEST(Statistics, StudentTQuantileRejectsBadArguments) {
  EXPECT_THROW(student_t_quantile(0.0, 3), std::invalid_argument);
  EXPECT_THROW(student_t_quantile(1.0, 3), std::invalid_argument);
  EXPECT_THROW(student_t_quantile(0.9, 0), std::invalid_argument);
  EXPECT_THROW(student_t_quantile(std::nan(""), 3), std::invalid_argument);
}

TEST(Statistics, MeanSdAndConfidenceIntervalOfKnownNumbers) {
  const std::vector<double> v{2, 4, 4, 4, 5, 5, 7, 9};  // mean 5, sample sd sqrt(32/7)
  const MetricStatistics s = describe(v);
  EXPECT_EQ(s.n, 8u);
  EXPECT_DOUBLE_EQ(s.mean, 5.0);
  ASSERT_TRUE(s.sd);
  EXPECT_NEAR(*s.sd, std::sqrt(32.0 / 7.0), 1e-12);
  const double half = 2.364624 * std::sqrt(32.0 / 7.0) / std::sqrt(8.0);  // t(0.975, 7)
  EXPECT_NEAR(*s.ci_low, 5.0 - half, 1e-5);
  EXPECT_NEAR(*s.ci_high, 5.0 + half, 1e-5);
}

TEST(Statistics, OneValueHasAMeanButNoSpread) {
  const std::vector<double> one{0.25};
  const MetricStatistics s = describe(one);
  EXPECT_EQ(s.n, 1u);
  EXPECT_DOUBLE_EQ(s.mean, 0.25);
  EXPECT_FALSE(s.sd);
  EXPECT_FALSE(s.ci_low);
  EXPECT_FALSE(describe(std::vector<double>{}).sd);
  EXPECT_EQ(describe(std::vector<double>{}).n, 0u);
}

TEST(Statistics, EqualValuesHaveAZeroWidthInterval) {
  const MetricStatistics s = describe(std::vector<double>{3, 3, 3});
  EXPECT_DOUBLE_EQ(*s.sd, 0.0);
  EXPECT_DOUBLE_EQ(*s.ci_low, 3.0);
  EXPECT_DOUBLE_EQ(*s.ci_high, 3.0);
}

}  // namespace
}  // namespace experiments
