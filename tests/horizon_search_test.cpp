// The minimal-horizon search (sweep/horizon_search.hpp) on synthetic outcomes: it finds what an
// exhaustive scan finds for every monotone threshold, spends few closed loops, reports a goal that is
// not monotone in N, and the goals' thresholds.
#include <gtest/gtest.h>

#include <set>

#include "tcbench/error.hpp"
#include "tcbench/sweep/horizon_search.hpp"

namespace tcbench {
namespace {

LoopOutcome converged(double ratio = 1.0) { return {true, ratio}; }
LoopOutcome failed() { return {false, std::numeric_limits<double>::quiet_NaN()}; }

TEST(HorizonSearch, FindsTheExhaustiveAnswerForEveryThreshold) {
  const SearchRange range{1, 100, 3};
  for (int threshold = 1; threshold <= 101; ++threshold) {
    std::set<int> asked;
    const auto outcome = [&](int n) {
      EXPECT_TRUE(asked.insert(n).second) << "N = " << n << " asked twice";
      return n >= threshold ? converged() : failed();
    };
    const SearchResult r = run_search(range, {}, outcome);
    if (threshold > 100) {
      EXPECT_FALSE(r.found) << threshold;
      EXPECT_EQ(r.monotonicity, Monotonicity::kNotChecked);
      continue;
    }
    ASSERT_TRUE(r.found) << threshold;
    EXPECT_EQ(*r.found, threshold);
    // Doubling and bisection over 1..100 plus the window: far fewer loops than the scan's 100.
    EXPECT_LE(r.visited.size(), 18u) << threshold;
    EXPECT_EQ(r.monotonicity, threshold < 100 ? Monotonicity::kVerified : Monotonicity::kNotChecked);
  }
}

TEST(HorizonSearch, ReportsAGoalThatIsNotMonotone) {
  // Converges at 9 and 10, fails at 11, converges again from 12 on: doubling 1, 2, 4, 8 (fail), 16;
  // bisection 12, 10, 9; the window finds 11 failing above the found 9.
  const auto outcome = [](int n) { return n == 9 || n == 10 || n >= 12 ? converged() : failed(); };
  const SearchResult r = run_search({1, 50, 3}, {}, outcome);
  ASSERT_TRUE(r.found);
  EXPECT_EQ(*r.found, 9);
  EXPECT_EQ(r.monotonicity, Monotonicity::kViolated);
  EXPECT_EQ(r.violated_at, 11);
  // With no window it cannot tell.
  EXPECT_EQ(run_search({1, 50, 0}, {}, outcome).monotonicity, Monotonicity::kNotChecked);
}

TEST(HorizonSearch, VisitsEachHorizonOnceAndInTheDocumentedOrder) {
  // Threshold 5 from n_min = 1: doubling 1, 2, 4, 8; bisection 6, 5; window 6 (known), 7, 8 (known).
  const SearchResult r = run_search({1, 100, 3}, {}, [](int n) { return n >= 5 ? converged() : failed(); });
  EXPECT_EQ(r.visited, (std::vector<int>{1, 2, 4, 8, 6, 5, 7}));
  EXPECT_EQ(r.found, 5);
  // The doubling phase stops at n_max.
  const SearchResult capped = run_search({3, 10, 2}, {}, [](int) { return failed(); });
  EXPECT_EQ(capped.visited, (std::vector<int>{3, 6, 10}));
  EXPECT_FALSE(capped.found);
}

TEST(HorizonSearch, GoalsOnTheCostRatio) {
  SearchGoal within{SearchGoal::Kind::kCostRatioWithin, 0.01, {}, {}};
  EXPECT_EQ(within.label(), "cost_ratio_within=0.01");
  EXPECT_TRUE(meets(within, converged(1.01)));
  EXPECT_FALSE(meets(within, converged(1.0101)));
  EXPECT_FALSE(meets(within, failed()));
  SearchGoal match{SearchGoal::Kind::kMatchesReference, 0.0, 1.002, "avi at N = 10"};
  EXPECT_EQ(match.label(), "matches avi at N = 10");
  EXPECT_TRUE(meets(match, converged(1.002)));
  EXPECT_FALSE(meets(match, converged(1.0021)));
  // The ratio falls with N: the smallest N within 1 + 1e-3.
  const SearchResult r = run_search({1, 64, 2}, {SearchGoal::Kind::kCostRatioWithin, 1e-3, {}, {}},
                                    [](int n) { return converged(1.0 + 0.1 / n); });
  EXPECT_FALSE(r.found);  // 1 + 0.1 / N <= 1.001 needs N >= 100 > n_max
  const SearchResult r2 = run_search({1, 64, 2}, {SearchGoal::Kind::kCostRatioWithin, 1e-2, {}, {}},
                                     [](int n) { return converged(1.0 + 0.1 / n); });
  EXPECT_EQ(r2.found, 10);
}

TEST(HorizonSearch, RefusesABadRangeAndOutOfOrderOutcomes) {
  EXPECT_THROW(HorizonSearch({0, 10, 1}, {}), Error);
  EXPECT_THROW(HorizonSearch({5, 4, 1}, {}), Error);
  EXPECT_THROW(HorizonSearch({1, 4, -1}, {}), Error);
  HorizonSearch s({1, 10, 1}, {});
  EXPECT_EQ(s.next(), 1);
  EXPECT_THROW(s.record(2, failed()), Error);
}

}  // namespace
}  // namespace tcbench
