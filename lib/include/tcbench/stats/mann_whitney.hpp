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

}  // namespace tcbench::stats
