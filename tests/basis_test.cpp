// Monomial basis (theory §1.1): counts, order, derivatives against finite differences, scaling, and the
// weighted forms used by BasisTerminalCost.
#include "tcbench/basis.hpp"

#include <gtest/gtest.h>

#include <random>

#include "tcbench/error.hpp"
#include "tcbench/terminal/basis_terminal_cost.hpp"

namespace tcbench {
namespace {

Vector random_vector(int n, std::mt19937& rng, double scale) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  Vector v(n);
  for (int i = 0; i < n; ++i) v(i) = scale * unit(rng);
  return v;
}

TEST(MonomialBasis, CountsMatchTheBinomialFormula) {
  EXPECT_EQ(MonomialBasis::count(4, 2), 10);
  EXPECT_EQ(MonomialBasis::count(4, 3), 20);
  EXPECT_EQ(MonomialBasis(4).size(), 30);  // theory §1.1: 10 + 20
  for (int n = 1; n <= 6; ++n) {
    for (int d = 1; d <= 5; ++d) {
      // binom(n + d - 1, d) by the multiplicative formula in floating point.
      double b = 1.0;
      for (int i = 1; i <= d; ++i) b = b * (n - 1 + i) / i;
      EXPECT_EQ(MonomialBasis::count(n, d), static_cast<long>(std::lround(b))) << n << " " << d;
      EXPECT_EQ(MonomialBasis(n, {d}).size(), static_cast<int>(std::lround(b)));
    }
  }
  EXPECT_EQ(MonomialBasis(3, {1, 2, 4}).size(), 3 + 6 + 15);
}

TEST(MonomialBasis, CombinationsWithReplacementOrder) {
  const MonomialBasis b(4);
  // Degree 2: 00, 01, 02, 03, 11, 12, 13, 22, 23, 33; degree 3: 000, 001, ..., 333.
  const std::vector<std::vector<int>> first = {
      {2, 0, 0, 0}, {1, 1, 0, 0}, {1, 0, 1, 0}, {1, 0, 0, 1}, {0, 2, 0, 0}, {0, 1, 1, 0}, {0, 1, 0, 1},
      {0, 0, 2, 0}, {0, 0, 1, 1}, {0, 0, 0, 2}, {3, 0, 0, 0}, {2, 1, 0, 0}, {2, 0, 1, 0}};
  for (std::size_t k = 0; k < first.size(); ++k) {
    for (int j = 0; j < 4; ++j)
      EXPECT_EQ(b.exponents()(static_cast<int>(k), j), first[k][static_cast<std::size_t>(j)]) << k;
  }
  const int last = b.size() - 1;
  EXPECT_EQ(b.exponents()(last, 3), 3);
  EXPECT_EQ(b.feature_name(1), "x1*x2");
  EXPECT_EQ(b.feature_name(11), "x1^2*x2");
  EXPECT_EQ(b.index_of({0, 1, 1, 1}), 10 + 14);  // 123 is the 15th cubic tuple
  for (int k = 0; k < b.size(); ++k) {
    EXPECT_EQ(b.exponents().row(k).sum(), b.degree(k));
    std::vector<int> e(4);
    for (int j = 0; j < 4; ++j) e[static_cast<std::size_t>(j)] = b.exponents()(k, j);
    EXPECT_EQ(b.index_of(e), k);
  }
  // All rows distinct.
  for (int a = 0; a < b.size(); ++a) {
    for (int c = a + 1; c < b.size(); ++c) EXPECT_NE(b.exponents().row(a), b.exponents().row(c));
  }
}

TEST(MonomialBasis, ValuesAreScaledMonomials) {
  const double omega = 0.12;
  const MonomialBasis plain(4), scaled(4, {2, 3}, omega);
  Vector x(4);
  x << 0.1, -0.05, 0.07, 0.02;
  Vector p(30), s(30);
  plain.values(x, p);
  scaled.values(x, s);
  for (int k = 0; k < 30; ++k) {
    double m = 1.0;
    for (int j = 0; j < 4; ++j) m *= std::pow(x(j), plain.exponents()(k, j));
    EXPECT_NEAR(p(k), m, 1e-16);
    EXPECT_NEAR(s(k), m * std::pow(omega, -plain.degree(k)), 1e-13);
  }
  // phi(0) = 0 and grad phi(0) = 0 (no constant or linear terms).
  Vector z = Vector::Zero(4);
  plain.values(z, p);
  EXPECT_EQ(p.norm(), 0.0);
  Matrix J(4, 30);
  plain.gradients(z, J);
  EXPECT_EQ(J.norm(), 0.0);
  // Unscaled weights represent the same function.
  std::mt19937 rng(3);
  const Vector w = random_vector(30, rng, 1.0);
  EXPECT_NEAR(scaled.weighted_value(w, x), plain.weighted_value(scaled.unscaled_weights(w), x), 1e-12);
}

TEST(MonomialBasis, DerivativesMatchFiniteDifferences) {
  std::mt19937 rng(5);
  for (const auto& cfg :
       std::vector<std::pair<int, std::vector<int>>>{{4, {2, 3}}, {3, {1, 2, 4}}, {2, {5}}}) {
    const MonomialBasis b(cfg.first, cfg.second, 0.5);
    const int n = b.nx(), nb = b.size();
    for (int trial = 0; trial < 5; ++trial) {
      const Vector x = random_vector(n, rng, 0.8);
      Matrix J(n, nb);
      b.gradients(x, J);
      const double h = 1e-6;
      Vector pp(nb), pm(nb);
      for (int j = 0; j < n; ++j) {
        Vector xp = x, xm = x;
        xp(j) += h;
        xm(j) -= h;
        b.values(xp, pp);
        b.values(xm, pm);
        const Vector fd = (pp - pm) / (2 * h);
        EXPECT_LE((fd - J.row(j).transpose()).cwiseAbs().maxCoeff(), 1e-7 * (1 + J.cwiseAbs().maxCoeff()));
      }
      Matrix H(n, n), Jp(n, nb), Jm(n, nb);
      for (int k = 0; k < nb; ++k) {
        b.hessian(k, x, H);
        EXPECT_LE((H - H.transpose()).norm(), 1e-14);
        for (int j = 0; j < n; ++j) {
          Vector xp = x, xm = x;
          xp(j) += h;
          xm(j) -= h;
          b.gradients(xp, Jp);
          b.gradients(xm, Jm);
          const Vector fd = (Jp.col(k) - Jm.col(k)) / (2 * h);
          EXPECT_LE((fd - H.col(j)).cwiseAbs().maxCoeff(), 1e-6 * (1 + H.cwiseAbs().maxCoeff()))
              << "feature " << b.feature_name(k);
        }
      }
      // Weighted forms agree with the per-feature ones.
      const Vector w = random_vector(nb, rng, 1.0);
      Vector phi(nb), g(n);
      b.values(x, phi);
      EXPECT_NEAR(b.weighted_value(w, x), w.dot(phi), 1e-12 * (1 + std::abs(w.dot(phi))));
      b.weighted_gradient(w, x, g);
      EXPECT_LE((g - J * w).norm(), 1e-12 * (1 + g.norm()));
      Matrix Hw(n, n), Hsum = Matrix::Zero(n, n);
      b.weighted_hessian(w, x, Hw);
      for (int k = 0; k < nb; ++k) {
        b.hessian(k, x, H);
        Hsum += w(k) * H;
      }
      EXPECT_LE((Hw - Hsum).norm(), 1e-12 * (1 + Hw.norm()));
    }
  }
}

TEST(MonomialBasis, RejectsInvalidConfigurations) {
  EXPECT_THROW(MonomialBasis(0), Error);
  EXPECT_THROW(MonomialBasis(4, {}), Error);
  EXPECT_THROW(MonomialBasis(4, {3, 2}), Error);
  EXPECT_THROW(MonomialBasis(4, {0, 2}), Error);
  EXPECT_THROW(MonomialBasis(4, {2}, 0.0), Error);
}

TEST(BasisTerminalCost, QuadraticWeightsGiveXPx) {
  // Coefficient of x_a^2 is P_aa, of x_a x_b is 2 P_ab: V = x'Px.
  auto basis = std::make_shared<MonomialBasis>(3, std::vector<int>{2, 3});
  Matrix P(3, 3);
  P << 4, 1, -0.5, 1, 3, 0.25, -0.5, 0.25, 2;
  Vector w = Vector::Zero(basis->size());
  for (int a = 0; a < 3; ++a) {
    for (int b = a; b < 3; ++b) {
      std::vector<int> e(3, 0);
      e[static_cast<std::size_t>(a)] += 1;
      e[static_cast<std::size_t>(b)] += 1;
      w(basis->index_of(e)) = a == b ? P(a, a) : 2 * P(a, b);
    }
  }
  const BasisTerminalCost V(basis, w);
  Vector x(3);
  x << 0.3, -0.2, 0.9;
  EXPECT_NEAR(V.value(x), x.dot(P * x), 1e-14);
  Vector g(3);
  V.gradient(x, g);
  EXPECT_LE((g - 2 * P * x).norm(), 1e-14);
  Matrix H(3, 3);
  V.hessian(x, H);
  EXPECT_LE((H - 2 * P).norm(), 1e-14);
  EXPECT_THROW(BasisTerminalCost(basis, Vector::Zero(3)), Error);
  EXPECT_NE(V.describe().find("16 monomials"), std::string::npos);
}

}  // namespace
}  // namespace tcbench
