// The check that a certificate's gamma bounds V_N' / l(x, 0) on B_eps for every horizon (docs/theory.md
// §8.3), against the closed form of an unconstrained linear-quadratic problem: with V_f = a x'Px the
// N'-step value is x'P_N' x, P_N' the Riccati iterates from P_0 = a P.
#include "tcbench/terminal/value_bound_check.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "strategy_test_support.hpp"
#include "tcbench/lqr.hpp"
#include "tcbench/systems/catalog.hpp"
#include "tcbench/terminal/local_lqr_analysis.hpp"
#include "tcbench/terminal/terminal_cost.hpp"

namespace tcbench {
namespace {

using ::testing::HasSubstr;

// max over the check's points of B_eps and N' in {0} + kValueCheckHorizons of x'P_N' x / x'Qx.
double closed_form_ratio(const Problem& p, const Matrix& P0, double eps) {
  auto [A, B] = linearize_at_origin(*p.system);
  const Matrix& Q = p.cost.Q();
  const Matrix points =
      std::sqrt(eps) * lqr_local::unit_ellipsoid_probes(p.cost, Matrix::Zero(p.nu(), p.nx()),
                                                        kValueCheckPoints, kValueCheckSeed, false);
  Matrix P = P0;
  double best = 0.0;
  int k = 0;
  const auto fold = [&] {
    for (Eigen::Index j = 0; j < points.cols(); ++j)
      best = std::max(best, points.col(j).dot(P * points.col(j)) / points.col(j).dot(Q * points.col(j)));
  };
  fold();
  for (const int horizon : kValueCheckHorizons) {
    for (; k < horizon; ++k) P = lqr_local::riccati_step(P, A, B, Q, p.cost.R());
    fold();
  }
  return best;
}

Certificate claimed(double gamma, double eps) {
  Certificate c;
  c.horizon = 10;
  c.set("gamma", gamma);
  c.set("epsilon", eps);
  return c;
}

TEST(ValueBoundCheck, AGammaTakenAtHorizonZeroFailsWhenTheValuesGrow) {
  // Wide boxes: the OCP is an unconstrained LQ problem.
  const Problem p = make_problem("double-integrator");
  const LqrSolution lqr = lqr_at_origin(p);
  const double eps = 1.0;
  // V_f = x'Px / 2 under-estimates the cost to go; its V_f / l alone gives gamma = lambda_max(P; Q) / 2,
  // while V_N' tends to x'Px.
  const QuadraticTerminalCost half(0.5 * lqr.P);
  Certificate c = claimed(0.5 * lqr_local::max_generalized_eigenvalue(lqr.P, p.cost.Q()), eps);
  add_value_bound_check(p, half, c);
  const SelfCheck& check = test::audit(c, "gamma_bounds_value_functions");
  EXPECT_FALSE(check.passed);
  EXPECT_LT(check.worst_margin, 0.0);
  EXPECT_THAT(check.detail, HasSubstr("gamma does not bound the value functions"));
  const double exact = closed_form_ratio(p, 0.5 * lqr.P, eps);
  EXPECT_NEAR(test::constant(c, "value_ratio_max"), exact, 1e-6 * exact);
  EXPECT_EQ(test::constant(c, "value_ratio_horizon"), 32.0);  // the values grow with N'
  EXPECT_NEAR(check.worst_margin, (*c.get("gamma") - exact) / *c.get("gamma"), 1e-6);
  // An audit of the horizon, not a check of the cost: the horizon is not backed, the checks still pass.
  EXPECT_EQ(c.horizon_audit(), "failed");
  EXPECT_TRUE(c.checks_passed());
}

TEST(ValueBoundCheck, TheLqrGammaBoundsEveryHorizonOnALinearModel) {
  const Problem p = make_problem("double-integrator");
  const LqrSolution lqr = lqr_at_origin(p);
  const QuadraticTerminalCost vf(lqr.P);
  // V_N' = x'Px for every N' (the DARE), so lambda_max(P; Q) bounds them all.
  Certificate c = claimed(lqr_local::max_generalized_eigenvalue(lqr.P, p.cost.Q()), 2.0);
  add_value_bound_check(p, vf, c);
  const SelfCheck& check = test::audit(c, "gamma_bounds_value_functions");
  EXPECT_TRUE(check.passed) << check.detail;
  EXPECT_GE(check.worst_margin, 0.0);
  const double exact = closed_form_ratio(p, lqr.P, 2.0);
  EXPECT_NEAR(test::constant(c, "value_ratio_max"), exact, 1e-6 * exact);
  EXPECT_EQ(c.horizon_audit(), "passed");
  // The same gamma one percent too small fails.
  Certificate low = claimed(0.99 * exact, 2.0);
  add_value_bound_check(p, vf, low);
  EXPECT_FALSE(test::audit(low, "gamma_bounds_value_functions").passed);
}

TEST(ValueBoundCheck, CertificatesWithoutASingleGammaAreNotChecked) {
  const Problem p = make_problem("double-integrator");
  const ZeroTerminalCost zero;
  Certificate none;
  none.horizon = 3;
  add_value_bound_check(p, zero, none);
  EXPECT_TRUE(test::audit(none, "gamma_bounds_value_functions").passed);
  EXPECT_THAT(test::audit(none, "gamma_bounds_value_functions").detail, HasSubstr("not checked"));
  EXPECT_FALSE(none.get("value_ratio_max").has_value());
  EXPECT_EQ(none.horizon_audit(), "not checked");
  Certificate no_horizon = claimed(1.0, 1.0);
  no_horizon.horizon.reset();
  add_value_bound_check(p, zero, no_horizon);
  EXPECT_THAT(test::audit(no_horizon, "gamma_bounds_value_functions").detail,
              HasSubstr("no theoretical horizon"));
  EXPECT_EQ(no_horizon.horizon_audit(), "");  // nothing to back
}

TEST(ValueBoundCheck, EveryTabledStrategyGetsIt) {
  const Problem p = make_problem("double-integrator");
  const Certificate lqr =
      make_strategy("lqr", {{"samples", "100"}, {"check_samples", "100"}})->train(p).certificate;
  EXPECT_TRUE(test::audit(lqr, "gamma_bounds_value_functions").passed)
      << test::audit(lqr, "gamma_bounds_value_functions").detail;
  EXPECT_TRUE(lqr.get("value_ratio_max").has_value());
  EXPECT_EQ(lqr.horizon_audit(), "passed");
  EXPECT_TRUE(std::none_of(lqr.checks.begin(), lqr.checks.end(),
                           [](const SelfCheck& s) { return s.name == "gamma_bounds_value_functions"; }));
  const Certificate none = make_strategy("none")->train(p).certificate;
  EXPECT_THAT(test::audit(none, "gamma_bounds_value_functions").detail, HasSubstr("not checked"));
}

}  // namespace
}  // namespace tcbench
