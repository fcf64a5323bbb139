// RiccatiOcpSolver against closed forms and against the Ipopt back end: linear-quadratic problems vs. the
// finite-horizon Riccati recursion computed here, every catalog system vs. IpoptOcpSolver (status,
// objective, KKT residual), closed loops with both back ends, faults as statuses, and the iterate's sign
// conventions. (Parallel solves equal serial ones on both back ends: concurrency_test.cpp.)
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <cmath>
#include <memory>

#include "tcbench/closed_loop.hpp"
#include "tcbench/error.hpp"
#include "tcbench/lqr.hpp"
#include "tcbench/ocp/ipopt_solver.hpp"
#include "tcbench/ocp/riccati_solver.hpp"
#include "tcbench/systems/catalog.hpp"
#include "tcbench/systems/linear.hpp"
#include "tcbench/terminal/strategy.hpp"

namespace tcbench {
namespace {

Vector vec(std::initializer_list<double> v) {
  Vector out(static_cast<Eigen::Index>(v.size()));
  Eigen::Index i = 0;
  for (double d : v) out(i++) = d;
  return out;
}

double relative_difference(double a, double b) { return std::abs(a - b) / std::max(std::abs(b), 1e-300); }

// ---------------------------------------------------------------------------------------------------
// Linear-quadratic problems without active bounds: the closed-form finite-horizon solution.

struct FiniteHorizonLqr {
  std::vector<Matrix> K;  // u_k = K[k] x_k
  Matrix P0;              // optimal value x0' P0 x0
};

// Backward recursion P_N = Pf, P_k = Q + A'P A + A'P B K_k, K_k = -(R + B'PB)^{-1} B'PA, for
// l = x'Qx + u'Ru and V_f = x'Pf x (no factor 1/2 anywhere, as in tcbench's costs).
FiniteHorizonLqr finite_horizon_lqr(const Matrix& A, const Matrix& B, const Matrix& Q, const Matrix& R,
                                    const Matrix& Pf, int N) {
  FiniteHorizonLqr out;
  out.K.resize(static_cast<std::size_t>(N));
  Matrix P = Pf;
  for (int k = N - 1; k >= 0; --k) {
    const Matrix S = R + B.transpose() * P * B;
    const Matrix K = -S.ldlt().solve(B.transpose() * P * A);
    P = Q + A.transpose() * P * A + A.transpose() * P * B * K;
    P = 0.5 * (P + P.transpose()).eval();
    out.K[static_cast<std::size_t>(k)] = K;
  }
  out.P0 = P;
  return out;
}

struct LqCase {
  std::string name;
  Problem problem;
  Vector x0;
};

std::vector<LqCase> lq_cases() {
  std::vector<LqCase> cases;
  cases.push_back({"linear-scalar", make_problem("linear-scalar"), vec({0.7})});
  cases.push_back({"double-integrator", make_problem("double-integrator"), vec({1.0, -0.5})});
  // Boxes widened so that no bound is active.
  cases.push_back({"linear-orbital", make_problem("linear-orbital", {{"x_max", 100.0}, {"u_max", 100.0}}),
                   vec({0.4, -0.4, 0.1, 0.0})});
  // nx = 3, nu = 2 is not a compiled-in shape: this case runs the dynamic-size recursion.
  Matrix A(3, 3), B(3, 2), Q(3, 3);
  A << 1.1, 0.2, 0.0, 0.0, 0.9, 0.3, 0.1, 0.0, 1.05;
  B << 0.5, 0.0, 0.1, 1.0, 0.0, 0.3;
  Q << 2.0, 0.3, 0.0, 0.3, 1.0, 0.1, 0.0, 0.1, 0.5;
  cases.push_back(
      {"linear-3x2",
       Problem{make_linear_system("linear-3x2", A, B, Box::uniform(3, -100, 100), Box::uniform(2, -100, 100)),
               StageCost(Q, (Matrix(2, 2) << 0.5, 0.1, 0.1, 0.8).finished())},
       vec({1.0, -2.0, 0.5})});
  return cases;
}

class LinearQuadratic : public ::testing::TestWithParam<int> {};

TEST_P(LinearQuadratic, SolutionIsTheFiniteHorizonRiccatiSolution) {
  const int N = GetParam();
  for (const auto& c : lq_cases()) {
    SCOPED_TRACE(c.name + " N=" + std::to_string(N));
    const auto [A, B] = linearize_at_origin(*c.problem.system);
    const Matrix& Q = c.problem.cost.Q();
    const Matrix& R = c.problem.cost.R();
    const Matrix Pf = 0.3 * Matrix::Identity(c.problem.nx(), c.problem.nx());
    const FiniteHorizonLqr lqr = finite_horizon_lqr(A, B, Q, R, Pf, N);
    RiccatiOcpSolver solver;
    const OcpSolution s = solver.solve(c.problem, QuadraticTerminalCost(Pf), c.x0, N);
    ASSERT_EQ(s.status, SolveStatus::kSuccess);
    EXPECT_LE(solver.last_stats().kkt_error, SolverSettings{}.tol);
    const double value = c.x0.dot(lqr.P0 * c.x0);
    EXPECT_LE(relative_difference(s.objective, value), 1e-9) << s.objective << " vs " << value;
    Vector x = c.x0;
    for (int k = 0; k < N; ++k) {
      const Vector u = lqr.K[static_cast<std::size_t>(k)] * x;
      EXPECT_LE((s.u.col(k) - u).cwiseAbs().maxCoeff(), 1e-7 * std::max(1.0, u.norm())) << "k=" << k;
      EXPECT_LE((s.x.col(k) - x).cwiseAbs().maxCoeff(), 1e-7 * std::max(1.0, x.norm())) << "k=" << k;
      x = A * x + B * u;
    }
    EXPECT_LE((s.x.col(N) - x).cwiseAbs().maxCoeff(), 1e-7 * std::max(1.0, x.norm()));
  }
}

TEST_P(LinearQuadratic, WithTheDareTerminalCostTheFirstInputIsTheLqrLaw) {
  const int N = GetParam();
  for (const auto& c : lq_cases()) {
    SCOPED_TRACE(c.name + " N=" + std::to_string(N));
    const LqrSolution lqr = lqr_at_origin(c.problem);
    RiccatiOcpSolver solver;
    const OcpSolution s = solver.solve(c.problem, QuadraticTerminalCost(lqr.P), c.x0, N);
    ASSERT_EQ(s.status, SolveStatus::kSuccess);
    const Vector u = lqr.K * c.x0;
    EXPECT_LE((s.u.col(0) - u).cwiseAbs().maxCoeff(), 1e-7 * std::max(1.0, u.norm()));
    EXPECT_LE(relative_difference(s.objective, c.x0.dot(lqr.P * c.x0)), 1e-9);
  }
}

INSTANTIATE_TEST_SUITE_P(Horizons, LinearQuadratic, ::testing::Values(1, 5, 20));

// ---------------------------------------------------------------------------------------------------
// Every catalog system against the Ipopt back end.

// Initial states inside X from suites/systems.toml (from which the OCPs are feasible), plus half of each.
std::vector<Vector> catalog_states(const std::string& system) {
  std::vector<Vector> base;
  if (system == "orbital" || system == "linear-orbital") {
    base = {vec({0.4, -0.4, 0, 0}), vec({0.3, 0.2, 0, 0}), vec({-0.2, 0.35, 0, 0})};
  } else if (system == "chen-allgower") {
    base = {vec({-0.68, -0.86}), vec({-0.5, 0.5}), vec({0.4, -0.4})};
  } else if (system == "nevistic-primbs") {
    base = {vec({1.0, -1.0}), vec({-0.5, 0.8})};
  } else if (system == "quadruple-tank") {
    base = {vec({2.0, 2.0, 1.0, 1.0}), vec({-3.0, -3.0, 0.5, 0.5})};
  } else if (system == "linear-scalar") {
    base = {vec({1.0}), vec({-5.0})};
  } else if (system == "double-integrator") {
    base = {vec({5.0, -2.0}), vec({-3.0, 1.0})};
  }
  const std::size_t n = base.size();
  for (std::size_t i = 0; i < n; ++i) base.push_back(0.5 * base[i]);
  return base;
}

// One solve with both back ends: same status, objectives equal to 1e-8, KKT residual below tol.
void expect_same_solve(const Problem& p, const TerminalCost& terminal, const Vector& x0, int N) {
  IpoptOcpSolver ipopt;
  RiccatiOcpSolver riccati;
  const OcpSolution a = ipopt.solve(p, terminal, x0, N);
  const OcpSolution b = riccati.solve(p, terminal, x0, N);
  ASSERT_EQ(a.status, b.status) << to_string(a.status) << " vs " << to_string(b.status);
  ASSERT_TRUE(is_usable(b.status)) << to_string(b.status);
  EXPECT_LE(relative_difference(b.objective, a.objective), 1e-8) << b.objective << " vs " << a.objective;
  EXPECT_LE((b.u - a.u).cwiseAbs().maxCoeff(), 1e-6);
  if (b.status == SolveStatus::kSuccess) {
    EXPECT_LE(riccati.last_stats().kkt_error, SolverSettings{}.tol);
  }
  EXPECT_EQ(b.x.col(0), x0);
  EXPECT_EQ(b.iterations, riccati.last_stats().iterations);
  EXPECT_GE(b.iterations, 1);
  EXPECT_EQ(b.mumps_wait_s, 0.0);
  EXPECT_FALSE(b.warm_started);
}

TEST(RiccatiVsIpopt, EveryCatalogSystemSeveralStatesAndHorizons) {
  for (const auto& info : system_catalog()) {
    const Problem p = make_problem(info.name);
    const std::vector<Vector> states = catalog_states(info.name);
    ASSERT_FALSE(states.empty()) << "no initial states for catalog system " << info.name;
    const ZeroTerminalCost zero;
    const QuadraticTerminalCost lqr(lqr_at_origin(p).P);
    for (const Vector& x0 : states) {
      ASSERT_TRUE(p.system->state_box().contains(x0));
      for (int N : {3, 10, 25}) {
        SCOPED_TRACE(info.name + " N=" + std::to_string(N) + " x0=" + std::to_string(x0(0)));
        expect_same_solve(p, zero, x0, N);
        expect_same_solve(p, lqr, x0, N);
      }
    }
  }
}

TEST(RiccatiVsIpopt, LearnedTerminalCostOnOrbital) {
  const Problem p = make_problem("orbital");
  const TrainedTerminal avi = make_strategy("avi")->train(p);
  for (const Vector& x0 : catalog_states("orbital")) {
    for (int N : {5, 20}) {
      SCOPED_TRACE("N=" + std::to_string(N) + " x0=" + std::to_string(x0(0)));
      expect_same_solve(p, *avi.cost, x0, N);
    }
  }
}

// Negative curvature (the chen-allgower dynamics far from the origin; a concave terminal cost on a
// bounded linear system): the sweep's Cholesky fails, delta_w is raised, and the iterates still follow
// Ipopt's, whose MUMPS inertia test triggers the same corrections.
TEST(RiccatiVsIpopt, InertiaCorrectionWhereTheHessianIsIndefinite) {
  const Problem chen = make_problem("chen-allgower");
  Matrix A(2, 2), B(2, 1);
  A << 1, 0.1, 0, 1;
  B << 0, 0.1;
  const Problem lin{make_linear_system("lin", A, B, Box::uniform(2, -1, 1), Box::uniform(1, -1, 1)),
                    StageCost(Matrix::Identity(2, 2), 0.01 * Matrix::Identity(1, 1))};
  const QuadraticTerminalCost concave(-5.0 * Matrix::Identity(2, 2));
  const ZeroTerminalCost zero;
  struct Case {
    const Problem* p;
    const TerminalCost* terminal;
    Vector x0;
    int N;
  };
  for (const Case& c :
       {Case{&chen, &zero, vec({-3.536829, 3.3768}), 15}, Case{&chen, &zero, vec({2.455069, -0.416401}), 15},
        Case{&lin, &concave, vec({0.3, -0.2}), 5}, Case{&lin, &concave, vec({0.3, -0.2}), 10}}) {
    SCOPED_TRACE(c.p->name() + " N=" + std::to_string(c.N));
    IpoptOcpSolver ipopt;
    RiccatiOcpSolver riccati;
    const OcpSolution a = ipopt.solve(*c.p, *c.terminal, c.x0, c.N);
    const OcpSolution b = riccati.solve(*c.p, *c.terminal, c.x0, c.N);
    ASSERT_EQ(b.status, SolveStatus::kSuccess);
    ASSERT_EQ(a.status, b.status);
    EXPECT_GE(riccati.last_stats().inertia_corrections, 1);
    EXPECT_GT(riccati.last_stats().last_delta_w, 0.0);
    EXPECT_LE(relative_difference(b.objective, a.objective), 1e-8);
    EXPECT_EQ(a.iterations, b.iterations);
  }
}

// ---------------------------------------------------------------------------------------------------
// The iterate: Ipopt's layout and signs, and warm starts across back ends.

// grad obj + J'lambda - z_L + z_U at the returned iterate, computed here from the model.
Vector lagrangian_gradient(const Problem& p, const TerminalCost& terminal, const OcpSolution& s) {
  const int nx = p.nx(), nu = p.nu(), nb = nx + nu, N = s.horizon;
  const PrimalDual& it = s.iterate;
  Vector r = -it.z_lower + it.z_upper;
  Vector f(nx), gx(nx), gu(nu);
  Matrix A(nx, nx), B(nx, nu);
  for (int k = 0; k < N; ++k) {
    p.system->linearize(s.x.col(k), s.u.col(k), f, A, B);
    p.cost.gradient(s.x.col(k), s.u.col(k), gx, gu);
    const Vector lam = it.lambda.segment(k * nx, nx);
    r.segment(k * nb, nu) += gu + B.transpose() * lam;
    if (k > 0) r.segment((k - 1) * nb + nu, nx) += gx + A.transpose() * lam;
    r.segment(k * nb + nu, nx) -= lam;  // g_k = f - x_{k+1}
  }
  terminal.gradient(s.x.col(N), gx);
  r.segment((N - 1) * nb + nu, nx) += gx;
  return r;
}

TEST(RiccatiIterate, HasTheIpoptLayoutAndSigns) {
  const Problem p = make_problem("orbital");
  const ZeroTerminalCost terminal;
  const Vector x0 = vec({0.3, -0.3, 0.45, 0.45});  // inputs saturate: bound multipliers are active
  IpoptOcpSolver ipopt;
  RiccatiOcpSolver riccati;
  const OcpSolution a = ipopt.solve(p, terminal, x0, 10);
  const OcpSolution b = riccati.solve(p, terminal, x0, 10);
  ASSERT_EQ(b.status, SolveStatus::kSuccess);
  ASSERT_EQ(b.iterate.z.size(), a.iterate.z.size());
  ASSERT_EQ(b.iterate.lambda.size(), a.iterate.lambda.size());
  EXPECT_GE(b.u.cwiseAbs().maxCoeff(), 2.0 - 1e-6);
  EXPECT_LE(lagrangian_gradient(p, terminal, b).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_GE(b.iterate.z_lower.minCoeff(), 0.0);
  EXPECT_GE(b.iterate.z_upper.minCoeff(), 0.0);
  EXPECT_EQ(b.iterate.z_lower.tail(4).cwiseAbs().maxCoeff(), 0.0);  // x_N is free
  EXPECT_EQ(b.iterate.z_upper.tail(4).cwiseAbs().maxCoeff(), 0.0);
  // Same multipliers as Ipopt (they are unique here: the active bounds are linearly independent).
  EXPECT_LE((b.iterate.lambda - a.iterate.lambda).cwiseAbs().maxCoeff(), 1e-5 * a.iterate.lambda.norm());
  EXPECT_LE((b.iterate.z_upper - a.iterate.z_upper).cwiseAbs().maxCoeff(), 1e-5 * a.iterate.z_upper.norm());
}

TEST(RiccatiIterate, WarmStartsWorkAcrossBackEnds) {
  const Problem p = make_problem("orbital");
  const QuadraticTerminalCost terminal(lqr_at_origin(p).P);
  const Vector x0 = vec({0.4, -0.4, 0, 0});
  IpoptOcpSolver ipopt;
  RiccatiOcpSolver riccati;
  for (OcpSolver* first : {static_cast<OcpSolver*>(&ipopt), static_cast<OcpSolver*>(&riccati)}) {
    const OcpSolution s0 = first->solve(p, terminal, x0, 20);
    ASSERT_EQ(s0.status, SolveStatus::kSuccess);
    const Vector x1 = s0.x.col(1);
    const PrimalDual warm = shift_warm_start(s0, *p.system);
    const OcpSolution w = riccati.solve(p, terminal, x1, 20, &warm);
    const OcpSolution c = riccati.solve(p, terminal, x1, 20);
    ASSERT_EQ(w.status, SolveStatus::kSuccess);
    EXPECT_TRUE(w.warm_started);
    EXPECT_LT(w.iterations, c.iterations);
    EXPECT_LE(relative_difference(w.objective, c.objective), 1e-8);
    // The same warm start into the Ipopt back end gives the same solution.
    const OcpSolution wi = ipopt.solve(p, terminal, x1, 20, &warm);
    EXPECT_LE(relative_difference(w.objective, wi.objective), 1e-8);
  }
  // A warm start of another horizon is ignored, not an error.
  const OcpSolution s5 = riccati.solve(p, terminal, x0, 5);
  const PrimalDual warm5 = shift_warm_start(s5, *p.system);
  const OcpSolution s = riccati.solve(p, terminal, x0, 8, &warm5);
  EXPECT_EQ(s.status, SolveStatus::kSuccess);
  EXPECT_FALSE(s.warm_started);
}

// ---------------------------------------------------------------------------------------------------
// Closed loops with both back ends.

TEST(RiccatiClosedLoop, SameOutcomeAsIpopt) {
  struct Case {
    std::string system;
    Vector x0;
    std::string strategy;
    int N;
  };
  const std::vector<Case> cases = {
      {"orbital", vec({0.4, -0.4, 0, 0}), "lqr", 10},     {"orbital", vec({0.4, -0.4, 0, 0}), "lqr", 40},
      {"orbital", vec({0.4, -0.4, 0, 0}), "none", 10},    {"orbital", vec({0.4, -0.4, 0, 0}), "none", 40},
      {"orbital", vec({0.3, 0.2, 0, 0}), "lqr", 10},      {"chen-allgower", vec({-0.68, -0.86}), "lqr", 10},
      {"chen-allgower", vec({-0.68, -0.86}), "none", 40}, {"chen-allgower", vec({-0.5, 0.5}), "none", 10},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.system + "/" + c.strategy + " N=" + std::to_string(c.N));
    const Problem p = make_problem(c.system);
    const TrainedTerminal t = make_strategy(c.strategy)->train(p);
    ClosedLoopSettings settings;
    IpoptOcpSolver ipopt;
    RiccatiOcpSolver riccati;
    const ClosedLoopResult a = simulate_closed_loop(p, *t.cost, ipopt, c.x0, c.N, settings);
    const ClosedLoopResult b = simulate_closed_loop(p, *t.cost, riccati, c.x0, c.N, settings);
    EXPECT_EQ(to_string(a.status), to_string(b.status));
    EXPECT_LE(relative_difference(b.closed_loop_cost, a.closed_loop_cost), 1e-6)
        << b.closed_loop_cost << " vs " << a.closed_loop_cost;
    EXPECT_EQ(a.solver_failures, b.solver_failures);
    EXPECT_EQ(a.first_converged_step, b.first_converged_step);
    ASSERT_EQ(a.steps.size(), b.steps.size());
  }
}

// ---------------------------------------------------------------------------------------------------
// Faults are statuses.

TEST(RiccatiFaults, StatesOutsideTheModelsDomainAreInvalidNumbers) {
  // Negative tank levels: sqrt of a negative number in the dynamics.
  const Problem tank = make_problem("quadruple-tank");
  const Vector negative = tank.system->state_box().lower - Vector::Constant(4, 20.0);
  RiccatiOcpSolver riccati;
  IpoptOcpSolver ipopt;
  EXPECT_EQ(riccati.solve(tank, ZeroTerminalCost(), negative, 10).status,
            SolveStatus::kInvalidNumberDetected);
  EXPECT_EQ(ipopt.solve(tank, ZeroTerminalCost(), negative, 10).status, SolveStatus::kInvalidNumberDetected);
  // The orbital model's singularity r = 0 (x1 = -1, admitted by x_max = 1.5).
  const Problem orbital = make_problem("orbital", {{"x_max", 1.5}});
  const QuadraticTerminalCost lqr(lqr_at_origin(orbital).P);
  const Vector singular = vec({-1, 0, 0, 0});
  EXPECT_EQ(riccati.solve(orbital, lqr, singular, 5).status, SolveStatus::kInvalidNumberDetected);
  EXPECT_EQ(ipopt.solve(orbital, lqr, singular, 5).status, SolveStatus::kInvalidNumberDetected);
  // In a closed loop: the first solve fails with no plan to fall back on, so the loop stops.
  const ClosedLoopResult r = simulate_closed_loop(orbital, lqr, riccati, singular, 5, ClosedLoopSettings{});
  EXPECT_EQ(r.status, ClosedLoopStatus::kStopped);
  EXPECT_EQ(r.solver_failures, 1);
}

TEST(RiccatiFaults, IterationAndTimeLimits) {
  const Problem p = make_problem("orbital");
  const Vector x0 = vec({0.4, -0.4, 0, 0});
  SolverSettings one_iteration;
  one_iteration.max_iter = 1;
  RiccatiOcpSolver limited(one_iteration);
  const OcpSolution s = limited.solve(p, ZeroTerminalCost(), x0, 10);
  EXPECT_EQ(s.status, SolveStatus::kMaxIterations);
  EXPECT_EQ(s.iterations, 1);
  EXPECT_EQ(s.x.cols(), 11);  // the last iterate is still reported
  SolverSettings no_time;
  no_time.max_cpu_time = 1e-9;
  RiccatiOcpSolver timed(no_time);
  EXPECT_EQ(timed.solve(p, ZeroTerminalCost(), x0, 10).status, SolveStatus::kMaxCpuTime);
}

TEST(RiccatiFaults, BadInputsAndSettings) {
  const Problem p = make_problem("orbital");
  RiccatiOcpSolver solver;
  EXPECT_EQ(solver.solve(p, ZeroTerminalCost(), vec({std::nan(""), 0, 0, 0}), 5).status,
            SolveStatus::kInvalidInput);
  EXPECT_EQ(solver.solve(p, ZeroTerminalCost(), vec({0, 0}), 5).status, SolveStatus::kInvalidInput);
  EXPECT_THROW((void)solver.solve(p, ZeroTerminalCost(), vec({0, 0, 0, 0}), 0), Error);
  SolverSettings bad;
  bad.tol = -1.0;
  EXPECT_THROW(RiccatiOcpSolver{bad}, Error);
  RiccatiSettings bad_riccati;
  bad_riccati.max_second_order_corrections = -1;
  EXPECT_THROW((RiccatiOcpSolver{SolverSettings{}, bad_riccati}), Error);
  EXPECT_NE(bad_riccati.validate()->find("max_second_order_corrections"), std::string::npos);
}

// Initial states from which the state constraints cannot be met over the horizon: the line search fails,
// the restoration phase minimises the constraint violation and converges to an infeasible point, as
// Ipopt's does. (chen-allgower's nonlinear dynamics; a double integrator whose velocity cannot be stopped
// inside the box.)
TEST(RiccatiFaults, LocallyInfeasibleProblemsAreDetectedAsIpoptDetectsThem) {
  Matrix A(2, 2), B(2, 1);
  A << 1, 0.1, 0, 1;
  B << 0, 0.1;
  const Problem lin{make_linear_system("lin", A, B, Box::uniform(2, -1, 1), Box::uniform(1, -1, 1)),
                    StageCost(Matrix::Identity(2, 2), Matrix::Identity(1, 1))};
  const Problem chen = make_problem("chen-allgower");
  struct Case {
    const Problem* p;
    Vector x0;
    int N;
  };
  for (const Case& c : {Case{&lin, vec({0.9, 0.9}), 10}, Case{&chen, vec({1.8, 2.55}), 20}}) {
    SCOPED_TRACE(c.p->name());
    RiccatiOcpSolver riccati;
    IpoptOcpSolver ipopt;
    const OcpSolution b = riccati.solve(*c.p, ZeroTerminalCost(), c.x0, c.N);
    EXPECT_EQ(b.status, SolveStatus::kInfeasible);
    EXPECT_EQ(ipopt.solve(*c.p, ZeroTerminalCost(), c.x0, c.N).status, SolveStatus::kInfeasible);
    EXPECT_EQ(riccati.last_stats().restorations, 1);
    EXPECT_GT(riccati.last_stats().restoration_iterations, 0);
    EXPECT_GT(riccati.last_stats().primal_infeasibility, 1e-2);
  }
}

// A warm start that puts x_1 on its bound: the line search fails at once, and the restoration phase
// finds a point the filter accepts, from which the regular phase converges to Ipopt's solution (found
// in a closed loop on nevistic-primbs, N = 3, where it happens at step 7).
TEST(RiccatiFaults, RestorationPhaseRecoversFromABadWarmStart) {
  const Problem p = make_problem("nevistic-primbs");
  const ZeroTerminalCost terminal;
  Vector x = vec({1.0, -1.0});
  RiccatiOcpSolver riccati;
  OcpSolution s = riccati.solve(p, terminal, x, 3);
  for (int k = 1; k < 7; ++k) {
    const PrimalDual warm = shift_warm_start(s, *p.system);
    x = p.system->f(x, s.u.col(0));
    s = riccati.solve(p, terminal, x, 3, &warm);
    ASSERT_EQ(s.status, SolveStatus::kSuccess) << "step " << k;
  }
  const PrimalDual warm = shift_warm_start(s, *p.system);
  x = p.system->f(x, s.u.col(0));
  const OcpSolution b = riccati.solve(p, terminal, x, 3, &warm);
  IpoptOcpSolver ipopt;
  const OcpSolution a = ipopt.solve(p, terminal, x, 3, &warm);
  ASSERT_EQ(a.status, SolveStatus::kSuccess);
  ASSERT_EQ(b.status, SolveStatus::kSuccess);
  EXPECT_EQ(riccati.last_stats().restorations, 1);
  EXPECT_LE(relative_difference(b.objective, a.objective), 1e-8);
}

}  // namespace
}  // namespace tcbench
