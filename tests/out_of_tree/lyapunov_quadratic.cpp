// "lyapunov-quadratic": V_f(x) = x'Px where P is the cost of a detuned LQR law u = Kx on the
// linearisation, K the LQR gain for the input weight rho R and P the solution of the Lyapunov equation
// (A + BK)'P(A + BK) - P + Q + K'RK = 0. Its certificate makes the checks docs/extending.md asks of an
// honest one: the decrease on Omega, sampled and then refined locally around the worst samples, with
// c_used = max(c_sampled, 0) < 1 checked on independent points; positivity (P positive definite); the
// law admissible on Omega; NaN counted as a failure; and a gamma that bounds every V_N', not only V_f.
// A codec keeps trained costs in files (`train --save`, `simulate --terminal-file`).
#include <fmt/format.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <numeric>
#include <optional>
#include <string>
#include <tcbench/horizon.hpp>
#include <tcbench/lqr.hpp>
#include <tcbench/random.hpp>
#include <tcbench/stopwatch.hpp>
#include <tcbench/terminal/auto_defaults.hpp>
#include <tcbench/terminal/cost_codec.hpp>
#include <tcbench/terminal/option_table.hpp>
#include <tcbench/terminal/sampling.hpp>
#include <tcbench/terminal/tabled_strategy.hpp>
#include <utility>
#include <vector>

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
  [[nodiscard]] const Matrix& P() const { return P_; }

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
      {tcbench::number_option<O>("rho", "4", "input weight factor of the detuned gain", &O::rho,
                                 tcbench::positive()),
       tcbench::auto_option<O>("omega",
                               fmt::format("{}; Omega = [-omega, omega]^nx", tcbench::kAutoOmegaRule),
                               &O::omega, tcbench::positive()),
       tcbench::integer_option<O>("samples", "400", "uniform points of Omega", &O::samples,
                                  tcbench::at_least(1)),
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

constexpr double kInf = std::numeric_limits<double>::infinity();

// The decrease defect at x relative to l(x, 0), and the round-off of its evaluation. +infinity where
// it is NaN or infinite, so that a model or cost that breaks down counts against the certificate
// (std::max(worst, NaN) keeps worst: a NaN must never be handed to it); -infinity at the origin.
struct Defect {
  double ratio = -kInf;
  double roundoff = 0.0;
};

Defect defect(const tcbench::Problem& problem, const Law& law, const QuadraticCost& V, const Vector& x) {
  Defect d;
  const double l0 = problem.cost.state_part(x);
  if (!(l0 > 0.0)) return d;
  const Vector u = law.K * x;
  const double vn = V.value(problem.system->f(x, u)), v = V.value(x), l = problem.cost.value(x, u);
  d.ratio = (vn - v + l) / l0;
  d.roundoff = 64.0 * std::numeric_limits<double>::epsilon() * (std::abs(vn) + std::abs(v) + l) / l0;
  if (!std::isfinite(d.ratio)) d.ratio = kInf;
  return d;
}

// Sampling finds where the defect is large, not its maximum. From each of the `refine` worst samples
// a random local search climbs: rounds of 16 trial points uniform in a cube of half-width r around the
// best point so far (clamped to Omega), r halved after a round without gain, from omega / 4 down to
// 1e-6 omega. (A random climber, not the compass search of docs/extending.md: this strategy is meant
// to be a second, independently written one.)
double refined_defect(const tcbench::Problem& problem, const Law& law, const QuadraticCost& V,
                      const Matrix& points, double half_width, int refine, std::uint64_t seed) {
  std::vector<double> values(static_cast<std::size_t>(points.cols()));
  for (Eigen::Index j = 0; j < points.cols(); ++j)
    values[static_cast<std::size_t>(j)] = defect(problem, law, V, points.col(j)).ratio;
  std::vector<std::size_t> order(values.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return values[a] > values[b]; });
  double worst = values[order.front()];
  tcbench::SeededGenerator climb(seed + 1);
  for (std::size_t s = 0; s < std::min(order.size(), static_cast<std::size_t>(refine)); ++s) {
    Vector at = points.col(static_cast<Eigen::Index>(order[s]));
    double best = values[order[s]];
    if (!std::isfinite(best)) continue;
    double r = 0.25 * half_width;
    for (int round = 0; round < 400 && r > 1e-6 * half_width; ++round) {
      bool gained = false;
      for (int trial = 0; trial < 16; ++trial) {
        Vector y = at;
        for (Eigen::Index i = 0; i < y.size(); ++i)
          y(i) = std::clamp(y(i) + climb.symmetric(r), -half_width, half_width);
        const double d = defect(problem, law, V, y).ratio;
        if (d > best) best = d, at = y, gained = true;
      }
      if (!gained) r *= 0.5;
    }
    worst = std::max(worst, best);
  }
  return worst;
}

// The estimate c_used checked on independent points (another seed stream): defect <= c_used up to
// round-off; margin = min (c_used - defect).
tcbench::SelfCheck decrease_check(const tcbench::Problem& problem, const Law& law, const QuadraticCost& V,
                                  double half_width, double c_used, int count, std::uint64_t seed) {
  if (!std::isfinite(c_used)) return {"decrease_on_omega", false, -kInf, "c_used is not finite"};
  tcbench::SeededGenerator generator(seed ^ 0x5DEECE66DULL);
  const Matrix points = tcbench::uniform_cube_points(generator, problem.nx(), half_width, count);
  bool passed = true;
  double margin = kInf;
  for (Eigen::Index j = 0; j < points.cols(); ++j) {
    const Defect d = defect(problem, law, V, points.col(j));
    if (d.ratio == -kInf) continue;
    margin = std::min(margin, c_used - d.ratio);
    passed = passed && d.ratio <= c_used + d.roundoff;
  }
  return {"decrease_on_omega", passed, margin, "defect <= c_used on independent points of Omega"};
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

  // Omega = [-omega, omega]^nx, by the rule of the built-ins when `auto`, so that the report ranks this
  // horizon beside theirs; its samples are uniform points of the cube and its vertices.
  const tcbench::OmegaChoice w = tcbench::choose_omega(problem, o.omega, "lyapunov-quadratic");
  if (w.automatic) c.set_auto("omega", w.omega);
  const Matrix vertices = tcbench::box_vertices(tcbench::Box::uniform(n, -w.omega, w.omega));
  tcbench::SeededGenerator generator(o.seed);
  Matrix points(n, o.samples + vertices.cols());
  points << tcbench::uniform_cube_points(generator, n, w.omega, o.samples), vertices;

  const double c_defect = refined_defect(problem, law, *cost, points, w.omega, o.refine, o.seed);
  const double min_eig = Eigen::SelfAdjointEigenSolver<Matrix>(law.P).eigenvalues().minCoeff();
  double worst_input = 0.0;  // max over Omega's vertices of |Kx|_inf / u_max: Kx is linear, so they bound it
  const tcbench::Box& U = problem.system->input_box();
  for (Eigen::Index j = 0; j < vertices.cols(); ++j) {
    const Vector u = law.K * vertices.col(j);
    for (Eigen::Index i = 0; i < u.size(); ++i)
      worst_input = std::max(worst_input, u(i) >= 0 ? u(i) / U.upper(i) : u(i) / U.lower(i));
  }
  const double c_used = std::max(c_defect, 0.0);
  const double ratio =
      Eigen::GeneralizedSelfAdjointEigenSolver<Matrix>(law.P, problem.cost.Q()).eigenvalues().maxCoeff();
  double vbar = 0.0;
  const Matrix corners = tcbench::box_vertices(problem.system->state_box());
  for (Eigen::Index j = 0; j < corners.cols(); ++j)
    vbar = std::max(vbar, problem.cost.state_part(corners.col(j)));

  c.set("rho", o.rho, "option rho");
  c.set("c_sampled", c_defect, "max over Omega of the decrease defect / l(x, 0), sampled and refined");
  c.set("vf_ratio", ratio, "sup V_f(x) / l(x, 0) = lambda_max(P, Q)");
  c.set("epsilon", w.omega * w.omega / problem.cost.Q().inverse().diagonal().maxCoeff(),
        "largest eps with B_eps inside Omega");
  c.set("vbar", vbar, "max over X of l(x, 0)");
  c.set("c_used", c_used, "max(c_sampled, 0)");
  c.checks.push_back(decrease_check(problem, law, *cost, w.omega, c_used, o.samples, o.seed));
  c.checks.push_back(
      {"positive_definite", min_eig > 0.0, min_eig, "lambda_min(P) > 0: V_f > 0 on X minus 0"});
  c.checks.push_back({"law_admissible", worst_input <= 1.0, 1.0 - worst_input, "Kx in U on Omega"});
  c.bound = tcbench::kSeedTheorem5ReadingB;
  c.bound_set = tcbench::box_set_text(w.omega, n);
  if (!(c_used < 1.0)) {
    c.horizon_source = fmt::format("not computed: c_sampled = {:.3g} >= 1", c_defect);
  } else {
    // The candidate u = Kx gives V_N'(x) <= V_f(x) / (1 - c) on B_eps for every N', so this gamma
    // bounds the value functions the theorem reads (vf_ratio alone bounds only V_0 = V_f).
    const double gamma = ratio / (1.0 - c_used);
    c.set("gamma", gamma, "vf_ratio / (1 - c_used)");
    try {
      c.horizon = tcbench::horizon::seed_horizon(gamma, *c.get("epsilon"), vbar, c_used,
                                                 tcbench::horizon::Reading::kB);
      c.horizon_source = "seed's Theorem 5, reading B, gamma = vf_ratio / (1 - c)";
    } catch (const tcbench::Error& e) {
      c.horizon_source = fmt::format("not computed: {}", e.what());
    }
  }
  t.cost = std::move(cost);
  t.offline_time_s = watch.wall_s();
  t.offline_cpu_s = watch.cpu_s();
  return t;
}

// The codec lets `train --save` keep a trained cost and the sweep's workers receive it: P is all of it.
void register_lyapunov_quadratic() {
  tcbench::register_tabled_strategy<LyapunovStrategy>(
      {[](const tcbench::TerminalCost& cost) {
         const auto* q = dynamic_cast<const QuadraticCost*>(&cost);
         if (q == nullptr) throw tcbench::Error("lyapunov-quadratic: not a QuadraticCost");
         return nlohmann::json{{"P", tcbench::json_matrix(q->P())}};
       },
       [](const tcbench::Problem& problem,
          const tcbench::CostFields& f) -> std::shared_ptr<const tcbench::TerminalCost> {
         return std::make_shared<const QuadraticCost>(f.matrix("P", problem.nx(), problem.nx()));
       }});
}

}  // namespace vdp
