// Strategy "adp-pi" (theory §3, [D]): Hewer's iteration on the linearised orbital model (theory §7.2
// test ii), the nonlinear orbital certificate, determinism across thread counts, and option handling.
#include "tcbench/terminal/adp_policy_iteration.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstdio>

#include "strategy_test_support.hpp"
#include "tcbench/error.hpp"
#include "tcbench/horizon.hpp"
#include "tcbench/lqr.hpp"
#include "tcbench/systems/catalog.hpp"
#include "tcbench/terminal/basis_terminal_cost.hpp"
#include "tcbench/terminal/option_reader.hpp"

namespace tcbench {
namespace {

using namespace tcbench::test;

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
  // The seed's Omega: on the larger auto one (0.171) this K0 leaves U from two of the samples.
  o.omega = 0.12;
  o.tolerance = 1e-11;
  o.eval_samples = 20;
  o.sphere_samples = 2;
  const PiRun r = run_policy_iteration(p, AdpPolicyIteration(o).options());
  EXPECT_EQ(r.initial_inadmissible, 0);
  EXPECT_EQ(r.min_design_rank, 30);
  EXPECT_EQ(r.inner_failures, 0);
  ASSERT_TRUE(r.tolerance_reached);
  Matrix K = K0;
  for (std::size_t i = 0; i < r.weights.size(); ++i) {
    const Matrix F = A + B * K;
    const Matrix P = lyapunov(F, Q + K.transpose() * R * K);
    const auto [Pw, cubic] = quadratic_part(*r.basis, r.weights[i]);
    EXPECT_LE(max_rel(Pw, P), 1e-9) << "Hewer iterate " << i;
    EXPECT_LE(cubic / P.cwiseAbs().maxCoeff(), 1e-9) << "iterate " << i;
    std::printf("[ info ] Hewer iterate %zu: rel. error %.3g, rel. distance to DARE %.3g, c_pi %.3g\n", i,
                max_rel(Pw, P), max_rel(P, lqr.P), r.c_pi_history[i]);
    // K_{i+1} = -(R + B'P_iB)^{-1} B'P_iA.
    K = -(R + B.transpose() * P * B).ldlt().solve(B.transpose() * P * A);
  }
  EXPECT_LE(max_rel(quadratic_part(*r.basis, r.w_final()).first, lqr.P), 1e-9);
  EXPECT_LE(static_cast<int>(r.weights.size()), 10);  // quadratic convergence: a few steps
}

TEST(AdpPi, OrbitalCertificate) {
  const Problem p = make_problem("orbital");
  const auto o = test::orbital_test_options(AdpPolicyIteration::Options());
  const AdpPolicyIteration pi(o);
  const PiRun r = run_policy_iteration(p, pi.options());
  const TrainedTerminal t = certify_policy_iteration(p, pi.options(), r);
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
  test::expect_seed_horizons(cert, c);
}

TEST(AdpPi, SameResultAtOneAndTwoThreads) {
  auto o = test::quick_test_options(AdpPolicyIteration::Options());
  o.train_samples = 40;
  test::expect_same_at_one_and_two_threads(AdpPolicyIteration(o), make_problem("orbital"));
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
  const PiRun r = run_policy_iteration(p, AdpPolicyIteration(o).options());
  EXPECT_EQ(r.initial_inadmissible, 15);
  o.initial_gain = Matrix::Zero(2, 1);
  EXPECT_THROW((void)run_policy_iteration(p, AdpPolicyIteration(o).options()), Error);
}

TEST(AdpPi, OptionsParseValidateAndNameTheField) {
  const auto o = test::expect_learned_defaults<AdpPolicyIteration>();
  EXPECT_EQ(o.max_iterations, AdpPolicyIteration::Options().max_iterations);
  EXPECT_FALSE(o.initial_gain.has_value());
  test::expect_rejected_naming_the_key<AdpPolicyIteration>(
      "admissibility_steps=0 degrees= seed=-2 scale_features=2 newton_tol=0");
  for (const auto& info : AdpPolicyIteration::option_infos()) EXPECT_FALSE(info.meaning.empty()) << info.name;
}

}  // namespace
}  // namespace tcbench
