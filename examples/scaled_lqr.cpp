// A user's terminal-cost strategy, "scaled-lqr": V_f(x) = alpha x'Px with P the DARE solution of the
// linearisation at the origin and alpha >= 1 an option. Scaling the LQR cost up buys a margin in its
// decrease, V_f(f(x, Kx)) - V_f(x) + l(x, Kx) = (1 - alpha) l(x, Kx) on a linear model, which the
// nonlinearity eats into away from the origin; the certificate measures how much of it is left.
//
// The pieces a strategy has (docs/extending.md): its terminal cost (a TerminalCost that is const,
// thread-safe and does not allocate), its options declared once in an option table, a training
// function that returns the cost with its certificate, and a codec so that `tcbench train --save`
// can keep the trained cost.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <tcbench/extend.hpp>
#include <utility>
#include <vector>

#include "extensions.hpp"

namespace example {

using tcbench::Matrix;
using tcbench::VectorView;

/// V_f(x) = alpha x'Px. Evaluations write into the caller's storage and allocate nothing: they run
/// inside Ipopt's callbacks, on every worker thread at once.
class ScaledQuadraticCost final : public tcbench::TerminalCost {
 public:
  ScaledQuadraticCost(Matrix P, double alpha) : P_(std::move(P)), alpha_(alpha) {}

  [[nodiscard]] double value(const VectorView& x) const override {
    double v = 0.0;
    for (Eigen::Index j = 0; j < x.size(); ++j) v += x(j) * P_.col(j).dot(x);
    return alpha_ * v;
  }
  void gradient(const VectorView& x, tcbench::VectorOut g) const override {
    g.noalias() = (2.0 * alpha_) * (P_ * x);
  }
  void hessian(const VectorView&, tcbench::MatrixOut H) const override { H = (2.0 * alpha_) * P_; }
  [[nodiscard]] std::string describe() const override { return fmt::format("{} x'Px", alpha_); }

  [[nodiscard]] const Matrix& P() const { return P_; }
  [[nodiscard]] double alpha() const { return alpha_; }

 private:
  Matrix P_;
  double alpha_;
};

/// The option fields; ScaledLqrStrategy::Options gives them the table's defaults.
struct ScaledLqrOptionFields {
  double alpha;
  std::optional<double> omega;  // nullopt: auto, tcbench's rule for Omega (docs/theory.md §8.2)
  int samples;
  int refine;
  std::uint64_t seed;
};

using ScaledLqrStrategy = tcbench::TabledStrategy<ScaledLqrOptionFields>;

// Found by argument-dependent lookup: the strategy's name, description and options, declared once.
const tcbench::OptionTable<ScaledLqrOptionFields>& option_table_of(
    std::type_identity<ScaledLqrOptionFields>) {
  using O = ScaledLqrOptionFields;
  const tcbench::ValueCheck<double> at_least_one = [](const double& v) -> tcbench::Complaint {
    if (v >= 1.0 && std::isfinite(v)) return std::nullopt;
    return fmt::format("must be a finite number >= 1, got {}", v);
  };
  static const tcbench::OptionTable<O> table(
      "scaled-lqr",
      "V_f = alpha x'Px, P the DARE solution of the linearisation (tcbench's examples/scaled_lqr.cpp)",
      {tcbench::number_option<O>("alpha", "2", "factor on the LQR cost x'Px (>= 1)", &O::alpha, at_least_one),
       tcbench::auto_option<O>("omega",
                               fmt::format("{}; half-width of the box [-omega, omega]^nx where the decrease "
                                           "is checked",
                                           tcbench::kAutoOmegaRule),
                               &O::omega, tcbench::positive()),
       tcbench::integer_option<O>("samples", "500", "uniform check points of the box (plus its vertices)",
                                  &O::samples, tcbench::at_least(1)),
       tcbench::integer_option<O>("refine", "8", "worst check points refined by a local search", &O::refine,
                                  tcbench::at_least(0)),
       tcbench::seed_option<O>("seed", "1", "seed of the check points", &O::seed)});
  return table;
}

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// The decrease defect [V_f(f(x, Kx)) - V_f(x) + l(x, Kx)] / l(x, 0) at x, with the round-off of its
// evaluation (64 eps_mach (|V_f(f(x, Kx))| + |V_f(x)| + l(x, Kx)) / l(x, 0), as tcbench's lqr allows).
struct Defect {
  double ratio = -kInf;  // -infinity at the origin, where there is nothing to decrease
  double roundoff = 0.0;
};

// +infinity where the defect is not finite, so that a model or cost that breaks down counts against
// the certificate. (Never hand a NaN to std::max: std::max(worst, NaN) returns worst, and the
// breakdown would pass unnoticed.)
Defect defect_at(const tcbench::Problem& problem, const tcbench::LqrSolution& lqr,
                 const ScaledQuadraticCost& V, const tcbench::Vector& x) {
  Defect d;
  const double l0 = problem.cost.state_part(x);
  if (!(l0 > 0.0)) return d;
  const tcbench::Vector u = lqr.K * x;
  const double vn = V.value(problem.system->f(x, u)), v = V.value(x), l = problem.cost.value(x, u);
  d.ratio = (vn - v + l) / l0;
  d.roundoff = 64.0 * std::numeric_limits<double>::epsilon() * (std::abs(vn) + std::abs(v) + l) / l0;
  if (!std::isfinite(d.ratio)) d.ratio = kInf;
  return d;
}

// The largest defect on Omega. Samples find where it is large, not how large it gets, and a decrease
// that holds on every sample can fail between them: from each of the `refine` worst samples a compass
// search (steps halved down to 1e-6 of Omega's width, never leaving Omega) climbs to a local maximum.
double max_defect(const tcbench::Problem& problem, const tcbench::LqrSolution& lqr,
                  const ScaledQuadraticCost& V, const Matrix& points, const tcbench::Box& omega, int refine) {
  std::vector<std::pair<double, Eigen::Index>> ranked;
  for (Eigen::Index j = 0; j < points.cols(); ++j)
    ranked.emplace_back(defect_at(problem, lqr, V, points.col(j)).ratio, j);
  std::sort(ranked.begin(), ranked.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  double worst = ranked.front().first;
  const double width = (omega.upper - omega.lower).maxCoeff();
  for (int r = 0; r < std::min(refine, static_cast<int>(ranked.size())); ++r) {
    tcbench::Vector x = points.col(ranked[r].second);
    double best = ranked[r].first;
    if (!std::isfinite(best)) continue;  // +infinity: nothing to climb; -infinity: the origin
    for (double step = 0.25 * width; step > 1e-6 * width; step *= 0.5) {
      for (bool moved = true; moved;) {
        moved = false;
        for (Eigen::Index i = 0; i < x.size(); ++i) {
          for (const double sign : {1.0, -1.0}) {
            tcbench::Vector y = x;
            y(i) = std::clamp(y(i) + sign * step, omega.lower(i), omega.upper(i));
            const double d = defect_at(problem, lqr, V, y).ratio;
            if (d > best) {
              best = d;
              x = y;
              moved = true;
            }
          }
        }
      }
    }
    worst = std::max(worst, best);
  }
  return worst;
}

// The self-check of the estimate: the defect stays below c_used (up to round-off) on `count`
// independent uniform points of Omega, drawn from a seed stream other than the samples', so that the
// points the estimate was made on do not grade it. Its margin is min (c_used - defect).
tcbench::SelfCheck decrease_check(const tcbench::Problem& problem, const tcbench::LqrSolution& lqr,
                                  const ScaledQuadraticCost& V, const tcbench::Box& omega, double c_used,
                                  int count, std::uint64_t seed) {
  tcbench::SeededGenerator generator(seed + 0x9E3779B97F4A7C15ULL);
  const Matrix points = tcbench::uniform_points(generator, omega, count);
  if (!std::isfinite(c_used)) return {"decrease_on_omega", false, -kInf, "c_used is not finite"};
  bool passed = true;
  double margin = kInf;
  int evaluated = 0;
  for (Eigen::Index j = 0; j < points.cols(); ++j) {
    const Defect d = defect_at(problem, lqr, V, points.col(j));
    if (d.ratio == -kInf) continue;  // the origin
    ++evaluated;
    margin = std::min(margin, c_used - d.ratio);  // -infinity where the defect is not finite
    passed = passed && d.ratio <= c_used + d.roundoff;
  }
  return {"decrease_on_omega", passed, margin,
          fmt::format("[V_f(f(x, Kx)) - V_f(x) + l(x, Kx)] / l(x, 0) <= c_used (+ round-off) on {} "
                      "independent uniform points of Omega; margin = min (c_used - defect)",
                      evaluated)};
}

// The certificate: the constants of the seed's Theorem 5 (as "lqr" has them) for alpha x'Px, and the
// self-checks that back them.
void certify(const tcbench::Problem& problem, const tcbench::LqrSolution& lqr, const ScaledQuadraticCost& V,
             const ScaledLqrStrategy::Options& o, tcbench::Certificate& c) {
  const int n = problem.nx();
  const Matrix& Q = problem.cost.Q();
  // The box where the built-ins measure their constants too, so that the report may rank the horizons.
  const tcbench::OmegaChoice w = tcbench::choose_omega(problem, o.omega, "scaled-lqr");
  if (w.automatic) c.set_auto("omega", w.omega);
  const tcbench::Box omega = tcbench::Box::uniform(n, -w.omega, w.omega);
  tcbench::SeededGenerator generator(o.seed);
  Matrix points(n, o.samples + (1 << n));
  points << tcbench::uniform_points(generator, omega, o.samples), tcbench::box_vertices(omega);
  const double c_sampled = max_defect(problem, lqr, V, points, omega, o.refine);
  // The seed's Theorem 5 asks for c < 1 in V_f(f(x, Kx)) - V_f(x) <= -l(x, Kx) + c l(x, 0); a negative
  // defect is a margin the theorem has no use for, so c = max(c_sampled, 0).
  const double c_used = std::max(c_sampled, 0.0);
  // tcbench's compiled helpers, not Eigen's eigensolvers in this file: they would add about 10 s to
  // its build (docs/extending.md, "Build time").
  const double vf_ratio = o.alpha * tcbench::lqr_local::max_generalized_eigenvalue(lqr.P, Q);
  const double epsilon = tcbench::lqr_local::epsilon_in_box(Q, omega);
  const double vbar = tcbench::lqr_local::max_state_cost(Q, problem.system->state_box());
  c.set("alpha", o.alpha, "option alpha");
  c.set("omega", w.omega, "Omega = [-omega, omega]^nx");
  c.set("c_sampled", c_sampled,
        fmt::format("max over Omega of [V_f(f(x, Kx)) - V_f(x) + l(x, Kx)] / l(x, 0): {} uniform points and "
                    "the vertices, the {} worst refined by compass search",
                    o.samples, o.refine));
  c.set("c_used", c_used, "max(c_sampled, 0), the c of the seed's Theorem 5");
  c.set("vf_ratio", vf_ratio, "alpha lambda_max(Q^-1/2 P Q^-1/2) = sup_x V_f(x) / l(x, 0)");
  c.set("epsilon", epsilon, "largest eps with {x'Qx <= eps} inside Omega");
  c.set("vbar", vbar, "max over the state box of l(x, 0)");
  c.checks.push_back(decrease_check(problem, lqr, V, omega, c_used, o.samples, o.seed));
  // Positivity on X: V_f = alpha x'Px is positive away from 0 exactly when P is positive definite (an
  // eigenvalue, not samples, decides it for a quadratic; a general V_f needs samples of X).
  const double lambda_min = tcbench::lqr_local::min_eigenvalue(lqr.P);
  c.checks.push_back(
      {"positive_on_x", lambda_min > 0.0, lambda_min, "lambda_min(P) > 0: V_f(x) > 0 for x != 0"});
  // What the horizon rests on (docs/theory.md §8.1): the seed's Theorem 5 with constants on that box.
  c.bound = tcbench::kSeedTheorem5ReadingB;
  c.bound_set = tcbench::box_set_text(w.omega, n);
  if (!std::isfinite(c_sampled)) {
    c.horizon_source = "not computed: the decrease defect is not finite somewhere on Omega";
    return;
  }
  if (!(c_used < 1.0)) {
    c.horizon_source = fmt::format("not computed: c_sampled = {:.3g} >= 1", c_sampled);
    return;
  }
  // The theorem reads gamma with V_N'(x) <= gamma l(x, 0) for every horizon N', not only V_0 = V_f.
  // The candidate inputs u = Kx give it while their rollout stays in Omega and U: summing the decrease
  // V_f(x+) - V_f(x) <= -l(x, Kx) + c l(x, 0) along it bounds every V_N'(x) by V_f(x) / (1 - c).
  const double gamma = vf_ratio / (1.0 - c_used);
  c.set("gamma", gamma, "vf_ratio / (1 - c_used): V_N'(x) <= gamma l(x, 0) for every N'");
  try {
    c.horizon = tcbench::horizon::seed_horizon(gamma, epsilon, vbar, c_used, tcbench::horizon::Reading::kB);
    c.horizon_source = "seed's Theorem 5, reading B, with c = c_used and gamma = vf_ratio / (1 - c_used)";
  } catch (const tcbench::Error& e) {
    c.horizon_source = fmt::format("not computed: {}", e.what());
  }
}

// How trained costs become JSON and back: the numbers that define V_f are alpha and P.
tcbench::TerminalCostCodec scaled_quadratic_codec() {
  return {[](const tcbench::TerminalCost& cost) {
            const auto* c = dynamic_cast<const ScaledQuadraticCost*>(&cost);
            if (c == nullptr) throw tcbench::Error("scaled-lqr: not a ScaledQuadraticCost");
            return nlohmann::json{{"alpha", c->alpha()}, {"P", tcbench::json_matrix(c->P())}};
          },
          [](const tcbench::Problem& problem,
             const tcbench::CostFields& f) -> std::shared_ptr<const tcbench::TerminalCost> {
            const double alpha = f.number("alpha");
            if (alpha < 1.0) f.fail("alpha", fmt::format("must be >= 1, got {}", alpha));
            return std::make_shared<const ScaledQuadraticCost>(f.matrix("P", problem.nx(), problem.nx()),
                                                               alpha);
          }};
}

}  // namespace

// Found by argument-dependent lookup: what ScaledLqrStrategy::train runs.
tcbench::TrainedTerminal train_terminal(const tcbench::Problem& problem,
                                        const ScaledLqrStrategy::Options& options) {
  const tcbench::Stopwatch watch;
  const tcbench::LqrSolution lqr = tcbench::lqr_at_origin(problem);
  auto cost = std::make_shared<const ScaledQuadraticCost>(lqr.P, options.alpha);
  tcbench::TrainedTerminal t;
  t.strategy = t.certificate.strategy = ScaledLqrStrategy::option_table().strategy();
  certify(problem, lqr, *cost, options, t.certificate);
  t.cost = std::move(cost);
  t.offline_time_s = watch.wall_s();
  t.offline_cpu_s = watch.cpu_s();
  return t;
}

void register_scaled_lqr() { tcbench::register_tabled_strategy<ScaledLqrStrategy>(scaled_quadratic_codec()); }

}  // namespace example
