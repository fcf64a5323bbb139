// Strategy "avi" (theory §2): the linear-quadratic sanity test of theory §2.3 / §7.2 (every Riccati
// iterate reproduced), the nonlinear orbital certificate (theory §2.2), determinism across thread
// counts, and option handling.
#include "tcbench/terminal/approximate_value_iteration.hpp"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <algorithm>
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

// P_{i+1} = Q + A'P_iA - A'P_iB(R + B'P_iB)^{-1}B'P_iA.
Matrix riccati_step(const Matrix& P, const Matrix& A, const Matrix& B, const Matrix& Q, const Matrix& R) {
  const Matrix S = R + B.transpose() * P * B;
  return Q + A.transpose() * P * A - A.transpose() * P * B * S.ldlt().solve(B.transpose() * P * A);
}

TEST(Avi, LinearOrbitalReproducesEveryRiccatiIterate) {
  const Problem p = make_problem("linear-orbital");
  auto [A, B] = linearize_at_origin(*p.system);
  ApproximateValueIteration::Options o;
  o.max_iterations = 40;
  o.tolerance = 1e-300;  // never met: run all 40 iterations
  o.eval_samples = 20;   // the evaluation set only feeds the diagnostics here
  o.sphere_samples = 2;
  const AviRun r = run_value_iteration(p, ApproximateValueIteration(o).options());
  ASSERT_EQ(r.weights.size(), 41u);
  EXPECT_EQ(r.design_rank, 30);
  EXPECT_FALSE(r.tolerance_reached);
  EXPECT_EQ(r.inner_failures, 0);
  Matrix P = Matrix::Zero(4, 4);
  double worst = 0.0, worst_cubic = 0.0;
  for (int i = 1; i <= 40; ++i) {
    P = riccati_step(P, A, B, p.cost.Q(), p.cost.R());
    const auto [Pw, cubic] = quadratic_part(*r.basis, r.weights[static_cast<std::size_t>(i)]);
    worst = std::max(worst, max_rel(Pw, P));
    worst_cubic = std::max(worst_cubic, cubic / P.cwiseAbs().maxCoeff());
    EXPECT_LE(max_rel(Pw, P), 1e-9) << "iterate " << i;
  }
  EXPECT_LE(worst_cubic, 1e-9);
  std::printf(
      "[ info ] linear-orbital, 40 iterates: max rel. error of P_i %.3g, max |cubic weight|/max|P_i| %.3g\n",
      worst, worst_cubic);
  // c_e(i) is round-off (the basis represents every iterate exactly, theory §2.3).
  for (const double ce : r.c_e_history) EXPECT_LE(ce, 1e-9);
}

TEST(Avi, LinearOrbitalTendsToTheDareSolution) {
  const Problem p = make_problem("linear-orbital");
  const LqrSolution lqr = lqr_at_origin(p);
  ApproximateValueIteration::Options o;
  o.tolerance = 1e-7;
  o.eval_samples = 20;
  o.sphere_samples = 2;
  o.train_samples = 40;
  o.degrees = {2};
  const AviRun r = run_value_iteration(p, ApproximateValueIteration(o).options());
  ASSERT_TRUE(r.tolerance_reached);
  const auto [P_star, cubic_unused] = quadratic_part(*r.basis, r.w_star_next());
  (void)cubic_unused;
  std::printf("[ info ] linear-orbital: i* = %d for c_delta <= 1e-7, rel. distance to the DARE P %.3g\n",
              r.i_star, max_rel(P_star, lqr.P));
  EXPECT_LE(max_rel(P_star, lqr.P), 1e-5);
  // The distance to P decreases monotonically along the iteration (P_i increases to P from below).
  double prev = 1e300;
  for (std::size_t i = 1; i < r.weights.size(); i += 10) {
    const double d = max_rel(quadratic_part(*r.basis, r.weights[i]).first, lqr.P);
    EXPECT_LT(d, prev);
    prev = d;
  }
}

// The defaults of the strategy with the seed's omega = 0.12 in optimised builds (the configuration of
// theory §2.2 and suites/paper.toml); in debug builds a reduced one, with a looser tolerance.
ApproximateValueIteration::Options orbital_options() {
  ApproximateValueIteration::Options o;
  o.omega = 0.12;
  if (!kOptimised) o.tolerance = 0.5;
  return test::orbital_test_options(o);
}

TEST(Avi, OrbitalCertificate) {
  const Problem p = make_problem("orbital");
  const ApproximateValueIteration::Options o = orbital_options();
  const ApproximateValueIteration avi(o);
  const AviRun r = run_value_iteration(p, avi.options());
  const TrainedTerminal t = certify_value_iteration(p, avi.options(), r);
  print_certificate(t);
  const Certificate& cert = t.certificate;
  std::printf("[ info ] c_e(i) at i = 0, 10, 20, ..., i*:");
  for (std::size_t i = 0; i < r.c_e_history.size(); i += 10) std::printf(" %.4f", r.c_e_history[i]);
  std::printf(" | c_delta(i):");
  for (std::size_t i = 0; i < r.c_delta_history.size(); i += 10) std::printf(" %.4f", r.c_delta_history[i]);
  std::printf("\n");
  for (const double tol : {0.5, 0.1, 0.01}) {
    for (std::size_t i = 0; i < r.c_delta_history.size(); ++i) {
      if (r.c_delta_history[i] <= tol) {
        std::printf(
            "[ info ] c_delta(i) <= %g first at i = %zu (theory §2.2: 25 / 43 / 67 for 0.5 / 0.1 / 0.01)\n",
            tol, i);
        break;
      }
    }
  }

  // The terminal cost is V^{i*} (theory §2.1 step 3).
  EXPECT_EQ(dynamic_cast<const BasisTerminalCost&>(*t.cost).weights(), r.w_star());
  // Stopping rule and the constants of theory §2.1 step 4.
  ASSERT_TRUE(r.tolerance_reached);
  EXPECT_LE(r.c_delta, o.tolerance);
  for (int i = 0; i < r.i_star; ++i) EXPECT_GT(r.c_delta_history[static_cast<std::size_t>(i)], o.tolerance);
  EXPECT_EQ(constant(cert, "iterations"), r.i_star);
  EXPECT_EQ(constant(cert, "c_e"), *std::max_element(r.c_e_history.begin(), r.c_e_history.end()));
  EXPECT_EQ(constant(cert, "c_delta"), r.c_delta_history.back());
  const double c = constant(cert, "c_e") + constant(cert, "c_delta");
  EXPECT_LT(c, 1.0);
  EXPECT_EQ(r.inner_failures, 0);
  // Lemma 2 self-checks (theory §2.1 end) and the inner solves.
  for (const char* name : {"lemma2_decrease", "lemma2_lower_bound", "greedy_converged",
                           "avi_inner_solves_converged", "avi_tolerance_reached", "avi_design_full_rank"}) {
    EXPECT_TRUE(check(cert, name).passed) << name;
  }
  // gamma bounds V/l (the N' = 0 term), epsilon = min(eps_Omega, eps_D) with eps_Omega = q omega^2
  // (theory §5.3), vbar = max_X l(x,0) = 4 q x_max^2, horizons from the seed formula.
  test::expect_seed_horizons(cert, c);
  EXPECT_GE(constant(cert, "v_over_l_min"), 1.0 - c);
  EXPECT_DOUBLE_EQ(constant(cert, "epsilon_omega"), 50.0 * *o.omega * *o.omega);
  EXPECT_EQ(cert.bound, kSeedTheorem5ReadingB);
  EXPECT_EQ(cert.bound_set, "Omega = [-0.12, 0.12]^4");
  EXPECT_EQ(cert.auto_options_text(), "vbar = 50");
  EXPECT_DOUBLE_EQ(constant(cert, "vbar"), 4 * 50.0 * 0.25);
  EXPECT_EQ(constant(cert, "horizon_b"),
            horizon::seed_horizon(constant(cert, "gamma"), constant(cert, "epsilon"), constant(cert, "vbar"),
                                  c, horizon::Reading::kB));
  ASSERT_TRUE(cert.horizon.has_value());
  EXPECT_EQ(*cert.horizon, constant(cert, "horizon_b"));
}

TEST(Avi, SameResultAtOneAndTwoThreads) {
  const auto o = test::quick_test_options(ApproximateValueIteration::Options());
  test::expect_same_at_one_and_two_threads(ApproximateValueIteration(o), make_problem("orbital"));
}

TEST(Avi, OptionsParseValidateAndNameTheField) {
  const auto o = test::expect_learned_defaults<ApproximateValueIteration>();
  EXPECT_FALSE(o.omega.has_value());  // auto (docs/theory.md §8.2)
  EXPECT_EQ(o.seed, ApproximateValueIteration::Options().seed);
  EXPECT_EQ(o.greedy.step_tol, 1e-12);
  const auto o2 = test::parsed<ApproximateValueIteration>(
      {{"degrees", "2,3,4"}, {"vbar", "38"}, {"scale_features", "0"}});
  EXPECT_EQ(o2.degrees, (std::vector<int>{2, 3, 4}));
  EXPECT_EQ(o2.vbar.value_or(-1), 38.0);
  EXPECT_FALSE(o2.scale_features);
  test::expect_rejected_naming_the_key<ApproximateValueIteration>(
      "train_samples=0 degrees=3,2 degrees=2,x tolerance=-1 vbar=-3 omega=abc no_such_option=1");
  // Fewer training samples than basis functions is a configuration error.
  ApproximateValueIteration::Options few;
  few.train_samples = 29;
  EXPECT_THROW(
      (void)run_value_iteration(make_problem("linear-orbital"), ApproximateValueIteration(few).options()),
      Error);
  for (const auto& info : ApproximateValueIteration::option_infos())
    EXPECT_FALSE(info.meaning.empty()) << info.name;
}

}  // namespace
}  // namespace tcbench
