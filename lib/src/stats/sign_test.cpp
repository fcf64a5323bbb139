#include "stats/sign_test.hpp"

#include <algorithm>
#include <cmath>

namespace tcbench::stats {

SignTestResult sign_test(std::size_t greater, std::size_t less) {
  SignTestResult r;
  r.greater = greater;
  r.less = less;
  const std::size_t n = greater + less;
  if (n == 0) return r;
  const std::size_t k = std::min(greater, less);
  // P(X = i) = C(n, i) / 2^n, summed for i <= k in log space so that large n cannot overflow.
  double tail = 0.0;
  for (std::size_t i = 0; i <= k; ++i) {
    const double log_term =
        std::lgamma(static_cast<double>(n) + 1.0) - std::lgamma(static_cast<double>(i) + 1.0) -
        std::lgamma(static_cast<double>(n - i) + 1.0) - static_cast<double>(n) * std::log(2.0);
    tail += std::exp(log_term);
  }
  r.p_value = std::min(1.0, 2.0 * tail);
  return r;
}

}  // namespace tcbench::stats
