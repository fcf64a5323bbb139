#pragma once
/// \file stats/mann_whitney.hpp
/// Mann-Whitney U (Wilcoxon rank-sum) test for "do two samples come from the same distribution",
/// used by `tcbench compare` to decide whether a timing change is significant on a noisy machine.
///
/// U_x = sum of the ranks of x in the pooled sample - n_x (n_x + 1) / 2 (mid-ranks for ties), and
/// U_y = n_x n_y - U_x. The two-sided p-value is exact (the permutation distribution of U, computed by
/// dynamic programming) when there are no ties and n_x, n_y <= 50; otherwise it uses the normal
/// approximation with tie correction and a continuity correction of 1/2 (as in most statistics
/// packages' "asymptotic" method).

#include <cstddef>
#include <vector>

namespace tcbench::stats {

struct MannWhitneyResult {
  double u_x = 0.0;      ///< U statistic of the first sample
  double u_y = 0.0;      ///< U statistic of the second sample
  double p_value = 1.0;  ///< two-sided
  bool exact = false;    ///< true when the exact permutation distribution was used
};

/// Throws tcbench::Error when a sample is empty or contains a non-finite value.
MannWhitneyResult mann_whitney_u(const std::vector<double>& x, const std::vector<double>& y);

/// The smallest two-sided p-value the test can give for samples of sizes n_x and n_y: 2 / C(n_x + n_y,
/// n_x), reached when the samples do not overlap at all (capped at 1). When it is not below the
/// significance level, no outcome can be significant: 3 + 3 values give 0.1, 4 + 4 give 0.0286.
double smallest_p_value(std::size_t n_x, std::size_t n_y);

/// The smallest n such that n + n values can reach p < alpha (smallest_p_value(n, n) < alpha).
std::size_t min_repetitions_for(double alpha);

}  // namespace tcbench::stats
