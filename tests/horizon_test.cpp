// Theoretical minimal horizons (lib/src/horizon.cpp): the published numbers of theory.md §4.4, §5.4 and
// §6 reproduced exactly, the closed forms against each other, integer boundaries and input validation.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "tcbench/error.hpp"
#include "tcbench/horizon.hpp"

namespace tcbench::horizon {
namespace {

// Orbital LQR constants quoted by the seed (theory §4.4).
constexpr double kC = 3.66, kRho = 0.91, kEpsKA = 0.5;

// gamma = (3 + sqrt 5) / 2 = phi^2 satisfies gamma / (gamma - 1) = phi and ln(gamma) / L_gamma = 2
// exactly; in floating point log(gamma) / log1p(1 / (gamma - 1)) = 2.0000000000000004.
const double kPhi = (1.0 + std::sqrt(5.0)) / 2.0;
const double kPhi2 = (3.0 + std::sqrt(5.0)) / 2.0;

// ---------------------------------------------------------------------------------------------
// Köhler-Allgöwer (theory §4.3, §4.4)

TEST(KaHorizon, PublishedTerms) {
  const HorizonTerms t = ka_terms(kC, kRho, kEpsKA, 50.5, 14);
  EXPECT_NEAR(t.gamma, 40.667, 5e-4);                        // "gamma = 40.667"
  EXPECT_NEAR(t.L_gamma, 0.024898, 5e-7);                    // "L_gamma = 0.024898"
  EXPECT_NEAR(std::log(t.gamma) / t.L_gamma, 148.83, 5e-3);  // "ln gamma / L_gamma = 148.83 => 149"
  EXPECT_EQ(t.n0, 61);                                       // "(N_0 = 61)"
  EXPECT_DOUBLE_EQ(t.gamma_lower, t.gamma);                  // vbar / eps = 101 > gamma
  EXPECT_DOUBLE_EQ(t.gamma_star, t.gamma_lower);
  EXPECT_EQ(t.horizon, 61 + 149);
  EXPECT_EQ(t.horizon_strict, t.horizon);  // no integer boundary here
}

TEST(KaHorizon, Gives210ForVbarInThePublishedIntervalAndTailAtLeast14) {
  // (50.33, 50.83] is the rounded form of (151/3, 305/6]; 305/6 itself is the exact upper endpoint
  // (N_0 = 61 exactly, a ceil at an integer).
  for (double vbar : {50.3334, 50.34, 50.4, 50.5, 50.6, 50.7, 50.8, 50.83, 50.8333, 305.0 / 6.0}) {
    for (int tail : {14, 15, 20, 50, 1000, 100000}) {
      EXPECT_EQ(ka_horizon(kC, kRho, kEpsKA, vbar, tail), 210) << "vbar = " << vbar << ", M = " << tail;
    }
  }
}

TEST(KaHorizon, DoesNotGive210JustOutsideThePublishedInterval) {
  // 151/3 is the exact (open) lower endpoint: N_0 = 60 exactly.
  for (double vbar : {50.33, 50.3333, 151.0 / 3.0, 50.3, 50.0}) {
    EXPECT_EQ(ka_horizon(kC, kRho, kEpsKA, vbar, 14), 209) << "vbar = " << vbar;
  }
  for (double vbar : {50.8334, 50.834, 50.84, 50.9, 51.3}) {
    EXPECT_EQ(ka_horizon(kC, kRho, kEpsKA, vbar, 14), 211) << "vbar = " << vbar;
  }
  // M = 13 is the longest tail for which C rho^M > 1 (theory §4.4: the tail term dominates below 14).
  EXPECT_NE(ka_horizon(kC, kRho, kEpsKA, 50.5, 13), 210);
}

TEST(KaHorizon, Vbar50GivesTheStrictlyAboveReading) {
  // Theory §4.4: vbar = 50 gives 210 only as "the smallest integer strictly above N_KA = 209".
  const HorizonTerms t = ka_terms(kC, kRho, kEpsKA, 50.0, 14);
  EXPECT_EQ(t.horizon, 209);
  EXPECT_EQ(t.horizon + 1, 210);
}

TEST(KaHorizon, PublishedShortTails) {
  const std::vector<std::pair<int, int>> published = {{0, 262}, {1, 259}, {5, 243}, {10, 225}, {13, 213}};
  for (const auto& [tail, expected] : published) {
    EXPECT_EQ(ka_horizon(kC, kRho, kEpsKA, 50.5, tail), expected) << "M = " << tail;
    EXPECT_EQ(ka_terms(kC, kRho, kEpsKA, 50.5, tail).horizon, expected) << "M = " << tail;
  }
}

TEST(KaHorizon, ReadingAFirstTermNeedsVbarNear38) {
  // Theory §4.4: with ln max{gamma, vbar/eps} as first term, 210 needs vbar in [37.84, 38.05]. For
  // M >= 14 the tail term is below ln gamma, so this is the seed formula with c = 0 under reading A.
  const double gamma = kC / (1 - kRho);
  for (double vbar : {37.84, 37.9, 38.0, 38.05}) {
    EXPECT_EQ(seed_horizon(gamma, kEpsKA, vbar, 0.0, Reading::kA), 210) << "vbar = " << vbar;
  }
  EXPECT_EQ(seed_horizon(gamma, kEpsKA, 37.83, 0.0, Reading::kA), 209);
}

// ---------------------------------------------------------------------------------------------
// The seed's Theorem 5 (theory §5.1, §5.2, table of §5.4)

const std::vector<double> kTableC = {0.1, 0.2, 0.3, 0.36, 0.4, 0.5, 0.6, 0.64, 0.7, 0.8, 0.9, 0.95, 0.97};

struct TableRow {
  const char* name;
  double vbar, gamma, eps;
  Reading reading;
  int n0;
  std::vector<int> horizons;  // at kTableC
};

const std::vector<TableRow>& table_rows() {
  static const std::vector<TableRow> rows = {
      {"B fitted",
       50.5,
       24.4,
       0.68,
       Reading::kB,
       50,
       {127, 127, 127, 127, 127, 127, 137, 141, 147, 160, 179, 197, 210}},
      {"A fitted",
       50.0,
       28.36,
       1.065,
       Reading::kA,
       19,
       {127, 127, 127, 127, 127, 127, 127, 129, 136, 151, 174, 195, 210}},
      {"own estimates A",
       50.0,
       28.9,
       0.72,
       Reading::kA,
       41,
       {162, 162, 162, 162, 162, 162, 162, 162, 162, 176, 199, 221, 236}},
      {"own estimates B",
       50.0,
       28.9,
       0.72,
       Reading::kB,
       41,
       {137, 137, 137, 137, 137, 137, 149, 153, 161, 176, 199, 221, 236}},
      // "Reading A with vbar = 38, gamma = 28.36, eps = 0.81 gives exactly the same numbers as the
      // fitted A row"; its N_0 is 19 as well (38/0.81 - 28.36 = 18.55).
      {"A with vbar = 38",
       38.0,
       28.36,
       0.81,
       Reading::kA,
       19,
       {127, 127, 127, 127, 127, 127, 127, 129, 136, 151, 174, 195, 210}},
  };
  return rows;
}

TEST(SeedHorizon, EveryEntryOfTheCurvesTable) {
  for (const TableRow& row : table_rows()) {
    ASSERT_EQ(row.horizons.size(), kTableC.size());
    EXPECT_EQ(n0(row.gamma, row.eps, row.vbar), row.n0) << row.name;
    for (std::size_t i = 0; i < kTableC.size(); ++i) {
      const double c = kTableC[i];
      EXPECT_EQ(seed_horizon(row.gamma, row.eps, row.vbar, c, row.reading), row.horizons[i])
          << row.name << ", c = " << c;
      const HorizonTerms t = seed_terms(row.gamma, row.eps, row.vbar, c, row.reading);
      EXPECT_EQ(t.horizon, row.horizons[i]) << row.name << ", c = " << c;
      EXPECT_EQ(t.n0, row.n0) << row.name;
    }
  }
}

TEST(SeedHorizon, ReadingAWithVbar38EqualsTheFittedARowAtEveryC) {
  // The sentence of theory §5.4, checked on a fine grid of c rather than only the table's columns.
  for (int i = 0; i < 990; ++i) {
    const double c = i / 1000.0;
    EXPECT_EQ(seed_horizon(28.36, 0.81, 38.0, c, Reading::kA),
              seed_horizon(28.36, 1.065, 50.0, c, Reading::kA))
        << "c = " << c;
  }
}

TEST(SeedHorizon, FlatPartsEndWhereTheory52Says) {
  // Reading B: flat while c_N gamma <= gamma_lower, i.e. c <= 0.5 (gamma_lower = gamma); reading A: flat
  // while c_N <= gamma_vbar / gamma (>= 1, c >= 0.5). Here c = 0 is the plateau value.
  for (const TableRow& row : table_rows()) {
    const int flat = seed_horizon(row.gamma, row.eps, row.vbar, 0.0, row.reading);
    EXPECT_EQ(flat, row.horizons.front()) << row.name;
    const HorizonTerms t = seed_terms(row.gamma, row.eps, row.vbar, 0.0, row.reading);
    EXPECT_EQ(t.log_decrease, -std::numeric_limits<double>::infinity()) << row.name;
    EXPECT_EQ(t.horizon, t.n0 + static_cast<int>(std::ceil(std::log(t.gamma_star) / t.L_gamma))) << row.name;
  }
  EXPECT_EQ(seed_horizon(24.4, 0.68, 50.5, 0.5, Reading::kB), 127);
  EXPECT_GT(seed_horizon(24.4, 0.68, 50.5, 0.51, Reading::kB), 127);
}

TEST(SeedHorizon, ReadingsDifferOnlyInTheFirstTerm) {
  const HorizonTerms a = seed_terms(28.9, 0.72, 50.0, 0.3, Reading::kA);
  const HorizonTerms b = seed_terms(28.9, 0.72, 50.0, 0.3, Reading::kB);
  EXPECT_DOUBLE_EQ(a.gamma_star, 50.0 / 0.72);
  EXPECT_DOUBLE_EQ(b.gamma_star, 28.9);
  EXPECT_DOUBLE_EQ(a.log_decrease, b.log_decrease);
  EXPECT_NEAR(a.log_decrease, std::log(0.3 / 0.7) + std::log(28.9), 1e-14);
  EXPECT_EQ(a.n0, b.n0);
  EXPECT_GE(a.horizon, b.horizon);  // gamma_vbar >= gamma_lower
}

// ---------------------------------------------------------------------------------------------
// Integer boundaries (header: snapping before ceil/floor)

TEST(IntegerBoundaries, N0AtAnExactInteger) {
  // (4.5 - 2 * 0.01) / 0.01 = 448 exactly; naive floating point gives 448.00000000000006.
  EXPECT_EQ(n0(2.0, 0.01, 4.5), 448);
  EXPECT_EQ(n0(2.0, 0.01, 4.5001), 449);
  EXPECT_EQ(n0(2.0, 0.01, 4.4999), 448);
  // vbar = gamma * eps exactly: N_0 = 0.
  EXPECT_EQ(n0(24.4, 0.5, 12.2), 0);
  EXPECT_EQ(n0(24.4, 0.5, 1.0), 0);
}

TEST(IntegerBoundaries, LogRatioAtAnExactInteger) {
  // gamma = phi^2, vbar = gamma * eps: N_0 = 0, gamma_lower = gamma_vbar = gamma, ratio = 2 exactly.
  for (Reading r : {Reading::kA, Reading::kB}) {
    const HorizonTerms t = seed_terms(kPhi2, 1.0, kPhi2, 0.0, r);
    EXPECT_EQ(t.n0, 0);
    EXPECT_NEAR(t.ratio, 2.0, 1e-14);
    EXPECT_EQ(t.horizon, 2);
    EXPECT_EQ(t.horizon_strict, 2);  // the terminal-state condition is non-strict
  }
}

TEST(IntegerBoundaries, StrictVariantWhenTheDecreaseTermIsAnInteger) {
  // c = 1/phi gives c_N = phi and c_N gamma = phi^3 = (gamma / (gamma - 1))^3: the decrease term is
  // exactly 3, so N = 3 gives c_V = 0 and the strict condition c_V > 0 needs N = 4.
  const double c = 1.0 / kPhi;
  const HorizonTerms t = seed_terms(kPhi2, 1.0, kPhi2, c, Reading::kB);
  EXPECT_NEAR(t.log_decrease / t.L_gamma, 3.0, 1e-14);
  EXPECT_EQ(t.horizon, 3);
  EXPECT_EQ(t.horizon_strict, 4);
  EXPECT_NEAR(seed_performance_alpha(kPhi2, 1.0, kPhi2, c, 0.0, 3), 0.0, 1e-14);
  EXPECT_GT(seed_performance_alpha(kPhi2, 1.0, kPhi2, c, 0.0, 4), 0.1);
}

// ---------------------------------------------------------------------------------------------
// Grüne (theory §6)

// The closed form of theory §6 evaluated literally (only for moderate N: it overflows otherwise).
double textbook_alpha_constant(double g, int N) {
  return 1.0 - std::pow(g - 1, N) / (std::pow(g, N - 1) - std::pow(g - 1, N - 1));
}

// The general formula of theory §6 with plain products (moderate N only).
double textbook_alpha(const std::vector<double>& g, int N) {
  double prod_g = 1, prod_gm1 = 1;
  for (int i = 2; i <= N; ++i) {
    prod_g *= g[i - 1];
    prod_gm1 *= g[i - 1] - 1;
  }
  return 1.0 - (g[N - 1] - 1) * prod_gm1 / (prod_g - prod_gm1);
}

std::vector<double> exponential_gammas(double C, double sigma, int n) {
  std::vector<double> g;
  for (int k = 1; k <= n; ++k) g.push_back(C * (1 - std::pow(sigma, k)) / (1 - sigma));
  return g;
}

TEST(Grune, GeneralFormulaWithConstantGammasEqualsClosedForm) {
  for (double g : {1.5, 2.0, 3.0, 5.0, 10.0, 29.09, 40.67, 101.0, 1e4}) {
    const std::vector<double> gammas(2000, g);
    for (int N = 2; N <= 2000; N += (N < 50 ? 1 : 37)) {
      const double general = grune_alpha(gammas, N), closed = grune_alpha_constant(g, N);
      EXPECT_NEAR(general, closed, 1e-12 * (1 + std::abs(closed))) << "gamma = " << g << ", N = " << N;
    }
    EXPECT_EQ(grune_alpha(gammas, 1), -std::numeric_limits<double>::infinity());
    EXPECT_EQ(grune_alpha_constant(g, 1), -std::numeric_limits<double>::infinity());
  }
  for (double g : {2.0, 3.0, 5.0, 10.0}) {
    for (int N = 2; N <= 30; ++N) {
      const double textbook = textbook_alpha_constant(g, N);
      EXPECT_NEAR(grune_alpha_constant(g, N), textbook, 1e-12 * (1 + std::abs(textbook)))
          << "gamma = " << g << ", N = " << N;
    }
  }
}

TEST(Grune, GeneralFormulaMatchesPlainProducts) {
  // gamma_k from C = 2, sigma = 0.6 (one of the LP-verified cases of theory §6) and the orbital LQR one.
  for (const auto& gammas : {exponential_gammas(2.0, 0.6, 40), exponential_gammas(kC, kRho, 40)}) {
    for (int N = 2; N <= 40; ++N) {
      const double textbook = textbook_alpha(gammas, N);
      EXPECT_NEAR(grune_alpha(gammas, N), textbook, 1e-11 * (1 + std::abs(textbook))) << "N = " << N;
    }
  }
}

TEST(Grune, MinHorizonConstantEqualsThresholdFormula) {
  for (int i = 0; i <= 400; ++i) {
    const double g = 1.01 * std::pow(1.03, i);  // 1.01 .. ~1.4e5
    const double threshold = 1 + std::log(g) / (std::log(g) - std::log(g - 1));
    const int N = grune_min_horizon_constant(g);
    EXPECT_EQ(N, static_cast<int>(std::floor(threshold)) + 1) << "gamma = " << g;
    EXPECT_NEAR(grune_threshold_constant(g), threshold, 1e-9 * threshold);
    // Sharpness: alpha_N > 0 at N and not below it.
    EXPECT_GT(grune_alpha_constant(g, N), 0.0) << "gamma = " << g;
    EXPECT_LE(grune_alpha_constant(g, N - 1), 0.0) << "gamma = " << g;
    if (N < 3000) {
      EXPECT_EQ(grune_min_horizon(std::vector<double>(3000, g)), N) << "gamma = " << g;
    }
  }
}

TEST(Grune, ThresholdAtAnExactInteger) {
  // gamma = phi^2: threshold 1 + 2 = 3 exactly, alpha_3 = 1 - phi^3 / (phi^4 - phi^2) = 0.
  EXPECT_NEAR(grune_threshold_constant(kPhi2), 3.0, 1e-14);
  EXPECT_NEAR(grune_alpha_constant(kPhi2, 3), 0.0, 1e-14);
  EXPECT_EQ(grune_min_horizon_constant(kPhi2), 4);
  EXPECT_EQ(grune_min_horizon(std::vector<double>(10, kPhi2)), 4);
}

// The gamma > 1 with ln(gamma) / L_gamma = m, i.e. (gamma - 1)^m = gamma^{m-1}, by bisection; its
// threshold 1 + ln(gamma) / L_gamma is the integer m + 1.
double gamma_with_integer_log_ratio(int m) {
  double lo = 1.5, hi = 1e4;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (m * std::log(mid - 1) - (m - 1) * std::log(mid) > 0 ? hi : lo) = mid;
  }
  return lo;
}

TEST(Grune, ThresholdsWithinRoundingOfAnInteger) {
  // For these gamma the computed threshold is within ~1e-14 of the integer k = m + 1 (below it for
  // m = 4, 6, 12, 23): alpha_k = 0 up to rounding, and both the threshold form and the alpha_N > 0
  // search must answer k + 1, not k.
  for (int m : {4, 6, 12, 23}) {
    const double g = gamma_with_integer_log_ratio(m);
    const int k = m + 1;
    EXPECT_NEAR(grune_threshold_constant(g), k, 1e-13) << "m = " << m;
    EXPECT_NEAR(grune_alpha_constant(g, k), 0.0, 1e-13) << "m = " << m;
    EXPECT_EQ(grune_min_horizon_constant(g), k + 1) << "m = " << m;
    EXPECT_EQ(grune_min_horizon(std::vector<double>(100, g)), k + 1) << "m = " << m;
  }
}

TEST(Grune, GammaOneAndShortLists) {
  EXPECT_EQ(grune_alpha_constant(1.0, 2), 1.0);
  EXPECT_EQ(grune_min_horizon_constant(1.0), 2);
  EXPECT_EQ(grune_alpha({1.0, 1.0}, 2), 1.0);
  EXPECT_EQ(grune_alpha({5.0, 1.0, 7.0}, 3), 1.0);  // gamma_2 = 1 makes the products vanish
  EXPECT_EQ(grune_min_horizon({1.0, 1.0}), 2);
  EXPECT_EQ(grune_min_horizon(std::vector<double>(149, 40.67)), -1);  // N* = 150 is not in the list
  EXPECT_EQ(grune_min_horizon(std::vector<double>(150, 40.67)), 150);
}

TEST(Grune, OrbitalNumbersWithLqrConstants) {
  EXPECT_EQ(grune_min_horizon_constant(40.67), 150);
  EXPECT_EQ(grune_min_horizon_constant(kC / (1 - kRho)), 150);
  EXPECT_EQ(grune_min_horizon(std::vector<double>(1000, 40.67)), 150);
  EXPECT_EQ(grune_min_horizon(exponential_gammas(kC, kRho, 1000)), 128);  // gamma_k = 3.66(1-0.91^k)/0.09
  EXPECT_EQ(grune_min_horizon_constant(29.09), 98);
  EXPECT_EQ(grune_min_horizon_constant(101.0), 465);  // region-wide gamma_vbar = 101
  EXPECT_EQ(grune_min_horizon_constant(std::max(kC / (1 - kRho), 50.5 / 0.5)), 465);
}

// gamma_k = lambda_max(P_k) / 50 from the Riccati iterates of the linearised orbital model (theory §1,
// §2.3, §6): V_k(x) = x' P_k x with P_0 = 0.
std::vector<double> orbital_riccati_gammas(int count) {
  Eigen::Matrix4d Ac;
  Ac << 0, 0, 1, 0, 0, 0, 0, 1, 3, 0, 0, 2, 0, 0, -2, 0;
  Eigen::Matrix<double, 4, 2> Bc;
  Bc << 0, 0, 0, 0, 1, 0, 0, 1;
  const double dt = 0.05;
  const Eigen::Matrix4d A = Eigen::Matrix4d::Identity() + dt * Ac;
  const Eigen::Matrix<double, 4, 2> B = dt * Bc;
  const Eigen::Matrix4d Q = 50.0 * Eigen::Matrix4d::Identity();
  const Eigen::Matrix2d R = Eigen::Matrix2d::Identity();
  Eigen::Matrix4d P = Eigen::Matrix4d::Zero();
  std::vector<double> gammas;
  for (int k = 1; k <= count; ++k) {
    const Eigen::Matrix2d S = R + B.transpose() * P * B;
    const Eigen::Matrix<double, 2, 4> BtPA = B.transpose() * P * A;
    const Eigen::Matrix4d next = Q + A.transpose() * P * A - BtPA.transpose() * S.ldlt().solve(BtPA);
    P = 0.5 * (next + next.transpose());
    gammas.push_back(Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d>(P).eigenvalues().maxCoeff() / 50.0);
  }
  return gammas;
}

TEST(Grune, OrbitalNumbersWithRiccatiIterates) {
  const std::vector<double> gammas = orbital_riccati_gammas(600);
  EXPECT_DOUBLE_EQ(gammas[0], 1.0);     // P_1 = Q
  EXPECT_NEAR(gammas[1], 2.15, 0.005);  // quoted to two decimals
  EXPECT_NEAR(gammas[2], 3.38, 0.005);
  for (std::size_t k = 1; k < gammas.size(); ++k) EXPECT_GE(gammas[k], gammas[k - 1] - 1e-12) << k;
  // sup_k gamma_k = lambda_max(P_DARE) / 50 = 1454.52 / 50 = 29.0904 (theory §1, §6).
  EXPECT_NEAR(gammas.back(), 1454.52 / 50.0, 1e-3);
  EXPECT_EQ(grune_min_horizon(gammas), 38);
  EXPECT_LE(grune_alpha(gammas, 37), 0.0);
  EXPECT_GT(grune_alpha(gammas, 38), 0.0);
}

// ---------------------------------------------------------------------------------------------
// Performance bound (theory §5.1)

TEST(SeedPerformance, MatchesTheFormulaAndIsPositiveAboveTheHorizon) {
  const double gamma = 24.4, eps = 0.68, vbar = 50.5;  // fitted B row, N_0 = 50
  EXPECT_DOUBLE_EQ(seed_performance_alpha(gamma, eps, vbar, 0.0, 0.0, 1), 1.0);
  {
    const double c_e = 0.05, c_delta = 0.1, c = c_e + c_delta;
    const double c_V = 1 - c / (1 - c) * std::pow((gamma - 1) / gamma, 127 - 50) * gamma;
    EXPECT_NEAR(seed_performance_alpha(gamma, eps, vbar, c_e, c_delta, 127), c_V / (1 + c_e), 1e-13);
  }
  for (double c : kTableC) {
    const int N = seed_horizon(gamma, eps, vbar, c, Reading::kB);
    const double at = seed_performance_alpha(gamma, eps, vbar, c / 2, c / 2, N);
    const double above = seed_performance_alpha(gamma, eps, vbar, c / 2, c / 2, N + 1);
    EXPECT_GE(at, 0.0) << "c = " << c;  // N_vbar >= underline N
    EXPECT_GT(above, at) << "c = " << c;
    EXPECT_LE(above, 1.0 / (1 + c / 2)) << "c = " << c;
  }
  // Below the decrease horizon the bound is void: at c = 0.97, N = 150 gives c_V < 0.
  EXPECT_LT(seed_performance_alpha(gamma, eps, vbar, 0.5, 0.47, 150), 0.0);
  // Long horizons: rho_gamma^{N - N_0} underflows without log space; alpha tends to 1 / (1 + c_e).
  EXPECT_NEAR(seed_performance_alpha(gamma, eps, vbar, 0.5, 0.47, 100000), 1 / 1.5, 1e-15);
}

// ---------------------------------------------------------------------------------------------
// Validation

void expect_error(const std::function<void()>& call, const std::string& names) {
  try {
    call();
    ADD_FAILURE() << "no tcbench::Error thrown (expected one naming " << names << ")";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr(names));
  }
}

TEST(HorizonValidation, BadArgumentsThrowNamingTheArgument) {
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  expect_error([] { n0(1.0, 0.5, 50); }, "gamma");
  expect_error([] { n0(0.5, 0.5, 50); }, "gamma");
  expect_error([&] { n0(nan, 0.5, 50); }, "gamma");
  expect_error([] { n0(24.4, 0.0, 50); }, "epsilon");
  expect_error([] { n0(24.4, -1.0, 50); }, "epsilon");
  expect_error([] { n0(24.4, 0.5, -1); }, "vbar");
  expect_error([&] { n0(24.4, 0.5, inf); }, "vbar");

  expect_error([] { ka_horizon(0.99, kRho, kEpsKA, 50.5, 14); }, "C must be >= 1");
  expect_error([&] { ka_horizon(nan, kRho, kEpsKA, 50.5, 14); }, "C must be finite");
  expect_error([] { ka_horizon(kC, 0.0, kEpsKA, 50.5, 14); }, "rho");
  expect_error([] { ka_horizon(kC, 1.0, kEpsKA, 50.5, 14); }, "rho");
  expect_error([] { ka_horizon(kC, kRho, 0.0, 50.5, 14); }, "epsilon");
  expect_error([] { ka_horizon(kC, kRho, kEpsKA, -0.1, 14); }, "vbar");
  expect_error([] { ka_horizon(kC, kRho, kEpsKA, 50.5, -1); }, "tail");
  expect_error([] { ka_terms(kC, kRho, kEpsKA, 50.5, -1); }, "ka_terms");

  expect_error([] { seed_horizon(1.0, 0.68, 50.5, 0.1, Reading::kB); }, "gamma");
  expect_error([] { seed_horizon(24.4, 0.0, 50.5, 0.1, Reading::kB); }, "epsilon");
  expect_error([] { seed_horizon(24.4, 0.68, -1.0, 0.1, Reading::kB); }, "vbar");
  expect_error([] { seed_horizon(24.4, 0.68, 50.5, 1.0, Reading::kB); }, "c = c_e + c_delta");
  expect_error([] { seed_horizon(24.4, 0.68, 50.5, -0.01, Reading::kA); }, "c = c_e + c_delta");
  expect_error([&] { seed_horizon(24.4, 0.68, 50.5, nan, Reading::kA); }, "c must be finite");
  expect_error([] { seed_horizon(24.4, 0.68, 50.5, 0.1, static_cast<Reading>(7)); }, "reading");

  expect_error([] { grune_alpha({2.0, 3.0}, 0); }, "N must be >= 1");
  expect_error([] { grune_alpha({2.0, 3.0}, 3); }, "gammas has 2 entries");
  expect_error([] { grune_alpha({2.0, 0.5, 3.0}, 3); }, "gammas[1] (gamma_2)");
  expect_error([&] { grune_alpha({2.0, nan}, 2); }, "gammas[1] (gamma_2)");
  expect_error([] { grune_min_horizon({}); }, "gammas must not be empty");
  expect_error([] { grune_min_horizon({2.0, 0.9}); }, "gammas[1]");
  expect_error([] { grune_alpha_constant(0.99, 5); }, "gamma");
  expect_error([] { grune_alpha_constant(2.0, 0); }, "N must be >= 1");
  expect_error([&] { grune_min_horizon_constant(inf); }, "gamma");
  expect_error([] { grune_min_horizon_constant(1e12); }, "does not fit into an int");
  expect_error([] { grune_threshold_constant(0.5); }, "gamma");
  expect_error([] { l_gamma(1.0); }, "gamma");

  expect_error([] { seed_performance_alpha(24.4, 0.68, 50.5, -0.1, 0.1, 130); }, "c_e");
  expect_error([] { seed_performance_alpha(24.4, 0.68, 50.5, 0.1, -0.1, 130); }, "c_delta");
  expect_error([] { seed_performance_alpha(24.4, 0.68, 50.5, 0.5, 0.5, 130); }, "c_e + c_delta");
  expect_error([] { seed_performance_alpha(24.4, 0.68, 50.5, 0.1, 0.1, 0); }, "N must be >= 1");
  expect_error([] { seed_performance_alpha(1.0, 0.68, 50.5, 0.1, 0.1, 130); }, "gamma");

  // Results beyond int.
  expect_error([] { n0(2.0, 1e-300, 1e10); }, "N_0");
}

}  // namespace
}  // namespace tcbench::horizon
