#include "tcbench/terminal/local_lqr_analysis.hpp"

#include <fmt/format.h>
#include <tbb/blocked_range.h>
#include <tbb/combinable.h>
#include <tbb/parallel_for.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <climits>
#include <cmath>
#include <limits>

#include "tcbench/error.hpp"
#include "tcbench/random.hpp"
#include "terminal/bisection.hpp"

namespace tcbench {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

std::size_t sz(int a) { return static_cast<std::size_t>(a); }

bool is_positive_definite(const Matrix& Q) { return Eigen::LLT<Matrix>(Q).info() == Eigen::Success; }

}  // namespace

std::vector<double> riccati_gammas(const Matrix& A, const Matrix& B, const Matrix& Q, const Matrix& R,
                                   int count) {
  if (count < 1) throw Error(fmt::format("riccati_gammas: count must be >= 1, got {}", count));
  if (!is_positive_definite(Q)) throw Error("riccati_gammas: Q must be positive definite");
  std::vector<double> gammas;
  gammas.reserve(sz(count));
  Matrix P = Matrix::Zero(A.rows(), A.rows());
  for (int k = 1; k <= count; ++k) {
    P = lqr_local::riccati_step(P, A, B, Q, R);
    gammas.push_back(std::max(1.0, lqr_local::max_generalized_eigenvalue(P, Q)));
  }
  return gammas;
}

namespace lqr_local {
namespace {

Eigen::LLT<Matrix> positive_definite(const Matrix& Q, const char* who) {
  Eigen::LLT<Matrix> llt(Q);
  if (Q.rows() == 0 || Q.rows() != Q.cols() || llt.info() != Eigen::Success) {
    throw Error(fmt::format("{}: Q must be symmetric positive definite", who));
  }
  return llt;
}

double half_width(const Box& box, int i) { return std::min(box.upper(i), -box.lower(i)); }

// min_r h_r^2 / (a_r' Minv a_r) over the rows a_r of `rows`, with h_r the smaller half-width of `box`.
double ellipsoid_in_slab(const Matrix& Minv, const Matrix& rows, const Box& box) {
  double eps = kInf;
  for (int r = 0; r < rows.rows(); ++r) {
    const double h = half_width(box, r);
    if (!(h > 0.0)) return 0.0;
    const double s = rows.row(r) * Minv * rows.row(r).transpose();
    if (s > 0.0) eps = std::min(eps, h * h / s);
  }
  return eps;
}

}  // namespace

Matrix riccati_step(const Matrix& P, const Matrix& A, const Matrix& B, const Matrix& Q, const Matrix& R) {
  const Matrix S = R + B.transpose() * P * B;
  const Matrix BtPA = B.transpose() * P * A;
  const Matrix next = Q + A.transpose() * P * A - BtPA.transpose() * S.ldlt().solve(BtPA);
  return 0.5 * (next + next.transpose());
}

double max_generalized_eigenvalue(const Matrix& M, const Matrix& Q) {
  const Eigen::LLT<Matrix> llt = positive_definite(Q, "max_generalized_eigenvalue");
  // L^{-1} M L^{-T} has the eigenvalues of Q^{-1/2} M Q^{-1/2}.
  const Matrix L = llt.matrixL();
  Matrix S = L.triangularView<Eigen::Lower>().solve(M);
  S = L.triangularView<Eigen::Lower>().solve(S.transpose()).eval();
  S = 0.5 * (S + S.transpose()).eval();
  return Eigen::SelfAdjointEigenSolver<Matrix>(S, Eigen::EigenvaluesOnly).eigenvalues().maxCoeff();
}

double min_eigenvalue(const Matrix& M) {
  return Eigen::SelfAdjointEigenSolver<Matrix>(M, Eigen::EigenvaluesOnly).eigenvalues().minCoeff();
}

double max_state_cost(const Matrix& Q, const Box& X) {
  const int n = X.dim();
  if (Q.rows() != n || Q.cols() != n) throw Error("max_state_cost: Q and the box have different dimensions");
  if (!X.lower.allFinite() || !X.upper.allFinite()) return kInf;
  if (n > 20) throw Error(fmt::format("max_state_cost: 2^{} vertices are too many", n));
  double best = 0.0;
  Vector v(n);
  for (long j = 0; j < (1L << n); ++j) {
    for (int i = 0; i < n; ++i) v(i) = ((j >> i) & 1L) != 0 ? X.upper(i) : X.lower(i);
    best = std::max(best, v.dot(Q * v));
  }
  return best;
}

double epsilon_in_box(const Matrix& Q, const Box& box) {
  const Eigen::LLT<Matrix> llt = positive_definite(Q, "epsilon_in_box");
  const Matrix Qinv = llt.solve(Matrix::Identity(Q.rows(), Q.cols()));
  return ellipsoid_in_slab(Qinv, Matrix::Identity(Q.rows(), Q.cols()), box);
}

double epsilon_one_step(const Matrix& Q, const Matrix& K, const Box& X, const Box& U) {
  const Eigen::LLT<Matrix> llt = positive_definite(Q, "epsilon_one_step");
  const Matrix Qinv = llt.solve(Matrix::Identity(Q.rows(), Q.cols()));
  return std::min(ellipsoid_in_slab(Qinv, Matrix::Identity(Q.rows(), Q.cols()), X),
                  ellipsoid_in_slab(Qinv, K, U));
}

double epsilon_invariant_ellipsoid(const Matrix& Q, const Matrix& P, const Matrix& K, const Box& X,
                                   const Box& U) {
  const Eigen::LLT<Matrix> llt = positive_definite(P, "epsilon_invariant_ellipsoid (P)");
  const Matrix Pinv = llt.solve(Matrix::Identity(P.rows(), P.cols()));
  const double c = std::min(ellipsoid_in_slab(Pinv, Matrix::Identity(P.rows(), P.cols()), X),
                            ellipsoid_in_slab(Pinv, K, U));
  return c / max_generalized_eigenvalue(P, Q);
}

namespace {

// The 2 (nx + nu + 1) extremal boundary points of the unit ellipsoid (see unit_ellipsoid_probes).
Matrix extremal_probes(const StageCost& cost, const Matrix& K, const Eigen::LLT<Matrix>& llt) {
  const Matrix& Q = cost.Q();
  const int n = static_cast<int>(Q.rows()), m = static_cast<int>(K.rows());
  Matrix out(n, 2 * (n + m + 1));
  int col = 0;
  const Matrix Qinv = llt.solve(Matrix::Identity(n, n));
  auto push_pair = [&](const Vector& x) {
    out.col(col++) = x;
    out.col(col++) = -x;
  };
  // The boundary point maximising a'x: Q^{-1} a / sqrt(a'Q^{-1}a).
  auto maximiser = [&](const Vector& a) -> Vector {
    const double s = a.dot(Qinv * a);
    if (!(s > 0.0)) return Qinv.col(0) / std::sqrt(Qinv(0, 0));  // a = 0: any boundary point
    return Qinv * a / std::sqrt(s);
  };
  for (int i = 0; i < n; ++i) push_pair(maximiser(Vector::Unit(n, i)));
  for (int r = 0; r < m; ++r) push_pair(maximiser(K.row(r).transpose()));
  // Maximiser of x'Wx / x'Qx: the top generalised eigenvector of (W, Q), normalised to v'Qv = 1.
  const Matrix W = Q + K.transpose() * cost.R() * K;
  const Eigen::GeneralizedSelfAdjointEigenSolver<Matrix> ges(0.5 * (W + W.transpose()), Q);
  Vector v = ges.eigenvectors().col(n - 1);
  v /= std::sqrt(v.dot(Q * v));
  push_pair(v);
  return out;
}

// `count` random points of the unit ellipsoid: even-numbered on the boundary, odd-numbered inside.
Matrix random_probes(const Eigen::LLT<Matrix>& llt, int count, std::uint64_t seed) {
  const auto n = static_cast<int>(llt.rows());
  SeededGenerator rng(seed);
  const Matrix L = llt.matrixL();
  Matrix out(n, count);
  Vector d(n);
  for (int j = 0; j < count; ++j) {
    double norm2 = 0.0;
    do {
      for (int i = 0; i < n; ++i) d(i) = rng.normal();
      norm2 = d.squaredNorm();
    } while (!(norm2 > 1e-300));
    d /= std::sqrt(norm2);
    const double radius = (j % 2 == 0) ? 1.0 : std::pow(rng.unit(), 1.0 / n);
    // x = L^{-T} d r has x'Qx = r^2.
    out.col(j) = L.transpose().triangularView<Eigen::Upper>().solve(d * radius);
  }
  return out;
}

}  // namespace

Matrix unit_ellipsoid_probes(const StageCost& cost, const Matrix& K, int count, std::uint64_t seed,
                             bool extremal) {
  const Matrix& Q = cost.Q();
  const Eigen::LLT<Matrix> llt = positive_definite(Q, "unit_ellipsoid_probes");
  const int n = static_cast<int>(Q.rows()), m = static_cast<int>(K.rows());
  if (K.cols() != n || m != cost.nu()) throw Error("unit_ellipsoid_probes: K has the wrong dimensions");
  if (count < 0) throw Error(fmt::format("unit_ellipsoid_probes: negative count {}", count));
  const Matrix random = random_probes(llt, count, seed);
  if (!extremal) return random;
  const Matrix fixed = extremal_probes(cost, K, llt);
  Matrix out(n, fixed.cols() + random.cols());
  out << fixed, random;
  return out;
}

namespace {

// Per-thread partial result of simulate_lqr.
struct PartialRollouts {
  std::vector<double> max_ratio;
  double max_violation = 0.0;
  int trajectories = 0, inadmissible = 0, undecayed = 0, nonfinite = 0, longest = 0;
};

// What simulate_lqr needs of one problem and law.
struct LqrLoop {
  const Problem& problem;
  const Matrix& K;
  Matrix W;  // Q + K'RK
  const RolloutSettings& settings;
};

// One trajectory from x (l(x, 0) = l0 > 0), folded into `out`; xi, next and u are scratch.
void simulate_one(const LqrLoop& loop, double l0, Vector& xi, Vector& next, Vector& u, PartialRollouts& out) {
  const System& sys = *loop.problem.system;
  const RolloutSettings& settings = loop.settings;
  bool violated = false, decayed = false, finite = true;
  int k = 0;
  for (; k < settings.max_steps; ++k) {
    u.noalias() = loop.K * xi;
    const double lk = xi.dot(loop.W * xi);
    if (!std::isfinite(lk) || !xi.allFinite()) {
      finite = false;
      break;
    }
    const double ratio = lk / l0;
    if (out.max_ratio.size() <= sz(k)) out.max_ratio.resize(sz(k) + 1, 0.0);
    out.max_ratio[sz(k)] = std::max(out.max_ratio[sz(k)], ratio);
    const double violation = std::max(sys.state_box().violation(xi), sys.input_box().violation(u));
    if (violation > 0.0) {
      violated = true;
      out.max_violation = std::max(out.max_violation, violation);
      if (settings.stop_on_violation) break;
    }
    if (lk <= settings.decay * l0) {
      decayed = true;
      break;
    }
    sys.step(xi, u, next);
    xi = next;
  }
  out.longest = std::max(out.longest, k + 1);
  if (violated) ++out.inadmissible;
  if (!finite) {
    ++out.nonfinite;
    out.max_violation = kInf;
  } else if (!decayed && !(violated && settings.stop_on_violation)) {
    ++out.undecayed;
  }
}

void merge_into(RolloutSummary& sum, const PartialRollouts& p) {
  if (sum.max_ratio.size() < p.max_ratio.size()) sum.max_ratio.resize(p.max_ratio.size(), 0.0);
  for (std::size_t k = 0; k < p.max_ratio.size(); ++k)
    sum.max_ratio[k] = std::max(sum.max_ratio[k], p.max_ratio[k]);
  sum.max_violation = std::max(sum.max_violation, p.max_violation);
  sum.trajectories += p.trajectories;
  sum.inadmissible += p.inadmissible;
  sum.undecayed += p.undecayed;
  sum.nonfinite += p.nonfinite;
  sum.longest = std::max(sum.longest, p.longest);
}

}  // namespace

RolloutSummary simulate_lqr(const Problem& problem, const Matrix& K, const Matrix& points,
                            const RolloutSettings& settings) {
  const int n = problem.system->nx(), m = problem.system->nu();
  if (points.rows() != n) throw Error("simulate_lqr: points must have nx rows");
  if (K.rows() != m || K.cols() != n) throw Error("simulate_lqr: K must be nu x nx");
  if (settings.max_steps < 1 || !(settings.decay > 0.0)) throw Error("simulate_lqr: invalid settings");
  const LqrLoop loop{problem, K, problem.cost.Q() + K.transpose() * problem.cost.R() * K, settings};
  tbb::combinable<PartialRollouts> partial;
  tbb::parallel_for(tbb::blocked_range<Eigen::Index>(0, points.cols()), [&](const auto& range) {
    PartialRollouts& out = partial.local();
    Vector xi(n), next(n), u(m);
    for (Eigen::Index j = range.begin(); j != range.end(); ++j) {
      xi = points.col(j);
      const double l0 = problem.cost.state_part(xi);
      if (!(l0 > 0.0)) continue;
      ++out.trajectories;
      simulate_one(loop, l0, xi, next, u, out);
    }
  });
  RolloutSummary sum;
  partial.combine_each([&](const PartialRollouts& p) { merge_into(sum, p); });
  return sum;
}

double decay_constant(const std::vector<double>& max_ratio, double rho) {
  if (!(rho > 0.0 && rho < 1.0))
    throw Error(fmt::format("decay_constant: rho must lie in (0, 1), got {}", rho));
  const double log_rho = std::log(rho);
  double best = -kInf;
  for (std::size_t k = 0; k < max_ratio.size(); ++k) {
    if (!(max_ratio[k] > 0.0)) continue;
    best = std::max(best, std::log(max_ratio[k]) - static_cast<double>(k) * log_rho);
  }
  return std::exp(best);
}

std::vector<double> linear_decay_ratios(const Matrix& A_K, const Matrix& W, const Matrix& Q, int max_steps,
                                        double decay) {
  if (max_steps < 1 || !(decay > 0.0)) throw Error("linear_decay_ratios: invalid max_steps or decay");
  std::vector<double> ratios;
  Matrix Ak = Matrix::Identity(A_K.rows(), A_K.cols());
  for (int k = 0; k < max_steps; ++k) {
    const Matrix M = Ak.transpose() * W * Ak;
    ratios.push_back(max_generalized_eigenvalue(0.5 * (M + M.transpose()), Q));
    if (ratios.back() <= decay * ratios.front()) break;
    Ak = (A_K * Ak).eval();
  }
  return ratios;
}

DecayFit fit_decay(const std::vector<double>& max_ratio, double rho_min_squared, int points) {
  if (!(rho_min_squared >= 0.0 && rho_min_squared < 1.0) || points < 1) {
    throw Error(fmt::format("fit_decay: need rho_min^2 in [0, 1) and points >= 1 (got {}, {})",
                            rho_min_squared, points));
  }
  DecayFit best;
  best.gamma = kInf;
  for (int j = 1; j <= points; ++j) {
    const double rho = rho_min_squared + (1.0 - rho_min_squared) * j / (points + 1.0);
    if (!(rho > 0.0)) continue;
    const double C = decay_constant(max_ratio, rho);
    const double gamma = C / (1.0 - rho);
    if (gamma < best.gamma) best = {C, rho, gamma};
  }
  return best;
}

EpsilonSearch bisect_epsilon(const Problem& problem, const Matrix& K, const Matrix& unit_probes,
                             double eps_max, double rel_tol, const RolloutSettings& settings) {
  if (!(eps_max > 0.0) || !std::isfinite(eps_max)) {
    throw Error(fmt::format("bisect_epsilon: eps_max must be positive and finite, got {}", eps_max));
  }
  if (!(rel_tol > 0.0)) throw Error("bisect_epsilon: rel_tol must be positive");
  EpsilonSearch out;
  auto admissible = [&](double eps) {
    ++out.iterations;
    return simulate_lqr(problem, K, std::sqrt(eps) * unit_probes, settings).all_admissible();
  };
  if (admissible(eps_max)) {
    out.epsilon = eps_max;
    out.at_upper_end = true;
    return out;
  }
  double hi = eps_max, lo = 0.5 * eps_max;
  int halvings = 0;
  while (!admissible(lo)) {
    hi = lo;
    lo *= 0.5;
    if (++halvings >= 60) return out;  // epsilon = 0: not even a tiny ball is admissible
  }
  const auto wide = [rel_tol](double a, double b) { return b - a > rel_tol * a; };
  out.epsilon = detail::bisect_accepted(lo, hi, admissible, wide, INT_MAX);
  return out;
}

int min_tail(double C, double rho) {
  if (!(rho > 0.0 && rho < 1.0)) throw Error("min_tail: rho must lie in (0, 1)");
  if (!(C > 1.0)) return 0;
  int M = static_cast<int>(std::ceil(std::log(C) / -std::log(rho)));
  // Guard the rounding of the logarithms: M is the smallest integer with C rho^M <= 1.
  while (M > 0 && C * std::pow(rho, M - 1) <= 1.0) --M;
  while (C * std::pow(rho, M) > 1.0) ++M;
  return M;
}

}  // namespace lqr_local
}  // namespace tcbench
