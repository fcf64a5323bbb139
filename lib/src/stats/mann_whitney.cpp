#include "stats/mann_whitney.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "tcbench/error.hpp"

namespace tcbench::stats {
namespace {

// Number of ways, over all C(m+n, m) arrangements, that U takes each value 0..m n (no ties):
// f(m, n, u) = f(m-1, n, u-n) + f(m, n-1, u). Computed as probabilities to avoid overflow.
std::vector<double> exact_u_distribution(int m, int n) {
  // table[j][u] for the current i: probability that U = u with i and j elements.
  std::vector<std::vector<double>> prev(static_cast<std::size_t>(n) + 1),
      cur(static_cast<std::size_t>(n) + 1);
  for (int j = 0; j <= n; ++j) prev[static_cast<std::size_t>(j)] = {1.0};  // i = 0: U = 0 surely
  for (int i = 1; i <= m; ++i) {
    cur[0] = {1.0};  // j = 0: U = 0 surely
    for (int j = 1; j <= n; ++j) {
      // The largest pooled element belongs to x with probability i/(i+j): then it beats all j of y.
      const auto& a = prev[static_cast<std::size_t>(j)];     // (i-1, j), shifted by j
      const auto& b = cur[static_cast<std::size_t>(j) - 1];  // (i, j-1)
      std::vector<double> out(static_cast<std::size_t>(i * j) + 1, 0.0);
      const double px = static_cast<double>(i) / (i + j);
      for (std::size_t u = 0; u < a.size(); ++u) out[u + static_cast<std::size_t>(j)] += px * a[u];
      for (std::size_t u = 0; u < b.size(); ++u) out[u] += (1.0 - px) * b[u];
      cur[static_cast<std::size_t>(j)] = std::move(out);
    }
    std::swap(prev, cur);
  }
  return prev[static_cast<std::size_t>(n)];
}

}  // namespace

MannWhitneyResult mann_whitney_u(const std::vector<double>& x, const std::vector<double>& y) {
  if (x.empty() || y.empty()) throw Error("Mann-Whitney U: both samples must be non-empty");
  for (const auto* s : {&x, &y}) {
    for (double v : *s) {
      if (!std::isfinite(v)) throw Error("Mann-Whitney U: samples must be finite");
    }
  }
  const std::size_t nx = x.size(), ny = y.size(), n = nx + ny;
  std::vector<std::pair<double, int>> pooled;
  pooled.reserve(n);
  for (double v : x) pooled.emplace_back(v, 0);
  for (double v : y) pooled.emplace_back(v, 1);
  std::sort(pooled.begin(), pooled.end());
  double rank_sum_x = 0.0, tie_term = 0.0;
  bool ties = false;
  for (std::size_t i = 0; i < n;) {
    std::size_t j = i;
    while (j + 1 < n && pooled[j + 1].first == pooled[i].first) ++j;
    const double mid_rank = 0.5 * static_cast<double>(i + j) + 1.0;  // ranks are 1-based
    const double t = static_cast<double>(j - i + 1);
    if (t > 1) {
      ties = true;
      tie_term += t * t * t - t;
    }
    for (std::size_t k = i; k <= j; ++k) {
      if (pooled[k].second == 0) rank_sum_x += mid_rank;
    }
    i = j + 1;
  }
  MannWhitneyResult r;
  const double mx = static_cast<double>(nx), my = static_cast<double>(ny);
  r.u_x = rank_sum_x - mx * (mx + 1.0) / 2.0;
  r.u_y = mx * my - r.u_x;
  const double u_small = std::min(r.u_x, r.u_y);
  if (!ties && nx <= 50 && ny <= 50) {
    const std::vector<double> dist = exact_u_distribution(static_cast<int>(nx), static_cast<int>(ny));
    double tail = 0.0;
    for (std::size_t u = 0; u <= static_cast<std::size_t>(u_small); ++u) tail += dist[u];
    r.p_value = std::min(1.0, 2.0 * tail);
    r.exact = true;
    return r;
  }
  const double mean = mx * my / 2.0;
  const double nn = mx + my;
  const double var = mx * my / 12.0 * ((nn + 1.0) - tie_term / (nn * (nn - 1.0)));
  if (!(var > 0.0)) {
    r.p_value = 1.0;  // every value equal: no evidence of a difference
    return r;
  }
  const double z = (std::abs(r.u_x - mean) - 0.5) / std::sqrt(var);
  r.p_value = std::min(1.0, std::erfc(std::max(z, 0.0) / std::sqrt(2.0)));
  return r;
}

double smallest_p_value(std::size_t n_x, std::size_t n_y) {
  // 1 / C(n_x + n_y, n_x) as a running product, which stays in range for any sizes.
  double inverse_binomial = 1.0;
  const std::size_t k = std::min(n_x, n_y), n = n_x + n_y;
  for (std::size_t i = 1; i <= k; ++i) {
    inverse_binomial *= static_cast<double>(i) / static_cast<double>(n - k + i);
  }
  return std::min(1.0, 2.0 * inverse_binomial);
}

std::size_t min_repetitions_for(double alpha) {
  if (!(alpha > 0.0)) throw Error("Mann-Whitney U: the significance level must be positive");
  std::size_t n = 1;
  while (smallest_p_value(n, n) >= alpha) ++n;
  return n;
}

}  // namespace tcbench::stats
