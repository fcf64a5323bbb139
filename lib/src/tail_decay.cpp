#include "tcbench/tail_decay.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace tcbench {

std::optional<TailDecay> tail_decay(const Matrix& states, double tolerance) {
  const auto K = static_cast<int>(states.cols()) - 1;
  const int L = K / 12;
  if (L < kMinTailSegment || !states.allFinite()) return std::nullopt;
  // The peak of the segment of steps (end - L, end].
  const auto peak = [&](int end) { return states.middleCols(end - L + 1, L).colwise().norm().maxCoeff(); };
  const double p1 = peak(K - 2 * L), p2 = peak(K - L), p3 = peak(K);
  TailDecay t;
  t.segment = L;
  t.rate = p2 > 0.0 ? std::pow(p3 / p2, 1.0 / L) : 0.0;
  if (!(p3 > 0.0 && p2 > p3 && p1 > p2)) return t;  // stalls, grows, or is exactly 0
  t.decreasing = std::log(p3 / p2) <= 0.5 * std::log(p2 / p1);
  if (!t.decreasing) return t;
  const double last = states.col(K).norm();
  // log of a factor < 1 over log of the rate (< 1): a positive number of steps, perhaps huge.
  const double steps =
      last < tolerance ? 0.0 : std::max(1.0, std::ceil(std::log(tolerance / last) / std::log(t.rate)));
  t.more_steps = steps < static_cast<double>(std::numeric_limits<int>::max())
                     ? static_cast<int>(steps)
                     : std::numeric_limits<int>::max();
  return t;
}

}  // namespace tcbench
