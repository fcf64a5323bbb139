// Defaults derived from the problem (docs/theory.md §8.2): omega = auto against the closed form of the
// largest ball B_eps from which the LQR loop of a linear model stays in X x U, on the orbital problem
// against what the rule says (Kx admissible on B_eps, B_eps inside Omega, nothing larger), and tail =
// auto against C rho^M <= 1 computed from the certificate's own C and rho.
#include "tcbench/terminal/auto_defaults.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <cmath>
#include <limits>

#include "strategy_test_support.hpp"
#include "tcbench/error.hpp"
#include "tcbench/lqr.hpp"
#include "tcbench/systems/catalog.hpp"
#include "tcbench/systems/linear.hpp"
#include "tcbench/terminal/local_lqr_analysis.hpp"
#include "tcbench/terminal/lqr_finite_tail_strategy.hpp"
#include "tcbench/terminal/lqr_strategy.hpp"

namespace tcbench {
namespace {

using test::constant;
using ::testing::HasSubstr;

// The largest eps with A_K^k x in X and K A_K^k x in U for every x in B_eps and k >= 0, in closed form:
// max over {x'Qx <= eps} of a'x is sqrt(eps a'Q^-1 a), so each row a of A_K^k (for X) and of K A_K^k
// (for U) allows eps <= h^2 / (a'Q^-1 a), h the row's smaller half-width.
double admissible_ball_closed_form(const Matrix& A, const Matrix& B, const Matrix& K, const Matrix& Q,
                                   const Box& X, const Box& U) {
  const Matrix Qinv = Q.llt().solve(Matrix::Identity(Q.rows(), Q.cols()));
  const Matrix A_K = A + B * K;
  Matrix power = Matrix::Identity(A.rows(), A.cols());
  double eps = std::numeric_limits<double>::infinity();
  const auto limit = [&](const Matrix& rows, const Box& box) {
    for (int r = 0; r < rows.rows(); ++r) {
      const double h = std::min(box.upper(r), -box.lower(r));
      eps = std::min(eps, h * h / rows.row(r).dot(Qinv * rows.row(r).transpose()));
    }
  };
  for (int k = 0; k < 2000 && power.norm() > 1e-12; ++k) {
    limit(power, X);
    limit(K * power, U);
    power = A_K * power;
  }
  return eps;
}

// A non-normal loop steered through x2 only: x1 = 0.9 x1 + 0.5 x2 grows from x2 for a few steps
// before it decays, so the ball that fits X and U at the first step (eps = 0.943) leaves X later and
// a later step decides eps (0.380, by admissible_ball_closed_form): the rule follows trajectories, not
// only their first step (theory §8.2). X is wide enough that Omega is not clipped to it.
Problem transient_problem() {
  Matrix A(2, 2), B(2, 1), Q(2, 2), R(1, 1);
  A << 0.9, 0.5, 0.0, 0.9;
  B << 0.0, 0.1;
  Q << 1.0, 0.0, 0.0, 1.0;
  R << 10.0;
  return Problem{
      make_linear_system("transient", A, B, Box::uniform(2, -1.0, 1.0), Box::uniform(1, -5.0, 5.0)),
      StageCost(Q, R)};
}

TEST(AutoOmega, LinearModelMatchesTheClosedFormOfTheAdmissibleBall) {
  for (const Problem& p : {transient_problem(), make_problem("double-integrator", {{"bound", 3.0}})}) {
    const LqrSolution lqr = lqr_at_origin(p);
    auto [A, B] = linearize_at_origin(*p.system);
    const Matrix& Q = p.cost.Q();
    const double exact =
        admissible_ball_closed_form(A, B, lqr.K, Q, p.system->state_box(), p.system->input_box());
    const AutoOmega a = auto_omega(p);
    // The bisection stops at a relative bracket of 1e-3 below the sampled value, and 1000 probes in two
    // dimensions miss the worst direction of a later step by far less than that.
    EXPECT_LE(a.epsilon, exact * (1.0 + 1e-4)) << p.system->name();
    EXPECT_GE(a.epsilon, exact * (1.0 - 1e-3)) << p.system->name();
    // Omega is the smallest box around B_eps: the ball's extent in its widest coordinate.
    const Matrix Qinv = Q.llt().solve(Matrix::Identity(2, 2));
    EXPECT_DOUBLE_EQ(a.omega, std::sqrt(a.epsilon * Qinv.diagonal().maxCoeff())) << p.system->name();
    EXPECT_FALSE(a.clipped_to_x);
    EXPECT_GE(lqr_local::epsilon_in_box(Q, Box::uniform(2, -a.omega, a.omega)), a.epsilon * (1.0 - 1e-12));
  }
  // The transient is decided by a later step, so its ball is smaller than the one-step one.
  const Problem p = transient_problem();
  const LqrSolution lqr = lqr_at_origin(p);
  EXPECT_LT(auto_omega(p).epsilon, 0.9 * lqr_local::epsilon_one_step(p.cost.Q(), lqr.K, p.system->state_box(),
                                                                     p.system->input_box()));
}

TEST(AutoOmega, OrbitalIsTheBoxAroundTheBallWhereKxStaysAdmissible) {
  const Problem p = make_problem("orbital");
  const LqrSolution lqr = lqr_at_origin(p);
  const double eps_one =
      lqr_local::epsilon_one_step(p.cost.Q(), lqr.K, p.system->state_box(), p.system->input_box());
  const AutoOmega a = auto_omega(p);
  // Theory §4.2: every sampled trajectory from B_eps_one is admissible, so eps is the one-step value
  // (taken 1e-12 inside it), and Omega = [-w, w]^4 with w = sqrt(eps / 50).
  EXPECT_NEAR(a.epsilon, eps_one, 1e-11 * eps_one);
  EXPECT_NEAR(a.epsilon, 1.4681, 5e-4);
  EXPECT_NEAR(a.omega, std::sqrt(a.epsilon / 50.0), 1e-15);
  EXPECT_NEAR(a.omega, 0.171356, 1e-6);
  // What the rule says, checked on points it did not use: K-trajectories from the boundary of B_eps stay
  // in X x U and decay; at 1.01 eps the maximiser of the first input row leaves U.
  const Matrix unit = lqr_local::unit_ellipsoid_probes(p.cost, lqr.K, 400, 99, /*extremal=*/false);
  const lqr_local::RolloutSettings rollout{10000, 1e-12, false};
  const auto inside = lqr_local::simulate_lqr(p, lqr.K, std::sqrt(a.epsilon) * unit, rollout);
  EXPECT_TRUE(inside.all_admissible()) << inside.max_violation;
  const Matrix extremal = lqr_local::unit_ellipsoid_probes(p.cost, lqr.K, 0, 1, /*extremal=*/true);
  const auto outside = lqr_local::simulate_lqr(p, lqr.K, std::sqrt(1.01 * a.epsilon) * extremal, rollout);
  EXPECT_GT(outside.inadmissible, 0);
  // B_eps lies in Omega and touches it: Omega does not cap the eps of a certificate.
  EXPECT_NEAR(lqr_local::epsilon_in_box(p.cost.Q(), Box::uniform(4, -a.omega, a.omega)), a.epsilon,
              1e-12 * a.epsilon);
}

TEST(AutoOmega, LqrCertificateRecordsTheValueAndThatItWasAuto) {
  const Problem p = make_problem("orbital");
  LqrStrategy::Options o;
  o.samples = 200;
  o.check_samples = 200;
  const Certificate c = LqrStrategy(o).train(p).certificate;
  const double w = auto_omega(p).omega;
  EXPECT_EQ(constant(c, "omega"), w);
  ASSERT_EQ(c.auto_options.size(), 2U);
  EXPECT_EQ(c.auto_options[0].name, "omega");
  EXPECT_EQ(c.auto_options[0].value, w);
  EXPECT_EQ(c.auto_options[1].name, "vbar");
  EXPECT_THAT(c.auto_options_text(), HasSubstr(fmt::format("omega = {}; vbar = 50", w)));
  EXPECT_EQ(c.bound, kSeedTheorem5ReadingB);
  EXPECT_EQ(c.bound_set, "Omega = [-0.171356, 0.171356]^4");
  // eps = min(eps_Omega, eps_one_step) = eps_one_step: the box no longer decides it.
  EXPECT_NEAR(constant(c, "epsilon"), constant(c, "epsilon_one_step"), 1e-11 * constant(c, "epsilon"));
  // An explicit omega is the option's, and nothing is recorded as auto but vbar.
  o.omega = 0.12;
  const Certificate given = LqrStrategy(o).train(p).certificate;
  EXPECT_EQ(constant(given, "omega"), 0.12);
  EXPECT_EQ(given.auto_options_text(), "vbar = 50");
  EXPECT_EQ(given.bound_set, "Omega = [-0.12, 0.12]^4");
}

TEST(AutoOmega, WhereTheRuleHasNoAnswerTheErrorNamesTheOption) {
  Matrix A(1, 1), B(1, 1), Q(1, 1), R(1, 1);
  A << 0.5;
  B << 1.0;
  Q << 1.0;
  R << 1.0;
  const double inf = std::numeric_limits<double>::infinity();
  const Problem unbounded{
      make_linear_system("open", A, B, Box::uniform(1, -inf, inf), Box::uniform(1, -inf, inf)),
      StageCost(Q, R)};
  try {
    (void)LqrStrategy().train(unbounded);
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("strategy 'lqr': omega = auto needs bounded boxes X and U"));
    EXPECT_THAT(e.what(), HasSubstr("set omega"));
  }
  LqrStrategy::Options o;
  o.omega = 1.0;
  EXPECT_NO_THROW((void)LqrStrategy(o).train(unbounded));
}

TEST(AutoTail, IsTheSmallestTailWithCRhoMAtMostOne) {
  for (const char* system : {"orbital", "linear-orbital", "double-integrator"}) {
    const Problem p = make_problem(system);
    LqrFiniteTailStrategy::Options o;
    o.samples = 200;
    o.check_samples = 200;
    const TrainedTerminal t = LqrFiniteTailStrategy(o).train(p);
    const Certificate& c = t.certificate;
    const double C = constant(c, "C"), rho = constant(c, "rho");
    const int M = static_cast<int>(constant(c, "tail"));
    // Independently of min_tail: C rho^M <= 1 < C rho^(M - 1) (or M = 1 when C rho <= 1).
    EXPECT_LE(C * std::pow(rho, M), 1.0) << system;
    if (M > 1) {
      EXPECT_GT(C * std::pow(rho, M - 1), 1.0) << system;
    }
    EXPECT_EQ(constant(c, "C_rho_M"), C * std::pow(rho, M));
    ASSERT_EQ(c.auto_options.size(), 2U);
    EXPECT_EQ(c.auto_options[0].name, "tail");
    EXPECT_EQ(c.auto_options[0].value, M);
    EXPECT_EQ(c.bound, kKohlerAllgowerTail);
    EXPECT_EQ(c.bound_set, ball_set_text(constant(c, "epsilon")));
    // The trained cost has that tail.
    EXPECT_THAT(t.cost->describe(), HasSubstr(fmt::format("k<{}", M)));
  }
  // Orbital: the seed's 14 (theory §4.4), now from the measured C = 3.738, rho = 0.907.
  LqrFiniteTailStrategy::Options o;
  o.samples = 200;
  o.check_samples = 200;
  EXPECT_EQ(constant(LqrFiniteTailStrategy(o).train(make_problem("orbital")).certificate, "tail"), 14.0);
}

TEST(AutoOptions, ListSaysAutoAndTheRule) {
  for (const auto& s : strategy_catalog()) {
    for (const auto& opt : s.options) {
      if (opt.name != "omega" && opt.name != "tail") continue;
      if (s.name != "none" && s.name != "lqr" && s.name != "lqr-tail" && s.name != "adp-pi" &&
          s.name != "avi")
        continue;
      EXPECT_EQ(opt.default_value, "auto") << s.name << " " << opt.name;
      EXPECT_THAT(opt.meaning, ::testing::StartsWith("auto: ")) << s.name << " " << opt.name;
      EXPECT_THAT(opt.meaning, HasSubstr("docs/theory.md §8.2")) << s.name << " " << opt.name;
    }
  }
  test::expect_rejected_naming_the_key<LqrStrategy>("omega=big");
  try {
    (void)make_strategy("lqr", {{"omega", "big"}});
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "strategy 'lqr': option 'omega' must be 'auto' or a finite number, got 'big'");
  }
  try {
    (void)make_strategy("lqr-tail", {{"tail", "0"}});
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "strategy 'lqr-tail': option 'tail' must be >= 1, got 0");
  }
}

}  // namespace
}  // namespace tcbench
