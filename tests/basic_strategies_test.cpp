// Strategies "none" and "lqr": their certificates (theory §6 and §5 with c = c_lqr) and options.
#include "tcbench/terminal/lqr_strategy.hpp"
#include "tcbench/terminal/none_strategy.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <iostream>

#include "strategy_test_support.hpp"
#include "tcbench/error.hpp"
#include "tcbench/horizon.hpp"
#include "tcbench/lqr.hpp"
#include "tcbench/ocp/ipopt_solver.hpp"
#include "tcbench/systems/catalog.hpp"
#include "tcbench/terminal/local_lqr_analysis.hpp"
#include "tcbench/terminal/lqr_finite_tail_strategy.hpp"
#include "tcbench/terminal/option_reader.hpp"

namespace tcbench {
namespace {

using test::constant;
using test::find_check;

// An independent Riccati recursion (textbook form with the gain).
std::vector<Matrix> riccati_iterates(const Matrix& A, const Matrix& B, const Matrix& Q, const Matrix& R,
                                     int count) {
  std::vector<Matrix> out;
  Matrix P = Matrix::Zero(A.rows(), A.cols());
  for (int k = 1; k <= count; ++k) {
    const Matrix K = -(R + B.transpose() * P * B).inverse() * B.transpose() * P * A;
    const Matrix AK = A + B * K;
    P = Q + K.transpose() * R * K + AK.transpose() * P * AK;  // Joseph-like form of the same recursion
    out.push_back(P);
  }
  return out;
}

double lambda_max(const Matrix& M) {
  return Eigen::SelfAdjointEigenSolver<Matrix>(M).eigenvalues().maxCoeff();
}

// ---------------------------------------------------------------------------------------------
// riccati_gammas

TEST(RiccatiGammas, MatchTheoryNoteForTheOrbitalLinearisation) {
  // Theory §6: gamma_1 = 1, gamma_2 = 2.15, gamma_3 = 3.38, sup_k gamma_k = 29.09 (= lambda_max(P) / 50).
  const Problem p = make_problem("orbital");
  auto [A, B] = linearize_at_origin(*p.system);
  const auto g = riccati_gammas(A, B, p.cost.Q(), p.cost.R(), 400);
  ASSERT_EQ(g.size(), 400U);
  EXPECT_NEAR(g[0], 1.0, 1e-12);
  EXPECT_NEAR(g[1], 2.15, 5e-3);
  EXPECT_NEAR(g[2], 3.38, 5e-3);
  EXPECT_NEAR(g.back(), 29.09, 5e-3);
  for (std::size_t k = 1; k < g.size(); ++k) EXPECT_GE(g[k], g[k - 1] - 1e-9) << k;  // P_k increases
}

TEST(RiccatiGammas, AgreeWithIndependentRecursionForAGeneralQ) {
  // A non-diagonal Q exercises lambda_max(Q^-1/2 P_k Q^-1/2) rather than lambda_max(P_k) / q.
  Matrix A(2, 2), B(2, 1), Q(2, 2), R(1, 1);
  A << 1.1, 0.3, -0.2, 0.9;
  B << 0.1, 1.0;
  Q << 2.0, 0.5, 0.5, 1.0;
  R << 0.3;
  const auto g = riccati_gammas(A, B, Q, R, 30);
  const auto P = riccati_iterates(A, B, Q, R, 30);
  const Eigen::LLT<Matrix> llt(Q);
  const Matrix Linv = Matrix(llt.matrixL()).inverse();
  for (int k = 0; k < 30; ++k) {
    const double ref = std::max(1.0, lambda_max(Linv * P[k] * Linv.transpose()));
    EXPECT_NEAR(g[k], ref, 1e-10 * ref) << k;
  }
  EXPECT_THROW(riccati_gammas(A, B, Matrix::Zero(2, 2), R, 3), Error);
  EXPECT_THROW(riccati_gammas(A, B, Q, R, 0), Error);
}

TEST(RiccatiGammas, EqualSupOfOcpValuesOnAnUnconstrainedLinearModel) {
  // V_k(x) = x'P_k x for the double integrator (boxes of half-width 100 are inactive near 0); the OCP with
  // V_f = 0 at the top eigenvector of Q^-1/2 P_k Q^-1/2 attains gamma_k l(x, 0).
  const Problem p = make_problem("double-integrator");
  auto [A, B] = linearize_at_origin(*p.system);
  const auto g = riccati_gammas(A, B, p.cost.Q(), p.cost.R(), 6);
  const auto P = riccati_iterates(A, B, p.cost.Q(), p.cost.R(), 6);
  IpoptOcpSolver solver;
  const ZeroTerminalCost zero;
  for (int k = 1; k <= 6; ++k) {
    const Eigen::SelfAdjointEigenSolver<Matrix> es(P[static_cast<std::size_t>(k - 1)]);  // Q = I
    const Vector x = 0.5 * es.eigenvectors().col(1);
    const OcpSolution sol = solver.solve(p, zero, x, k);
    ASSERT_TRUE(is_usable(sol.status)) << k;
    EXPECT_NEAR(sol.objective / p.cost.state_part(x), g[static_cast<std::size_t>(k - 1)], 1e-6) << k;
  }
}

// ---------------------------------------------------------------------------------------------
// none

TEST(NoneStrategy, OrbitalCertificateReproducesTheoryNoteHorizons) {
  const Problem p = make_problem("orbital");
  const TrainedTerminal t = NoneStrategy().train(p);
  const Certificate& c = t.certificate;
  EXPECT_EQ(t.strategy, "none");
  EXPECT_EQ(t.cost->value(Vector::Constant(4, 0.1)), 0.0);
  // Theory §6: Riccati gamma_k give N* = 38; the constant gamma = 29.09 gives N* = 98.
  ASSERT_TRUE(c.horizon.has_value()) << c.horizon_source;
  EXPECT_EQ(*c.horizon, 38);
  EXPECT_EQ(constant(c, "horizon_riccati"), 38.0);
  EXPECT_EQ(constant(c, "horizon_gamma_sup"), 98.0);
  EXPECT_NEAR(constant(c, "gamma_sup"), 29.09, 5e-3);
  EXPECT_NEAR(constant(c, "gamma_2"), 2.15, 5e-3);
  EXPECT_GT(constant(c, "alpha_at_horizon"), 0.0);
  EXPECT_NE(c.horizon_source.find("Riccati"), std::string::npos);
  // Exponential controllability by the LQR law: wiring of the reported constants, and the value is close
  // to theory §6's 128 (which used the seed's rounded C = 3.66, rho = 0.91).
  const double C = constant(c, "C_linear"), rho = constant(c, "rho_linear");
  EXPECT_NEAR(C, 3.738, 1e-3);  // theory §4.2: the sup is attained at k = 0
  std::vector<double> gk;
  for (int k = 1; k <= 1000; ++k) gk.push_back(std::max(1.0, C * (1 - std::pow(rho, k)) / (1 - rho)));
  EXPECT_EQ(constant(c, "horizon_lqr_decay"), horizon::grune_min_horizon(gk));
  EXPECT_NEAR(constant(c, "horizon_lqr_decay"), 128.0, 10.0);
  const SelfCheck* conv = find_check(c, "riccati_converges_to_dare");
  ASSERT_NE(conv, nullptr);
  EXPECT_TRUE(conv->passed) << conv->detail;
  EXPECT_EQ(find_check(c, "ocp_solves_usable"), nullptr);  // sampled recipe off by default
}

TEST(NoneStrategy, SampledRecipeOnALinearModelIsCoveredByTheRiccatiGammas) {
  const Problem p = make_problem("double-integrator");
  NoneStrategy::Options o;
  o.ocp_samples = 3;
  o.ocp_horizon = 8;
  o.omega = 1.0;
  const Certificate c = NoneStrategy(o).train(p).certificate;
  // 3 uniform points plus +-(top eigenvector) for P_2, P_3, P_5, P_8 (k = ocp_horizon) and the DARE P.
  EXPECT_EQ(constant(c, "ocp_points"), 3.0 + 2 * 5);
  EXPECT_EQ(constant(c, "ocp_solves"), constant(c, "ocp_points") * 8);
  EXPECT_EQ(constant(c, "ocp_failures"), 0.0);
  const SelfCheck* usable = find_check(c, "ocp_solves_usable");
  const SelfCheck* covered = find_check(c, "riccati_gammas_cover_samples");
  ASSERT_NE(usable, nullptr);
  ASSERT_NE(covered, nullptr);
  EXPECT_TRUE(usable->passed);
  EXPECT_TRUE(covered->passed) << covered->detail << " margin " << covered->worst_margin;
  // The extremal point of P_8 attains gamma_8 (V_k = x'P_k x on this unconstrained linear model).
  auto [A, B] = linearize_at_origin(*p.system);
  const double gamma_8 = riccati_gammas(A, B, p.cost.Q(), p.cost.R(), 8).back();
  EXPECT_NEAR(constant(c, "gamma_sampled_sup"), gamma_8, 1e-6 * gamma_8);
  EXPECT_GE(covered->worst_margin, -1e-6);
  EXPECT_LE(covered->worst_margin, 1e-6);  // attained at k = 2, 3, 5, 8
}

TEST(NoneStrategy, OptionsAreReadAndValidated) {
  const auto d = test::parsed<NoneStrategy>({});
  EXPECT_EQ(d.riccati_steps, NoneStrategy::Options{}.riccati_steps);
  EXPECT_EQ(d.ocp_samples, 0);
  const auto o = test::parsed<NoneStrategy>({{"ocp_samples", "5"}, {"omega", "0.2"}});
  EXPECT_EQ(o.ocp_samples, 5);
  EXPECT_EQ(o.omega, 0.2);
  test::expect_rejected_naming_the_key<NoneStrategy>(
      "riccati_steps=1 ocp_samples=-1 ocp_horizon=1 omega=0 seed=-2 tail=3");
  test::expect_construction_rejects<NoneStrategy>([](auto& bad) { bad.ocp_horizon = 0; });
}

// ---------------------------------------------------------------------------------------------
// lqr

TEST(LqrStrategy, LinearOrbitalHasZeroDefectAndClosedFormConstants) {
  const Problem p = make_problem("linear-orbital");
  LqrStrategy::Options seed_omega;
  seed_omega.omega = 0.12;  // the seed's Omega, whose closed forms theory §5.3 gives
  const TrainedTerminal t = LqrStrategy(seed_omega).train(p);
  const Certificate& c = t.certificate;
  EXPECT_EQ(t.strategy, "lqr");
  const LqrSolution lqr = lqr_at_origin(p);
  // DARE identity: the decrease defect vanishes on a linear model.
  EXPECT_LT(std::abs(constant(c, "c_lqr")), 1e-9);
  EXPECT_EQ(constant(c, "c_used"), std::max(0.0, constant(c, "c_lqr")));
  EXPECT_NEAR(constant(c, "gamma"), lambda_max(lqr.P) / 50.0, 1e-10);
  EXPECT_LE(constant(c, "gamma_sampled"), constant(c, "gamma") * (1 + 1e-12));
  // Theory §5.3: eps_Omega = 0.72 < one-step 1.468, so epsilon = 0.72.
  EXPECT_NEAR(constant(c, "epsilon_omega"), 0.72, 1e-12);
  EXPECT_NEAR(constant(c, "epsilon_one_step"), 1.468, 5e-4);
  EXPECT_EQ(constant(c, "epsilon"), constant(c, "epsilon_omega"));
  EXPECT_EQ(constant(c, "vbar"), 50.0);
  ASSERT_TRUE(c.horizon.has_value()) << c.horizon_source;
  const double gamma = constant(c, "gamma"), eps = constant(c, "epsilon");
  EXPECT_EQ(*c.horizon, horizon::seed_horizon(gamma, eps, 50.0, constant(c, "c_used"), horizon::Reading::kB));
  EXPECT_EQ(constant(c, "horizon_reading_A"),
            horizon::seed_horizon(gamma, eps, 50.0, constant(c, "c_used"), horizon::Reading::kA));
  EXPECT_EQ(constant(c, "n0"), horizon::n0(gamma, eps, 50.0));
  EXPECT_TRUE(c.checks_passed()) << c.checks.at(0).detail << " margin " << c.checks.at(0).worst_margin;
  const Vector x = Vector::Constant(4, 0.1);
  EXPECT_NEAR(t.cost->value(x), x.dot(lqr.P * x), 1e-12);
}

TEST(LqrStrategy, OrbitalDefectIsPositiveAndCoversTheVertices) {
  const Problem p = make_problem("orbital");
  LqrStrategy::Options o;
  o.samples = 300;
  o.check_samples = 300;
  o.omega = 0.12;
  const Certificate c = LqrStrategy(o).train(p).certificate;
  const LqrSolution lqr = lqr_at_origin(p);
  const double c_lqr = constant(c, "c_lqr");
  EXPECT_GT(c_lqr, 0.0);
  EXPECT_LT(c_lqr, 1.0);
  EXPECT_GE(c_lqr, constant(c, "c_lqr_sampled"));
  // Without the local refinement c_lqr is the plain sample maximum.
  o.refine = 0;
  const Certificate plain = LqrStrategy(o).train(p).certificate;
  EXPECT_EQ(constant(plain, "c_lqr"), constant(plain, "c_lqr_sampled"));
  EXPECT_EQ(constant(plain, "c_lqr_sampled"), constant(c, "c_lqr_sampled"));
  // The vertices of Omega are evaluation samples: c_lqr bounds their defect (computed here independently).
  for (int j = 0; j < 16; ++j) {
    Vector x(4);
    for (int i = 0; i < 4; ++i) x(i) = ((j >> i) & 1) != 0 ? 0.12 : -0.12;
    const Vector u = lqr.K * x;
    const Vector xn = p.system->f(x, u);
    const double ratio = (xn.dot(lqr.P * xn) - x.dot(lqr.P * x) + p.cost.value(x, u)) / p.cost.state_part(x);
    EXPECT_LE(ratio, c_lqr) << j;
  }
  ASSERT_TRUE(c.horizon.has_value()) << c.horizon_source;
  EXPECT_EQ(*c.horizon, horizon::seed_horizon(constant(c, "gamma"), constant(c, "epsilon"),
                                              constant(c, "vbar"), c_lqr, horizon::Reading::kB));
  const SelfCheck* check = find_check(c, "decrease_on_check_samples");
  ASSERT_NE(check, nullptr);
  EXPECT_TRUE(check->passed) << check->detail;
}

TEST(LqrStrategy, OptionsAreReadAndValidated) {
  const auto d = test::parsed<LqrStrategy>({});
  EXPECT_FALSE(d.omega.has_value());  // auto (docs/theory.md §8.2)
  EXPECT_EQ(test::parsed<LqrStrategy>({{"omega", "0.3"}}).omega, 0.3);
  EXPECT_FALSE(d.vbar.has_value());
  const auto o = test::parsed<LqrStrategy>({{"vbar", "38"}, {"samples", "10"}});
  EXPECT_EQ(o.vbar, 38.0);
  EXPECT_EQ(o.samples, 10);
  test::expect_rejected_naming_the_key<LqrStrategy>(
      "omega=-0.1 samples=-1 check_samples=0 refine=-1 vbar=nan vbar=-4");
  test::expect_construction_rejects<LqrStrategy>([](auto& bad) { bad.omega = 0.0; });
}

TEST(LqrStrategy, UserVbarEntersTheHorizon) {
  const Problem p = make_problem("linear-orbital");
  LqrStrategy::Options o;
  o.samples = 50;
  o.check_samples = 50;
  o.vbar = 500.0;
  const Certificate c = LqrStrategy(o).train(p).certificate;
  EXPECT_EQ(constant(c, "vbar"), 500.0);
  ASSERT_TRUE(c.horizon.has_value());
  EXPECT_EQ(*c.horizon, horizon::seed_horizon(constant(c, "gamma"), constant(c, "epsilon"), 500.0,
                                              constant(c, "c_used"), horizon::Reading::kB));
}

// ---------------------------------------------------------------------------------------------
// Report helper (not a test): prints the orbital certificates of none, lqr and lqr-tail with default
// options. Run with --gtest_also_run_disabled_tests --gtest_filter=*PrintOrbital* (Release build).
TEST(Report, DISABLED_PrintOrbitalCertificates) {
  const Problem p = make_problem("orbital");
  std::vector<TrainedTerminal> trained;
  trained.push_back(NoneStrategy().train(p));
  trained.push_back(LqrStrategy().train(p));
  trained.push_back(LqrFiniteTailStrategy().train(p));
  for (const auto& t : trained) {
    const Certificate& c = t.certificate;
    std::cout << "== " << t.strategy << "  horizon " << (c.horizon ? std::to_string(*c.horizon) : "-")
              << "  (" << c.horizon_source << ")\n   offline " << t.offline_time_s << " s wall, "
              << t.offline_cpu_s << " s cpu\n";
    for (const auto& k : c.constants)
      std::cout << "   " << k.name << " = " << k.value << "   [" << k.how << "]\n";
    for (const auto& s : c.checks) {
      std::cout << "   check " << s.name << ": " << (s.passed ? "passed" : "FAILED") << ", worst margin "
                << s.worst_margin << " (" << s.detail << ")\n";
    }
  }
}

}  // namespace
}  // namespace tcbench
