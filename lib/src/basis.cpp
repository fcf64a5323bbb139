#include "tcbench/basis.hpp"

#include <fmt/format.h>

#include <array>
#include <cmath>

#include "tcbench/error.hpp"

namespace tcbench {
namespace {

constexpr int kMaxDegree = 10;
constexpr long kMaxFeatures = 100000;

}  // namespace

long MonomialBasis::count(int nx, int degree) {
  if (nx < 1 || degree < 0)
    throw Error(fmt::format("MonomialBasis::count: invalid nx={} degree={}", nx, degree));
  // binom(nx + degree - 1, degree), built incrementally so every intermediate value is an integer.
  long c = 1;
  for (int i = 1; i <= degree; ++i) {
    c = c * (nx - 1 + i) / i;
    if (c > kMaxFeatures) return c;
  }
  return c;
}

MonomialBasis::MonomialBasis(int nx, std::vector<int> degrees, double scale)
    : nx_(nx), degrees_(std::move(degrees)), scale_(scale) {
  if (nx_ < 1) throw Error(fmt::format("MonomialBasis: nx must be >= 1, got {}", nx_));
  if (degrees_.empty()) throw Error("MonomialBasis: at least one degree is needed");
  if (!(scale_ > 0.0) || !std::isfinite(scale_)) {
    throw Error(fmt::format("MonomialBasis: scale must be positive and finite, got {}", scale_));
  }
  long total = 0;
  for (std::size_t i = 0; i < degrees_.size(); ++i) {
    const int d = degrees_[i];
    if (d < 1 || d > kMaxDegree) {
      throw Error(fmt::format("MonomialBasis: degrees must lie in [1, {}], got {}", kMaxDegree, d));
    }
    if (i > 0 && d <= degrees_[i - 1]) throw Error("MonomialBasis: degrees must be strictly increasing");
    total += count(nx_, d);
    if (total > kMaxFeatures) {
      throw Error(
          fmt::format("MonomialBasis: more than {} features (nx={}, degree {})", kMaxFeatures, nx_, d));
    }
  }

  exponents_ = Eigen::MatrixXi::Zero(static_cast<Eigen::Index>(total), nx_);
  begin_.push_back(0);
  int row = 0;
  for (const int d : degrees_) {
    // Nondecreasing index tuples (i_1 <= ... <= i_d) in lexicographic order, i.e. the order of
    // itertools.combinations_with_replacement(range(nx), d).
    std::vector<int> idx(static_cast<std::size_t>(d), 0);
    while (true) {
      for (const int v : idx) exponents_(row, v) += 1;
      for (int j = 0; j < nx_; ++j) {
        if (exponents_(row, j) > 0) factors_.push_back({j, exponents_(row, j)});
      }
      begin_.push_back(static_cast<int>(factors_.size()));
      degree_of_.push_back(d);
      coefficient_.push_back(std::pow(scale_, -d));
      max_degree_ = std::max(max_degree_, d);
      ++row;
      // Advance: the rightmost position that can still grow is incremented, the tail reset to it.
      int p = d - 1;
      while (p >= 0 && idx[static_cast<std::size_t>(p)] == nx_ - 1) --p;
      if (p < 0) break;
      const int next = idx[static_cast<std::size_t>(p)] + 1;
      for (int q = p; q < d; ++q) idx[static_cast<std::size_t>(q)] = next;
    }
  }
}

const MonomialBasis::Factor* MonomialBasis::factors_begin(int k) const {
  return factors_.data() + begin_[static_cast<std::size_t>(k)];
}
const MonomialBasis::Factor* MonomialBasis::factors_end(int k) const {
  return factors_.data() + begin_[static_cast<std::size_t>(k) + 1];
}

std::string MonomialBasis::feature_name(int k) const {
  std::string out;
  for (const Factor* f = factors_begin(k); f != factors_end(k); ++f) {
    if (!out.empty()) out += "*";
    out += fmt::format("x{}", f->var + 1);
    if (f->pow > 1) out += fmt::format("^{}", f->pow);
  }
  return out;
}

int MonomialBasis::index_of(const std::vector<int>& exponent) const {
  if (static_cast<int>(exponent.size()) != nx_) return -1;
  for (int k = 0; k < size(); ++k) {
    bool same = true;
    for (int j = 0; j < nx_ && same; ++j) same = exponents_(k, j) == exponent[static_cast<std::size_t>(j)];
    if (same) return k;
  }
  return -1;
}

// Evaluation goes through a table of powers T[j * stride + p] = x_j^p (p = 0..max degree), built once
// per call on the stack, so that every monomial and derivative is a product of table lookups.
void MonomialBasis::power_table(const VectorView& x, double* table) const {
  const int stride = max_degree_ + 1;
  for (int j = 0; j < nx_; ++j) {
    double* t = table + j * stride;
    t[0] = 1.0;
    for (int q = 1; q < stride; ++q) t[q] = t[q - 1] * x(j);
  }
}

template <class F>
void MonomialBasis::with_powers(const VectorView& x, F&& body) const {
  const std::size_t need = static_cast<std::size_t>(nx_) * static_cast<std::size_t>(max_degree_ + 1);
  if (need <= kStackTable) {
    std::array<double, kStackTable> table;
    power_table(x, table.data());
    body(static_cast<const double*>(table.data()));
  } else {
    std::vector<double> table(need);  // very large bases only (documented in the header)
    power_table(x, table.data());
    body(static_cast<const double*>(table.data()));
  }
}

void MonomialBasis::values(const VectorView& x, VectorOut phi) const {
  const int stride = max_degree_ + 1;
  with_powers(x, [&](const double* T) {
    for (int k = 0; k < size(); ++k) {
      double v = coefficient_[static_cast<std::size_t>(k)];
      for (const Factor* f = factors_begin(k); f != factors_end(k); ++f) v *= T[f->var * stride + f->pow];
      phi(k) = v;
    }
  });
}

void MonomialBasis::gradients(const VectorView& x, MatrixOut J) const {
  const int stride = max_degree_ + 1;
  J.setZero();
  with_powers(x, [&](const double* T) {
    for (int k = 0; k < size(); ++k) {
      for (const Factor* a = factors_begin(k); a != factors_end(k); ++a) {
        double v = coefficient_[static_cast<std::size_t>(k)] * a->pow * T[a->var * stride + a->pow - 1];
        for (const Factor* f = factors_begin(k); f != factors_end(k); ++f) {
          if (f != a) v *= T[f->var * stride + f->pow];
        }
        J(a->var, k) = v;
      }
    }
  });
}

void MonomialBasis::hessian(int k, const VectorView& x, MatrixOut H) const {
  const int stride = max_degree_ + 1;
  H.setZero();
  with_powers(x, [&](const double* T) {
    for (const Factor* a = factors_begin(k); a != factors_end(k); ++a) {
      for (const Factor* b = factors_begin(k); b != factors_end(k); ++b) {
        double v = coefficient_[static_cast<std::size_t>(k)];
        if (a == b) {
          if (a->pow < 2) continue;
          v *= a->pow * (a->pow - 1) * T[a->var * stride + a->pow - 2];
        } else {
          v *= a->pow * b->pow * T[a->var * stride + a->pow - 1] * T[b->var * stride + b->pow - 1];
        }
        for (const Factor* f = factors_begin(k); f != factors_end(k); ++f) {
          if (f != a && f != b) v *= T[f->var * stride + f->pow];
        }
        H(a->var, b->var) = v;
      }
    }
  });
}

double MonomialBasis::weighted_value(const VectorView& w, const VectorView& x) const {
  const int stride = max_degree_ + 1;
  const double* wp = w.data();
  double sum = 0.0;
  with_powers(x, [&](const double* T) {
    for (int k = 0; k < size(); ++k) {
      if (wp[k] == 0.0) continue;
      double v = wp[k] * coefficient_[static_cast<std::size_t>(k)];
      for (const Factor* f = factors_begin(k); f != factors_end(k); ++f) v *= T[f->var * stride + f->pow];
      sum += v;
    }
  });
  return sum;
}

void MonomialBasis::weighted_gradient(const VectorView& w, const VectorView& x, VectorOut g) const {
  const int stride = max_degree_ + 1;
  const double* wp = w.data();
  double* gp = g.data();
  for (int j = 0; j < nx_; ++j) gp[j] = 0.0;
  with_powers(x, [&](const double* T) {
    for (int k = 0; k < size(); ++k) {
      if (wp[k] == 0.0) continue;
      const double wk = wp[k] * coefficient_[static_cast<std::size_t>(k)];
      for (const Factor* a = factors_begin(k); a != factors_end(k); ++a) {
        double v = wk * a->pow * T[a->var * stride + a->pow - 1];
        for (const Factor* f = factors_begin(k); f != factors_end(k); ++f) {
          if (f != a) v *= T[f->var * stride + f->pow];
        }
        gp[a->var] += v;
      }
    }
  });
}

void MonomialBasis::weighted_hessian(const VectorView& w, const VectorView& x, MatrixOut H) const {
  const int stride = max_degree_ + 1;
  const double* wp = w.data();
  double* hp = H.data();
  const Eigen::Index os = H.outerStride();
  for (int j = 0; j < nx_; ++j) {
    for (int i = 0; i < nx_; ++i) hp[i + j * os] = 0.0;
  }
  with_powers(x, [&](const double* T) {
    for (int k = 0; k < size(); ++k) {
      if (wp[k] == 0.0) continue;
      const double wk = wp[k] * coefficient_[static_cast<std::size_t>(k)];
      for (const Factor* a = factors_begin(k); a != factors_end(k); ++a) {
        // Diagonal entry and the upper triangle (i < j); the lower triangle is mirrored below.
        if (a->pow >= 2) {
          double v = wk * a->pow * (a->pow - 1) * T[a->var * stride + a->pow - 2];
          for (const Factor* f = factors_begin(k); f != factors_end(k); ++f) {
            if (f != a) v *= T[f->var * stride + f->pow];
          }
          hp[a->var + a->var * os] += v;
        }
        for (const Factor* b = a + 1; b != factors_end(k); ++b) {
          double v = wk * a->pow * b->pow * T[a->var * stride + a->pow - 1] * T[b->var * stride + b->pow - 1];
          for (const Factor* f = factors_begin(k); f != factors_end(k); ++f) {
            if (f != a && f != b) v *= T[f->var * stride + f->pow];
          }
          hp[a->var + b->var * os] += v;  // factors are sorted by variable: a->var < b->var
        }
      }
    }
  });
  for (int i = 0; i < nx_; ++i) {
    for (int j = i + 1; j < nx_; ++j) hp[j + i * os] = hp[i + j * os];
  }
}

Vector MonomialBasis::unscaled_weights(const VectorView& w) const {
  if (w.size() != size()) {
    throw Error(
        fmt::format("MonomialBasis::unscaled_weights: expected {} weights, got {}", size(), w.size()));
  }
  Vector out(size());
  for (int k = 0; k < size(); ++k) out(k) = w(k) * coefficient(k);
  return out;
}

}  // namespace tcbench
