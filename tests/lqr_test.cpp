// DARE solutions against the closed forms of theory §7.2 and the orbital numbers of theory §1.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>

#include "tcbench/error.hpp"
#include "tcbench/lqr.hpp"
#include "tcbench/systems/catalog.hpp"

namespace tcbench {
namespace {

TEST(Dare, ScalarClosedForm) {
  const LqrSolution s = lqr_at_origin(make_problem("linear-scalar"));
  EXPECT_NEAR(s.P(0, 0), 2.0 + std::sqrt(5.0), 1e-12);
  EXPECT_NEAR(s.K(0, 0), -(1.0 + std::sqrt(5.0)) / 2.0, 1e-12);
  EXPECT_NEAR(2.0 + s.K(0, 0), (3.0 - std::sqrt(5.0)) / 2.0, 1e-12);  // closed loop 0.381966
}

TEST(Dare, DoubleIntegrator) {
  const LqrSolution s = lqr_at_origin(make_problem("double-integrator"));
  Matrix P(2, 2);
  P << 2.367101, 1.118034, 1.118034, 2.587483;
  EXPECT_LE((s.P - P).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_NEAR(s.K(0, 0), -0.434483, 1e-6);
  EXPECT_NEAR(s.K(0, 1), -1.028466, 1e-6);
  EXPECT_LE(s.residual, 1e-10);
}

TEST(Dare, LinearisedOrbitalMatchesTheoryNote) {
  const LqrSolution s = lqr_at_origin(make_problem("orbital"));
  Matrix P(4, 4);
  P << 1388.254, -58.794, 243.653, 45.223, -58.794, 1213.690, -41.632, 167.766, 243.653, -41.632, 206.330,
      1.079, 45.223, 167.766, 1.079, 197.574;
  EXPECT_LE((s.P - P).cwiseAbs().maxCoeff(), 1e-3);
  Matrix K(2, 4);
  K << -9.0552, 1.3832, -7.2051, -0.6353, -1.5026, -5.6174, 0.5625, -6.8957;
  EXPECT_LE((s.K - K).cwiseAbs().maxCoeff(), 1e-4);
  const Eigen::VectorXd eig = Eigen::SelfAdjointEigenSolver<Matrix>(s.P).eigenvalues();
  EXPECT_NEAR(eig(0), 156.51, 0.01);
  EXPECT_NEAR(eig(3), 1454.52, 0.01);
  EXPECT_NEAR(s.closed_loop_spectral_radius * s.closed_loop_spectral_radius, 0.9061, 1e-4);
}

TEST(Dare, SatisfiesRiccatiEquationOnEveryRegisteredSystem) {
  for (const auto& name : system_names()) {
    const Problem p = make_problem(name);
    const LqrSolution s = lqr_at_origin(p);
    EXPECT_LE(s.residual, 1e-8 * (1.0 + s.P.norm())) << name;
    EXPECT_LT(s.closed_loop_spectral_radius, 1.0) << name;
  }
}

TEST(Dare, RejectsUnstabilisablePairs) {
  Matrix A(1, 1), B(1, 1), Q(1, 1), R(1, 1);
  A << 2.0;
  B << 0.0;
  Q << 1.0;
  R << 1.0;
  EXPECT_THROW(solve_dare(A, B, Q, R), Error);
}

}  // namespace
}  // namespace tcbench
