// Greedy inner minimisation h(x) = argmin_u l(x,u) + V(f(x,u)) (theory §2.1 step 2.1): closed form on a
// linear-quadratic case, stationarity on models that are not affine in u after discretisation,
// regularisation of indefinite Hessians, and statuses instead of exceptions.
#include "tcbench/terminal/greedy_policy.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>

#include "tcbench/basis.hpp"
#include "tcbench/error.hpp"
#include "tcbench/lqr.hpp"
#include "tcbench/random.hpp"
#include "tcbench/systems/catalog.hpp"
#include "tcbench/terminal/basis_terminal_cost.hpp"

namespace tcbench {
namespace {

// The names to_string has always given (a failing test prints them): listed in EnumNames, unchanged.
TEST(GreedyStatus, Names) {
  EXPECT_EQ(to_string(GreedyStatus::kConverged), "converged");
  EXPECT_EQ(to_string(GreedyStatus::kMaxIterations), "max-iterations");
  EXPECT_EQ(to_string(GreedyStatus::kLineSearchFailed), "line-search-failed");
  EXPECT_EQ(to_string(GreedyStatus::kNonFinite), "non-finite");
  EXPECT_EQ(to_string(static_cast<GreedyStatus>(4)), "unknown");
}

// Central-difference gradient and Hessian of the objective in u.
std::pair<Vector, Matrix> fd_derivatives(const GreedySolver& s, const Vector& x, const Vector& u, double h) {
  const auto m = u.size();
  GreedyWorkspace ws(static_cast<int>(x.size()), static_cast<int>(m));
  Vector g(m);
  Matrix H(m, m);
  auto J = [&](const Vector& v) { return s.objective(x, v, ws); };
  for (Eigen::Index i = 0; i < m; ++i) {
    Vector up = u, um = u;
    up(i) += h;
    um(i) -= h;
    g(i) = (J(up) - J(um)) / (2 * h);
    for (Eigen::Index j = 0; j < m; ++j) {
      Vector pp = u, pm = u, mp = u, mm = u;
      pp(i) += h, pp(j) += h;
      pm(i) += h, pm(j) -= h;
      mp(i) -= h, mp(j) += h;
      mm(i) -= h, mm(j) -= h;
      H(i, j) = (J(pp) - J(pm) - J(mp) + J(mm)) / (4 * h * h);
    }
  }
  return {g, H};
}

TEST(Greedy, LinearQuadraticClosedForm) {
  // x+ = 2x + u, l = x^2 + u^2, V = p x^2: h(x) = -2 p x / (1 + p), T V(x) = (1 + 4p/(1+p)) x^2.
  const Problem prob = make_problem("linear-scalar");
  const double p = 3.0;
  const QuadraticTerminalCost V(Matrix::Constant(1, 1, p));
  const GreedySolver s(prob, V);
  GreedyWorkspace ws(1, 1);
  for (const double x0 : {-1.5, -0.1, 0.0, 0.7, 4.0}) {
    Vector x(1), u = Vector::Zero(1);
    x << x0;
    const GreedyResult r = s.solve(x, u, ws);
    ASSERT_TRUE(r.converged()) << to_string(r.status);
    EXPECT_NEAR(u(0), -2 * p * x0 / (1 + p), 1e-13 * (1 + std::abs(x0)));
    EXPECT_NEAR(r.objective, (1 + 4 * p / (1 + p)) * x0 * x0, 1e-12 * (1 + x0 * x0));
    EXPECT_LE(r.iterations, 2);  // quadratic objective: one Newton step, one confirming step
  }
}

TEST(Greedy, StationaryOnModelsNonlinearInTheInput) {
  // RK4 under zero-order hold makes f nonlinear in u, so the lambda'f Hessian term is active.
  for (const std::string name : {"chen-allgower", "nevistic-primbs", "orbital"}) {
    const Problem prob = make_problem(name);
    const LqrSolution lqr = lqr_at_origin(prob);
    // V = x'Px plus a cubic perturbation (the shape of an AVI iterate).
    auto basis = std::make_shared<MonomialBasis>(prob.nx(), std::vector<int>{2, 3});
    Vector w = Vector::Zero(basis->size());
    for (int k = 0; k < basis->size(); ++k) {
      int a = -1, b = -1;
      for (int j = 0; j < prob.nx(); ++j) {
        for (int e = 0; e < basis->exponents()(k, j); ++e) (a < 0 ? a : b) = j;
      }
      if (basis->degree(k) == 2) w(k) = (a == b ? 1.0 : 2.0) * lqr.P(a, b);
      if (basis->degree(k) == 3) w(k) = 0.1 * lqr.P(0, 0) * ((k % 3) - 1.0);
    }
    const BasisTerminalCost V(basis, w);
    const GreedySolver s(prob, V);
    GreedyWorkspace ws(prob.nx(), prob.nu());
    SeededGenerator sampler(4);
    const Box& sb = prob.system->state_box();
    const Matrix X =
        uniform_points(sampler, Box{0.2 * sb.lower.cwiseMax(-1.0), 0.2 * sb.upper.cwiseMin(1.0)}, 5);
    for (Eigen::Index j = 0; j < X.cols(); ++j) {
      Vector u = Vector::Zero(prob.nu());
      const Vector x = X.col(j);
      const GreedyResult r = s.solve(x, u, ws);
      ASSERT_TRUE(r.converged()) << name << " " << to_string(r.status);
      EXPECT_LE(r.iterations, 8) << name;
      const auto [g, H] = fd_derivatives(s, x, u, 1e-4);
      EXPECT_LE(g.norm(), 1e-6 * (1 + std::abs(r.objective))) << name;
      EXPECT_GT(Eigen::SelfAdjointEigenSolver<Matrix>(0.5 * (H + H.transpose())).eigenvalues().minCoeff(),
                0.0);
      EXPECT_NEAR(r.objective, s.objective(x, u, ws), 1e-14 * (1 + std::abs(r.objective)));
    }
  }
}

// x+ = x + sin(u): strongly nonlinear in u, with exact derivatives by hand.
class SineInput final : public System {
 public:
  SineInput() : System("sine-input", 1, 1, Box::uniform(1, -10, 10), Box::uniform(1, -10, 10), {}) {}
  void step(const VectorView& x, const VectorView& u, VectorOut xn) const override {
    xn(0) = x(0) + std::sin(u(0));
  }
  void linearize(const VectorView& x, const VectorView& u, VectorOut xn, MatrixOut A,
                 MatrixOut B) const override {
    step(x, u, xn);
    A(0, 0) = 1.0;
    B(0, 0) = std::cos(u(0));
  }
  void lambda_hessian(const VectorView&, const VectorView& u, const VectorView& lambda,
                      MatrixOut H) const override {
    H.setZero();
    H(1, 1) = -lambda(0) * std::sin(u(0));
  }
};

TEST(Greedy, ExactHessianGivesNewtonConvergenceForInputNonlinearModels) {
  // J(u) = u^2 + 10 (1 + sin u)^2. With the lambda'f_uu term Newton converges quadratically (6 steps
  // from u = 0); the Gauss-Newton Hessian 2R + B'HessV B alone needs 26 steps to the same tolerance.
  const Problem prob{std::make_shared<SineInput>(),
                     StageCost(Matrix::Identity(1, 1), Matrix::Identity(1, 1))};
  const QuadraticTerminalCost V(Matrix::Constant(1, 1, 10.0));
  const GreedySolver s(prob, V);
  GreedyWorkspace ws(1, 1);
  Vector x = Vector::Ones(1), u = Vector::Zero(1);
  const GreedyResult r = s.solve(x, u, ws);
  ASSERT_TRUE(r.converged()) << to_string(r.status);
  EXPECT_LE(r.iterations, 7);
  EXPECT_NEAR(2 * u(0) + 20 * (1 + std::sin(u(0))) * std::cos(u(0)), 0.0, 1e-12);
}

TEST(Greedy, RegularisesIndefiniteHessians) {
  // x+ = 2x + u, V(x) = x^3: J(u) = x^2 + u^2 + (2x + u)^3 has a local minimum at
  // u = (-(2 + 12x) + sqrt((2 + 12x)^2 - 144x^2)) / 6 (J' = 3u^2 + (2 + 12x)u + 12x^2 = 0, J'' > 0) and a
  // local maximum at the other root; starting between the maximum and the inflection point (J'' < 0,
  // J' < 0) forces the mu I regularisation while the descent direction points to the minimum.
  const Problem prob = make_problem("linear-scalar");
  auto basis = std::make_shared<MonomialBasis>(1, std::vector<int>{3});
  const BasisTerminalCost V(basis, Vector::Ones(1));
  const GreedySolver s(prob, V);
  GreedyWorkspace ws(1, 1);
  Vector x(1), u(1);
  x << 0.05;
  u << -0.7;  // J''(u) = 2 + 6(2x + u) = -1.6 here
  const GreedyResult r = s.solve(x, u, ws);
  ASSERT_TRUE(r.converged()) << to_string(r.status);
  const double b = 2 + 12 * x(0), c = 12 * x(0) * x(0);
  EXPECT_NEAR(u(0), (-b + std::sqrt(b * b - 4 * 3 * c)) / 6, 1e-12);
}

TEST(Greedy, ReportsTroubleAsStatus) {
  // V(x) = -2x^2 with x+ = 2x + u: J(u) = x^2 + u^2 - 2(2x + u)^2 is concave and unbounded below, so
  // there is no minimiser; the solver must stop with a status, not throw.
  const Problem prob = make_problem("linear-scalar");
  const QuadraticTerminalCost V(Matrix::Constant(1, 1, -2.0));
  GreedySettings settings;
  settings.max_iterations = 20;
  const GreedySolver s(prob, V, settings);
  GreedyWorkspace ws(1, 1);
  Vector x(1), u = Vector::Zero(1);
  x << 0.3;
  GreedyResult r;
  EXPECT_NO_THROW(r = s.solve(x, u, ws));
  EXPECT_FALSE(r.converged());
  EXPECT_THROW(s.solve(Vector::Zero(2), u, ws), Error);
  GreedySettings bad;
  bad.step_tol = 0.0;
  EXPECT_THROW(GreedySolver(prob, V, bad), Error);
}

TEST(Greedy, BatchMatchesSingleSolves) {
  const Problem prob = make_problem("orbital");
  const QuadraticTerminalCost V(lqr_at_origin(prob).P);
  SeededGenerator sampler(9);
  const Matrix X = uniform_points(sampler, Box::uniform(4, -0.12, 0.12), 37);
  const GreedyBatch batch = solve_greedy_batch(prob, V, X);
  EXPECT_EQ(batch.failures, 0);
  const GreedySolver s(prob, V);
  GreedyWorkspace ws(4, 2);
  for (Eigen::Index j = 0; j < X.cols(); ++j) {
    Vector u = Vector::Zero(2);
    const GreedyResult r = s.solve(X.col(j), u, ws);
    EXPECT_EQ(u, Vector(batch.u.col(j)));
    EXPECT_EQ(r.objective, batch.objective(j));
  }
}

}  // namespace
}  // namespace tcbench
