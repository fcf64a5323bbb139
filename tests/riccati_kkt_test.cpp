// The Riccati recursion of the Riccati back end (lib/src/ocp/riccati_kkt.hpp, header-only and private
// to the library; tests reach it through tcbench_internal's include directories) against a dense solve
// of the same KKT system [H J'; J -D], with D = 0 (Newton steps) and D > 0 (restoration phase), on
// random stage data: the step and the multipliers agree, and the recursion's Cholesky succeeds exactly
// when the dense KKT matrix has the inertia (n, m, 0) that the interior-point method needs.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <random>

#include "ocp/riccati_kkt.hpp"

namespace tcbench::detail {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

struct RandomKkt {
  OcpLayout lay;
  std::vector<MatrixXd> A, B, W;  // W: (nx+nu)^2 per stage, then W_N (nx x nx)
  VectorXd sigma, grad, g;
  VectorXd D;  // empty: D = 0
  double delta = 0.0;
};

RandomKkt random_kkt(int nx, int nu, int N, double shift, bool regularized, std::mt19937& rng) {
  std::normal_distribution<double> normal;
  auto random = [&](int r, int c) {
    return MatrixXd(MatrixXd::NullaryExpr(r, c, [&] { return normal(rng); }));
  };
  RandomKkt k;
  k.lay = OcpLayout{nx, nu, N};
  for (int s = 0; s <= N; ++s) {
    const int d = s < N ? nx + nu : nx;
    const MatrixXd M = random(d, d);
    // M M' / d - shift I: positive definite for shift <= 0, indefinite more and more often as shift grows.
    k.W.push_back(M * M.transpose() / d - shift * MatrixXd::Identity(d, d));
    if (s < N) {
      k.A.push_back(random(nx, nx) * 0.5 + MatrixXd::Identity(nx, nx));
      k.B.push_back(random(nx, nu));
    }
  }
  const int n = N * (nx + nu), m = N * nx;
  k.sigma = random(n, 1).cwiseAbs();
  k.sigma.tail(nx).setZero();  // x_N is free: no bound, no Sigma
  k.grad = random(n, 1);
  k.g = random(m, 1);
  k.delta = 0.01;
  if (regularized) k.D = random(m, 1).cwiseAbs() + VectorXd::Constant(m, 0.01);
  return k;
}

// The KKT matrix [H J'; J 0] in the flat layout z = [u_0, x_1, u_1, ..., x_N].
MatrixXd dense_kkt(const RandomKkt& k) {
  const OcpLayout& l = k.lay;
  const int n = l.num_variables(), m = l.num_constraints();
  MatrixXd K = MatrixXd::Zero(n + m, n + m);
  for (int s = 0; s < l.horizon; ++s) {
    if (s == 0) {
      K.block(l.u_index(0), l.u_index(0), l.nu, l.nu) = k.W[0].bottomRightCorner(l.nu, l.nu);
    } else {
      K.block(l.x_index(s), l.x_index(s), l.nb(), l.nb()) = k.W[static_cast<std::size_t>(s)];  // (x_s, u_s)
      K.block(n + l.g_index(s), l.x_index(s), l.nx, l.nx) = k.A[static_cast<std::size_t>(s)];
    }
    K.block(n + l.g_index(s), l.u_index(s), l.nx, l.nu) = k.B[static_cast<std::size_t>(s)];
    K.block(n + l.g_index(s), l.x_index(s + 1), l.nx, l.nx) = -MatrixXd::Identity(l.nx, l.nx);
  }
  K.block(l.x_index(l.horizon), l.x_index(l.horizon), l.nx, l.nx) = k.W.back();
  K.topLeftCorner(n, n).diagonal() += k.sigma + VectorXd::Constant(n, k.delta);
  K.topRightCorner(n, m) = K.bottomLeftCorner(m, n).transpose();
  if (k.D.size() > 0) K.bottomRightCorner(m, m).diagonal() = -k.D;
  return K;
}

template <int NX, int NU>
bool factor_and_solve(const RandomKkt& k, VectorXd& dz, VectorXd& lambda) {
  RiccatiKkt<NX, NU> kkt(k.lay);
  for (int s = 0; s < k.lay.horizon; ++s) {
    kkt.stage(s).A = k.A[static_cast<std::size_t>(s)];
    kkt.stage(s).B = k.B[static_cast<std::size_t>(s)];
    kkt.stage(s).W = k.W[static_cast<std::size_t>(s)];
  }
  kkt.terminal_hessian() = k.W.back();
  if (!kkt.factor(k.sigma, k.delta, false, k.D.size() > 0 ? &k.D : nullptr)) return false;
  dz.resize(k.sigma.size());
  lambda.resize(k.g.size());
  kkt.solve(k.grad, k.g, dz, lambda);
  return true;
}

template <int NX, int NU>
void check_against_dense(int nx, int nu, bool regularized) {
  std::mt19937 rng(12345);
  int agreed = 0, wrong_inertia = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const double shift = 0.05 * (trial % 12);
    const RandomKkt k = random_kkt(nx, nu, 2 + trial % 7, shift, regularized, rng);
    const MatrixXd K = dense_kkt(k);
    const int n = static_cast<int>(k.sigma.size()), m = static_cast<int>(k.g.size());
    const VectorXd eig = Eigen::SelfAdjointEigenSolver<MatrixXd>(K, Eigen::EigenvaluesOnly).eigenvalues();
    const int positive = static_cast<int>((eig.array() > 0.0).count());
    const int negative = static_cast<int>((eig.array() < 0.0).count());
    if (eig.cwiseAbs().minCoeff() < 1e-8) continue;  // too close to singular to call either way
    const bool right_inertia = positive == n && negative == m;
    VectorXd dz, lambda;
    const bool factored = factor_and_solve<NX, NU>(k, dz, lambda);
    ASSERT_EQ(factored, right_inertia) << "trial " << trial << ": " << positive << "+ " << negative << "-";
    if (!factored) {
      ++wrong_inertia;
      continue;
    }
    VectorXd rhs(n + m);
    rhs << -k.grad, -k.g;
    const VectorXd x = K.partialPivLu().solve(rhs);
    EXPECT_LE((dz - x.head(n)).cwiseAbs().maxCoeff(), 1e-9 * (1.0 + x.head(n).cwiseAbs().maxCoeff()))
        << trial;
    EXPECT_LE((lambda - x.tail(m)).cwiseAbs().maxCoeff(), 1e-9 * (1.0 + x.tail(m).cwiseAbs().maxCoeff()))
        << trial;
    ++agreed;
  }
  // Both branches were exercised.
  EXPECT_GE(agreed, 10);
  EXPECT_GE(wrong_inertia, 5);
}

TEST(RiccatiKkt, FixedSizesMatchTheDenseSolveAndTheInertiaTest) { check_against_dense<4, 2>(4, 2, false); }

TEST(RiccatiKkt, DynamicSizesMatchTheDenseSolveAndTheInertiaTest) {
  check_against_dense<Eigen::Dynamic, Eigen::Dynamic>(3, 2, false);
}

TEST(RiccatiKkt, DualRegularizationMatchesTheDenseSolveAndTheInertiaTest) {
  check_against_dense<4, 2>(4, 2, true);
  check_against_dense<Eigen::Dynamic, Eigen::Dynamic>(3, 2, true);
}

TEST(RiccatiKkt, CholeskyRejectsIndefiniteSingularAndNanMatrices) {
  Eigen::Matrix2d a;
  a << 4, 2, 2, 3;
  EXPECT_TRUE(cholesky_in_place(a));
  EXPECT_NEAR(a(0, 0), 2.0, 1e-15);
  EXPECT_NEAR(a(1, 0), 1.0, 1e-15);
  EXPECT_NEAR(a(1, 1), std::sqrt(2.0), 1e-15);
  a << 1, 2, 2, 1;
  EXPECT_FALSE(cholesky_in_place(a));
  a << 1, 1, 1, 1;
  EXPECT_FALSE(cholesky_in_place(a));
  a << std::nan(""), 0, 0, 1;
  EXPECT_FALSE(cholesky_in_place(a));
}

}  // namespace
}  // namespace tcbench::detail
