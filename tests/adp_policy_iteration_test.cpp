// Strategy "adp-pi" (theory §3, [D]): Hewer's iteration on the linearised orbital model (theory §7.2
// test ii), the nonlinear orbital certificate, determinism across thread counts, and option handling.
#include "tcbench/terminal/adp_policy_iteration.hpp"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstdio>

#include "tcbench/error.hpp"
#include "tcbench/horizon.hpp"
#include "tcbench/lqr.hpp"
#include "tcbench/systems/catalog.hpp"
#include "tcbench/terminal/basis_terminal_cost.hpp"
#include "tcbench/terminal/option_reader.hpp"

namespace tcbench {
namespace {

// P = M + F'PF for stable F, by the Kronecker form (I - F' (x) F') vec P = vec M.
Matrix lyapunov(const Matrix& F, const Matrix& M) {
  const auto n = F.rows();
  Matrix L = Matrix::Identity(n * n, n * n);
  for (Eigen::Index a = 0; a < n; ++a) {
    for (Eigen::Index b = 0; b < n; ++b) {
      for (Eigen::Index c = 0; c < n; ++c) {
        for (Eigen::Index d = 0; d < n; ++d) L(a + n * b, c + n * d) -= F(c, a) * F(d, b);
      }
    }
  }
  const Vector vecM = Eigen::Map<const Vector>(M.data(), n * n);
  const Vector vecP = L.partialPivLu().solve(vecM);
  const Matrix P = Eigen::Map<const Matrix>(vecP.data(), n, n);
  return 0.5 * (P + P.transpose());
}

Matrix quadratic_part(const MonomialBasis& basis, const Vector& w_scaled, double* cubic_max) {
  const Vector w = basis.unscaled_weights(w_scaled);
  const int n = basis.nx();
  Matrix P = Matrix::Zero(n, n);
  *cubic_max = 0.0;
  for (int k = 0; k < basis.size(); ++k) {
    if (basis.degree(k) != 2) {
      *cubic_max = std::max(*cubic_max, std::abs(w(k)));
      continue;
    }
    std::vector<int> idx;
    for (int j = 0; j < n; ++j) {
      for (int e = 0; e < basis.exponents()(k, j); ++e) idx.push_back(j);
    }
    if (idx[0] == idx[1]) {
      P(idx[0], idx[0]) = w(k);
    } else {
      P(idx[0], idx[1]) = P(idx[1], idx[0]) = 0.5 * w(k);
    }
  }
  return P;
}

double max_rel(const Matrix& M, const Matrix& ref) {
  return (M - ref).cwiseAbs().maxCoeff() / ref.cwiseAbs().maxCoeff();
}

TEST(AdpPi, LinearOrbitalReproducesHewersIteration) {
  const Problem p = make_problem("linear-orbital");
  auto [A, B] = linearize_at_origin(*p.system);
  const Matrix &Q = p.cost.Q(), &R = p.cost.R();
  const LqrSolution lqr = lqr_at_origin(p);
  // A stabilising gain that is not the optimal one: LQR of other weights.
  const Matrix K0 = solve_dare(A, B, Matrix::Identity(4, 4), 10.0 * Matrix::Identity(2, 2)).K;
  ASSERT_GT((K0 - lqr.K).norm(), 1.0);
  AdpPolicyIteration::Options o;
  o.initial_gain = K0;
  o.tolerance = 1e-11;
  o.eval_samples = 20;
  o.sphere_samples = 2;
  const PiRun r = AdpPolicyIteration(o).run(p);
  EXPECT_EQ(r.initial_inadmissible, 0);
  EXPECT_EQ(r.min_design_rank, 30);
  EXPECT_EQ(r.inner_failures, 0);
  ASSERT_TRUE(r.tolerance_reached);
  Matrix K = K0;
  for (std::size_t i = 0; i < r.weights.size(); ++i) {
    const Matrix F = A + B * K;
    const Matrix P = lyapunov(F, Q + K.transpose() * R * K);
    double cubic = 0.0;
    const Matrix Pw = quadratic_part(*r.basis, r.weights[i], &cubic);
    EXPECT_LE(max_rel(Pw, P), 1e-9) << "Hewer iterate " << i;
    EXPECT_LE(cubic / P.cwiseAbs().maxCoeff(), 1e-9) << "iterate " << i;
    std::printf("[ info ] Hewer iterate %zu: rel. error %.3g, rel. distance to DARE %.3g, c_pi %.3g\n", i,
                max_rel(Pw, P), max_rel(P, lqr.P), r.c_pi_history[i]);
    // K_{i+1} = -(R + B'P_iB)^{-1} B'P_iA.
    K = -(R + B.transpose() * P * B).ldlt().solve(B.transpose() * P * A);
  }
  double cubic = 0.0;
  EXPECT_LE(max_rel(quadratic_part(*r.basis, r.w_final(), &cubic), lqr.P), 1e-9);
  EXPECT_LE(static_cast<int>(r.weights.size()), 10);  // quadratic convergence: a few steps
}

#ifdef NDEBUG
constexpr bool kOptimised = true;
#else
constexpr bool kOptimised = false;
#endif

void print_certificate(const TrainedTerminal& t) {
  std::printf("[ info ] %s: offline %.2f s (cpu of the calling thread %.2f s), horizon %d (%s)\n",
              t.strategy.c_str(), t.offline_time_s, t.offline_cpu_s, t.certificate.horizon.value_or(-1),
              t.certificate.horizon_source.c_str());
  for (const auto& c : t.certificate.constants) {
    std::printf("[ info ]   %-20s = %-12.6g %s\n", c.name.c_str(), c.value, c.how.c_str());
  }
  for (const auto& c : t.certificate.checks) {
    std::printf("[ info ]   check %-26s %s margin %.3g: %s\n", c.name.c_str(), c.passed ? "PASS" : "FAIL",
                c.worst_margin, c.detail.c_str());
  }
}

const SelfCheck& check(const Certificate& c, const std::string& name) {
  for (const auto& chk : c.checks) {
    if (chk.name == name) return chk;
  }
  throw Error("no check " + name);
}

double constant(const Certificate& c, const std::string& name) {
  const auto v = c.get(name);
  if (!v) throw Error("no constant " + name);
  return *v;
}

// Debug builds are ~200x slower (nested AutoDiff of the orbital model): reduced configuration there,
// the strategy's defaults in optimised builds.
AdpPolicyIteration::Options orbital_options() {
  AdpPolicyIteration::Options o;
  if (!kOptimised) {
    o.train_samples = 40;
    o.eval_samples = 30;
    o.sphere_samples = 3;
    o.rollout_steps = 5;
    o.epsilon_directions = 4;
  }
  return o;
}

TEST(AdpPi, OrbitalCertificate) {
  const Problem p = make_problem("orbital");
  const AdpPolicyIteration::Options o = orbital_options();
  const AdpPolicyIteration pi(o);
  const PiRun r = pi.run(p);
  const TrainedTerminal t = pi.certify(p, r);
  print_certificate(t);
  const Certificate& cert = t.certificate;
  for (std::size_t i = 0; i < r.c_pi_history.size(); ++i) {
    std::printf("[ info ] PI iteration %zu: c_pi %.5f, change %.3g\n", i, r.c_pi_history[i],
                i == 0 ? std::nan("") : r.change_history[i - 1]);
  }
  // The initial law is the LQR gain of the linearisation, and it is admissible from every sample.
  EXPECT_LE((r.initial_gain - lqr_at_origin(p).K).norm(), 1e-12);
  EXPECT_EQ(r.initial_inadmissible, 0);
  ASSERT_TRUE(r.tolerance_reached);
  EXPECT_LE(r.change_history.back(), o.tolerance);
  for (std::size_t i = 0; i + 1 < r.change_history.size(); ++i) EXPECT_GT(r.change_history[i], o.tolerance);
  EXPECT_EQ(dynamic_cast<const BasisTerminalCost&>(*t.cost).weights(), r.w_final());
  const double c = constant(cert, "c_pi");
  EXPECT_EQ(c, r.c_pi_history.back());
  EXPECT_EQ(constant(cert, "iterations"), r.final_index);
  EXPECT_LT(c, 1.0);
  for (const char* name :
       {"lemma2_decrease", "lemma2_lower_bound", "greedy_converged", "pi_initial_law_admissible",
        "pi_tolerance_reached", "pi_inner_solves_converged", "pi_design_full_rank"}) {
    EXPECT_TRUE(check(cert, name).passed) << name;
  }
  const double gamma = constant(cert, "gamma"), eps = constant(cert, "epsilon"),
               vbar = constant(cert, "vbar");
  EXPECT_GE(gamma, constant(cert, "v_over_l_max"));
  EXPECT_EQ(eps, std::min(constant(cert, "epsilon_omega"), constant(cert, "epsilon_d")));
  EXPECT_EQ(constant(cert, "n0"), horizon::n0(gamma, eps, vbar));
  ASSERT_TRUE(cert.horizon.has_value());
  EXPECT_EQ(*cert.horizon, horizon::seed_horizon(gamma, eps, vbar, c, horizon::Reading::kB));
  EXPECT_EQ(constant(cert, "horizon_a"), horizon::seed_horizon(gamma, eps, vbar, c, horizon::Reading::kA));
}

TEST(AdpPi, SameResultAtOneAndTwoThreads) {
  const Problem p = make_problem("orbital");
  AdpPolicyIteration::Options o;
  o.max_iterations = 3;
  o.train_samples = 40;
  o.eval_samples = 16;
  o.sphere_samples = 1;
  o.rollout_steps = 2;
  o.epsilon_directions = 2;
  const AdpPolicyIteration pi(o);
  auto run_with = [&](int threads) {
    const tbb::global_control limit(tbb::global_control::max_allowed_parallelism,
                                    static_cast<std::size_t>(threads));
    return pi.train(p);
  };
  const TrainedTerminal a = run_with(1), b = run_with(2);
  EXPECT_EQ(dynamic_cast<const BasisTerminalCost&>(*a.cost).weights(),
            dynamic_cast<const BasisTerminalCost&>(*b.cost).weights());
  ASSERT_EQ(a.certificate.constants.size(), b.certificate.constants.size());
  for (std::size_t i = 0; i < a.certificate.constants.size(); ++i) {
    const auto& ca = a.certificate.constants[i];
    if (ca.name.ends_with("time_s")) continue;
    EXPECT_EQ(ca.value, b.certificate.constants[i].value) << ca.name;
  }
  ASSERT_EQ(a.certificate.checks.size(), b.certificate.checks.size());
  for (std::size_t i = 0; i < a.certificate.checks.size(); ++i) {
    EXPECT_EQ(a.certificate.checks[i].worst_margin, b.certificate.checks[i].worst_margin);
  }
}

TEST(AdpPi, RejectsAnInitialLawThatIsNotAdmissible) {
  // u = 0 on the unstable scalar system x+ = 2x + u: no finite cost, reported as a failed check.
  const Problem p = make_problem("linear-scalar");
  AdpPolicyIteration::Options o;
  o.initial_gain = Matrix::Zero(1, 1);
  o.degrees = {2};
  o.train_samples = 5;
  o.eval_samples = 10;
  o.sphere_samples = 0;
  o.max_iterations = 2;
  o.admissibility_steps = 200;
  const PiRun r = AdpPolicyIteration(o).run(p);
  EXPECT_EQ(r.initial_inadmissible, 15);
  o.initial_gain = Matrix::Zero(2, 1);
  EXPECT_THROW((void)AdpPolicyIteration(o).run(p), Error);
}

TEST(AdpPi, OptionsParseValidateAndNameTheField) {
  const auto& infos = AdpPolicyIteration::option_infos();
  const auto o = AdpPolicyIteration::from(OptionReader("adp-pi", {}, infos));
  const AdpPolicyIteration::Options d;
  EXPECT_EQ(o.degrees, d.degrees);
  EXPECT_EQ(o.train_samples, 80);
  EXPECT_EQ(o.eval_samples, 1000);
  EXPECT_EQ(o.tolerance, d.tolerance);
  EXPECT_EQ(o.max_iterations, d.max_iterations);
  EXPECT_FALSE(o.vbar.has_value());
  EXPECT_FALSE(o.initial_gain.has_value());
  auto message = [&](const StrategyOptions& given) {
    try {
      (void)AdpPolicyIteration::from(OptionReader("adp-pi", given, infos));
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(message({{"admissibility_steps", "0"}}).find("admissibility_steps"), std::string::npos);
  EXPECT_NE(message({{"degrees", ""}}).find("degrees"), std::string::npos);
  EXPECT_NE(message({{"seed", "-2"}}).find("seed"), std::string::npos);
  EXPECT_NE(message({{"scale_features", "2"}}).find("scale_features"), std::string::npos);
  EXPECT_NE(message({{"newton_tol", "0"}}).find("newton_tol"), std::string::npos);
  for (const auto& info : infos) EXPECT_FALSE(info.meaning.empty()) << info.name;
}

}  // namespace
}  // namespace tcbench
