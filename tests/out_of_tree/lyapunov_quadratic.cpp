// "lyapunov-quadratic": V_f(x) = x'Px where P is the cost of a detuned LQR law u = Kx on the
// linearisation, K the LQR gain for the input weight rho R and P the solution of the Lyapunov equation
// (A + BK)'P(A + BK) - P + Q + K'RK = 0. Its certificate makes the checks docs/extending.md asks of an
// honest one: the decrease on Omega, sampled and then refined locally around the worst samples;
// positivity (P positive definite); the law admissible on Omega; NaN counted as a failure; and a
// gamma that bounds every V_N', not only V_f.
#include <fmt/format.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <tcbench/horizon.hpp>
#include <tcbench/lqr.hpp>
#include <tcbench/random.hpp>
#include <tcbench/stopwatch.hpp>
#include <tcbench/terminal/auto_defaults.hpp>
#include <tcbench/terminal/option_table.hpp>
#include <tcbench/terminal/sampling.hpp>
#include <tcbench/terminal/tabled_strategy.hpp>

#include "additions.hpp"

namespace vdp {

using tcbench::Matrix;
using tcbench::Vector;
using tcbench::VectorView;

class QuadraticCost final : public tcbench::TerminalCost {
 public:
  explicit QuadraticCost(Matrix P) : P_(std::move(P)) {}
  [[nodiscard]] double value(const VectorView& x) const override {
    double v = 0.0;
    for (Eigen::Index j = 0; j < x.size(); ++j) v += x(j) * P_.col(j).dot(x);
    return v;
  }
  void gradient(const VectorView& x, tcbench::VectorOut g) const override { g.noalias() = 2.0 * (P_ * x); }
  void hessian(const VectorView&, tcbench::MatrixOut H) const override { H = 2.0 * P_; }
  [[nodiscard]] std::string describe() const override { return "x'Px (detuned-LQR Lyapunov)"; }

 private:
  Matrix P_;
};

struct LyapunovOptionFields {
  double rho;
  std::optional<double> omega;
  int samples;
  int refine;
  std::uint64_t seed;
};

using LyapunovStrategy = tcbench::TabledStrategy<LyapunovOptionFields>;

const tcbench::OptionTable<LyapunovOptionFields>& option_table_of(std::type_identity<LyapunovOptionFields>) {
  using O = LyapunovOptionFields;
  static const tcbench::OptionTable<O> table(
      "lyapunov-quadratic", "V_f = x'Px, the cost of the LQR gain for rho R (held-out project)",
      tcbench::OptionMessageStyle::kQuoted,
      {tcbench::number_option<O>("rho", "4", "input weight factor of the detuned gain", &O::rho, tcbench::positive()),
       tcbench::auto_option<O>("omega", fmt::format("{}; Omega = [-omega, omega]^nx", tcbench::kAutoOmegaRule),
                               &O::omega, tcbench::positive()),
       tcbench::integer_option<O>("samples", "400", "uniform points of Omega", &O::samples, tcbench::at_least(1)),
       tcbench::integer_option<O>("refine", "8", "worst points refined by compass search", &O::refine,
                                  tcbench::at_least(0)),
       tcbench::seed_option<O>("seed", "1", "seed of the points", &O::seed)});
  return table;
}

namespace {

struct Law {
  Matrix K, P;
};

Law detuned_law(const tcbench::Problem& problem, double rho) {
  const auto [A, B] = tcbench::linearize_at_origin(*problem.system);
  const Matrix& Q = problem.cost.Q();
  const Matrix& R = problem.cost.R();
  const Matrix K = tcbench::solve_dare(A, B, Q, rho * R).K;
  const Matrix Acl = A + B * K;
  const Eigen::Index n = A.rows();
  // vec(P) = (I - Acl' (x) Acl')^-1 vec(Q + K'RK): small n only, which is all this plant needs.
  Matrix kron(n * n, n * n);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < n; ++j) kron.block(i * n, j * n, n, n) = Acl(j, i) * Acl.transpose();
  const Matrix rhs = Q + K.transpose() * R * K;
  const Vector p = (Matrix::Identity(n * n, n * n) - kron).fullPivLu().solve(rhs.reshaped());
  Matrix P = p.reshaped(n, n);
  return {K, 0.5 * (P + P.transpose())};
}

// The decrease defect at x relative to l(x, 0); +infinity where it is NaN or infinite, so that a
// model or cost that breaks down counts against the certificate (std::max(worst, NaN) keeps worst:
// a NaN must never be handed to it).
double defect(const tcbench::Problem& problem, const Law& law, const QuadraticCost& V, const Vector& x) {
  const double l0 = problem.cost.state_part(x);
  if (!(l0 > 0.0)) return -std::numeric_limits<double>::infinity();
  const Vector u = law.K * x;
  const double d = (V.value(problem.system->f(x, u)) - V.value(x) + problem.cost.value(x, u)) / l0;
  return std::isfinite(d) ? d : std::numeric_limits<double>::infinity();
}

// Sampling finds where the defect is large, not its maximum: a compass search (step halving, inside
// Omega) from each of the worst samples climbs to the local maximum.
double refined_defect(const tcbench::Problem& problem, const Law& law, const QuadraticCost& V, const Matrix& points,
                      const tcbench::Box& omega, int refine) {
  std::vector<std::pair<double, Eigen::Index>> ranked;
  for (Eigen::Index j = 0; j < points.cols(); ++j) ranked.emplace_back(defect(problem, law, V, points.col(j)), j);
  std::sort(ranked.begin(), ranked.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  double worst = ranked.front().first;
  for (int r = 0; r < std::min<int>(refine, static_cast<int>(ranked.size())); ++r) {
    Vector x = points.col(ranked[r].second);
    double best = ranked[r].first;
    for (double step = 0.25 * (omega.upper - omega.lower).maxCoeff(); step > 1e-6; step *= 0.5) {
      for (bool moved = true; moved;) {
        moved = false;
        for (Eigen::Index i = 0; i < x.size(); ++i)
          for (double sign : {1.0, -1.0}) {
            Vector y = x;
            y(i) = std::clamp(y(i) + sign * step, omega.lower(i), omega.upper(i));
            const double d = defect(problem, law, V, y);
            if (d > best) best = d, x = y, moved = true;
          }
      }
    }
    worst = std::max(worst, best);
  }
  return worst;
}

}  // namespace

tcbench::TrainedTerminal train_terminal(const tcbench::Problem& problem, const LyapunovStrategy::Options& o) {
  const tcbench::Stopwatch watch;
  const int n = problem.nx();
  const Law law = detuned_law(problem, o.rho);
  auto cost = std::make_shared<const QuadraticCost>(law.P);
  tcbench::TrainedTerminal t;
  t.strategy = t.certificate.strategy = LyapunovStrategy::option_table().strategy();
  tcbench::Certificate& c = t.certificate;

  const tcbench::OmegaChoice w = tcbench::choose_omega(problem, o.omega, "lyapunov-quadratic");
  if (w.automatic) c.set_auto("omega", w.omega);
  const tcbench::Box omega = tcbench::Box::uniform(n, -w.omega, w.omega);
  tcbench::SeededGenerator generator(o.seed);
  Matrix points(n, o.samples + (1 << n));
  points << tcbench::uniform_points(generator, omega, o.samples), tcbench::box_vertices(omega);

  const double c_defect = refined_defect(problem, law, *cost, points, omega, o.refine);
  const double min_eig = Eigen::SelfAdjointEigenSolver<Matrix>(law.P).eigenvalues().minCoeff();
  double worst_input = 0.0;  // max over Omega's vertices of |Kx|_inf / u_max: Kx is linear, so they bound it
  const Matrix vertices = tcbench::box_vertices(omega);
  const tcbench::Box& U = problem.system->input_box();
  for (Eigen::Index j = 0; j < vertices.cols(); ++j) {
    const Vector u = law.K * vertices.col(j);
    for (Eigen::Index i = 0; i < u.size(); ++i)
      worst_input = std::max(worst_input, u(i) >= 0 ? u(i) / U.upper(i) : u(i) / U.lower(i));
  }
  const double c_used = std::max(c_defect, 0.0);
  const double ratio = Eigen::GeneralizedSelfAdjointEigenSolver<Matrix>(law.P, problem.cost.Q()).eigenvalues().maxCoeff();
  double vbar = 0.0;
  const Matrix corners = tcbench::box_vertices(problem.system->state_box());
  for (Eigen::Index j = 0; j < corners.cols(); ++j) vbar = std::max(vbar, problem.cost.state_part(corners.col(j)));

  c.set("rho", o.rho, "option rho");
  c.set("c_sampled", c_defect, "max over Omega of the decrease defect / l(x, 0), sampled and refined");
  c.set("vf_ratio", ratio, "sup V_f(x) / l(x, 0) = lambda_max(P, Q)");
  c.set("epsilon", w.omega * w.omega / problem.cost.Q().inverse().diagonal().maxCoeff(),
        "largest eps with B_eps inside Omega");
  c.set("vbar", vbar, "max over X of l(x, 0)");
  c.checks.push_back({"decrease_on_omega", c_defect <= 0.0, -c_defect, "refined defect <= 0"});
  c.checks.push_back({"positive_definite", min_eig > 0.0, min_eig, "lambda_min(P) > 0: V_f > 0 on X minus 0"});
  c.checks.push_back({"law_admissible", worst_input <= 1.0, 1.0 - worst_input, "Kx in U on Omega"});
  c.bound = tcbench::kSeedTheorem5ReadingB;
  c.bound_set = tcbench::box_set_text(w.omega, n);
  if (!(c_used < 1.0)) {
    c.horizon_source = fmt::format("not computed: c_sampled = {:.3g} >= 1", c_defect);
  } else {
    // The candidate u = Kx gives V_N'(x) <= V_f(x) / (1 - c) on B_eps for every N', so this gamma
    // bounds the value functions the theorem reads (vf_ratio alone bounds only V_0 = V_f).
    const double gamma = ratio / (1.0 - c_used);
    c.set("gamma", gamma, "vf_ratio / (1 - max(c_sampled, 0))");
    c.horizon = tcbench::horizon::seed_horizon(gamma, *c.get("epsilon"), vbar, c_used, tcbench::horizon::Reading::kB);
    c.horizon_source = "seed's Theorem 5, reading B, gamma = vf_ratio / (1 - c)";
  }
  t.cost = std::move(cost);
  t.offline_time_s = watch.wall_s();
  t.offline_cpu_s = watch.cpu_s();
  return t;
}

void register_lyapunov_quadratic() { tcbench::register_tabled_strategy<LyapunovStrategy>(); }

}  // namespace vdp
