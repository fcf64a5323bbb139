// Mann-Whitney U against independent truths: brute-force enumeration of the permutation distribution,
// textbook values, and the normal approximation's limiting behaviour.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "stats/mann_whitney.hpp"
#include "tcbench/error.hpp"

namespace tcbench::stats {
namespace {

// Two-sided exact p by enumerating every split of the pooled sample (small n only).
double brute_force_p(const std::vector<double>& x, const std::vector<double>& y) {
  std::vector<double> pooled = x;
  pooled.insert(pooled.end(), y.begin(), y.end());
  const std::size_t n = pooled.size(), m = x.size();
  auto u_of = [&](const std::vector<bool>& in_x) {
    double u = 0;
    for (std::size_t i = 0; i < n; ++i) {
      if (!in_x[i]) continue;
      for (std::size_t j = 0; j < n; ++j) {
        if (!in_x[j] && pooled[i] > pooled[j]) u += 1;
      }
    }
    return u;
  };
  std::vector<bool> observed(n, false);
  std::fill(observed.begin(), observed.begin() + static_cast<long>(m), true);
  const double u_obs = u_of(observed);
  const double mean = static_cast<double>(m * (n - m)) / 2.0;
  std::vector<bool> mask(n, false);
  std::fill(mask.end() - static_cast<long>(m), mask.end(), true);
  std::size_t total = 0, extreme = 0;
  do {
    ++total;
    if (std::abs(u_of(mask) - mean) >= std::abs(u_obs - mean) - 1e-12) ++extreme;
  } while (std::next_permutation(mask.begin(), mask.end()));
  return static_cast<double>(extreme) / static_cast<double>(total);
}

TEST(MannWhitney, UStatisticCountsPairs) {
  const auto r = mann_whitney_u({1, 2, 3}, {4, 5, 6, 7});
  EXPECT_DOUBLE_EQ(r.u_x, 0.0);
  EXPECT_DOUBLE_EQ(r.u_y, 12.0);
  EXPECT_TRUE(r.exact);
  // Only 2 of the C(7,3) = 35 splits are as extreme (all smallest or all largest).
  EXPECT_NEAR(r.p_value, 2.0 / 35.0, 1e-14);
}

TEST(MannWhitney, ExactMatchesBruteForceEnumeration) {
  const std::vector<std::vector<double>> xs = {
      {1.1, 2.5, 3.7, 9.0}, {5.0, 6.0, 1.0}, {0.3, 0.9, 1.4, 2.2, 5.1}};
  const std::vector<std::vector<double>> ys = {
      {2.0, 4.1, 4.2, 8.0, 10.5}, {2.5, 3.5, 4.5, 7.5}, {1.0, 3.3, 4.4}};
  for (std::size_t i = 0; i < xs.size(); ++i) {
    const auto r = mann_whitney_u(xs[i], ys[i]);
    ASSERT_TRUE(r.exact);
    EXPECT_NEAR(r.p_value, brute_force_p(xs[i], ys[i]), 1e-12) << "case " << i;
  }
}

TEST(MannWhitney, IdenticalSamplesAreNotSignificant) {
  const auto r = mann_whitney_u({1, 2, 3, 4, 5}, {1, 2, 3, 4, 5});
  EXPECT_GT(r.p_value, 0.5);
  const auto constant = mann_whitney_u({2, 2, 2}, {2, 2, 2});
  EXPECT_DOUBLE_EQ(constant.p_value, 1.0);
}

TEST(MannWhitney, NormalApproximationWithTiesIsCloseToEnumeration) {
  // Ties force the approximation; with 6 + 6 values it is within a few percent of the exact tail.
  const std::vector<double> x = {1, 2, 2, 3, 5, 6}, y = {4, 5, 5, 7, 8, 9};
  const auto r = mann_whitney_u(x, y);
  EXPECT_FALSE(r.exact);
  EXPECT_NEAR(r.p_value, brute_force_p(x, y), 0.02);
}

TEST(MannWhitney, LargeShiftIsSignificantAndSymmetric) {
  std::vector<double> x, y;
  for (int i = 0; i < 60; ++i) {
    x.push_back(1.0 + 0.01 * i);
    y.push_back(1.2 + 0.01 * i);
  }
  const auto r = mann_whitney_u(x, y);
  EXPECT_FALSE(r.exact);  // n > 50
  EXPECT_LT(r.p_value, 1e-6);
  EXPECT_NEAR(mann_whitney_u(y, x).p_value, r.p_value, 1e-15);
}

TEST(MannWhitney, RejectsEmptyAndNonFinite) {
  EXPECT_THROW(mann_whitney_u({}, {1.0}), Error);
  EXPECT_THROW(mann_whitney_u({1.0, NAN}, {1.0}), Error);
}

}  // namespace
// Published value: SciPy's mannwhitneyu documentation example (males vs females, exact method):
// U = 17, two-sided p = 0.1111 (= 2 * 7 / 126).
TEST(MannWhitney, KnownValueFromSciPyDocumentation) {
  const auto r = mann_whitney_u({19, 22, 16, 29, 24}, {20, 11, 17, 12});
  EXPECT_DOUBLE_EQ(r.u_x, 17.0);
  EXPECT_DOUBLE_EQ(r.u_y, 3.0);
  EXPECT_TRUE(r.exact);
  EXPECT_NEAR(r.p_value, 14.0 / 126.0, 1e-12);
}

TEST(MannWhitney, SeparatedSamplesReachTheSmallestPValue) {
  const auto r = mann_whitney_u({1, 2, 3, 4}, {5, 6, 7, 8});
  EXPECT_DOUBLE_EQ(r.u_x, 0.0);
  EXPECT_NEAR(r.p_value, 2.0 / 70.0, 1e-15);
  EXPECT_NEAR(r.p_value, smallest_p_value(4, 4), 1e-15);
}

}  // namespace tcbench::stats
