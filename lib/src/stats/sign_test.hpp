#pragma once
/// \file stats/sign_test.hpp
/// The exact two-sided sign test for paired samples: under "no difference" each pair is equally
/// likely to go either way, so the number of pairs with new > base is Binomial(n, 1/2), n counting
/// only the pairs that differ. `tcbench compare` uses it for the timing columns of two results.csv
/// files, where rows are different scenarios paired by id, not repetitions of one measurement, so the
/// rank-sum test of stats/mann_whitney.hpp does not apply.

#include <cstddef>

namespace tcbench::stats {

struct SignTestResult {
  std::size_t greater = 0;  ///< pairs with new > base
  std::size_t less = 0;     ///< pairs with new < base
  double p_value = 1.0;     ///< two-sided, exact: 2 P(X <= min(greater, less)), capped at 1
};

/// The test for `greater` pairs up and `less` pairs down (ties are left out by the caller).
SignTestResult sign_test(std::size_t greater, std::size_t less);

}  // namespace tcbench::stats
