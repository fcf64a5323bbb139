// The OCP solver against closed forms: on unconstrained linear-quadratic problems with V_f = x'Px
// (P the DARE solution), the MPC law is the LQR law u0 = Kx and the optimal value is x0'Px0 for every N.
#include <gtest/gtest.h>

#include "tcbench/error.hpp"
#include "tcbench/lqr.hpp"
#include "tcbench/ocp/ipopt_solver.hpp"
#include "tcbench/ocp/mumps_lock.hpp"
#include "tcbench/systems/catalog.hpp"

namespace tcbench {
namespace {

struct LqCase {
  std::string system;
  ParameterOverrides overrides;
  std::vector<double> x0;
};

class UnconstrainedLq : public ::testing::TestWithParam<int> {};

TEST_P(UnconstrainedLq, FirstInputIsLqrGainAndValueIsQuadratic) {
  const int N = GetParam();
  const std::vector<LqCase> cases = {
      {"linear-scalar", {}, {0.7}},
      {"double-integrator", {}, {1.0, -0.5}},
      // Boxes widened so that no constraint is active: the problem is then truly unconstrained.
      {"linear-orbital", {{"x_max", 100.0}, {"u_max", 100.0}}, {0.4, -0.4, 0.1, 0.0}},
  };
  for (const auto& c : cases) {
    const Problem p = make_problem(c.system, c.overrides);
    const LqrSolution lqr = lqr_at_origin(p);
    const QuadraticTerminalCost terminal(lqr.P);
    const Vector x0 = Eigen::Map<const Vector>(c.x0.data(), static_cast<Eigen::Index>(c.x0.size()));
    IpoptOcpSolver solver;
    const OcpSolution s = solver.solve(p, terminal, x0, N);
    ASSERT_EQ(s.status, SolveStatus::kSuccess) << c.system;
    const Vector u_lqr = lqr.K * x0;
    EXPECT_LE((s.u.col(0) - u_lqr).cwiseAbs().maxCoeff(), 1e-6) << c.system << " N=" << N;
    EXPECT_NEAR(s.objective, x0.dot(lqr.P * x0), 1e-6 * x0.dot(lqr.P * x0)) << c.system << " N=" << N;
    // The predicted trajectory follows the LQR closed loop all the way.
    Vector x = x0;
    for (int k = 0; k < N; ++k) x = p.system->f(x, lqr.K * x);
    EXPECT_LE((s.x.col(N) - x).norm(), 1e-6) << c.system;
  }
}

INSTANTIATE_TEST_SUITE_P(Horizons, UnconstrainedLq, ::testing::Values(1, 5, 20));

TEST(OcpSolver, WarmStartReachesTheSameSolutionInFewerIterations) {
  const Problem p = make_problem("orbital");
  const QuadraticTerminalCost terminal(lqr_at_origin(p).P);
  Vector x0(4);
  x0 << 0.4, -0.4, 0.0, 0.0;
  IpoptOcpSolver solver;
  const OcpSolution first = solver.solve(p, terminal, x0, 10);
  ASSERT_EQ(first.status, SolveStatus::kSuccess);
  const Vector x1 = first.x.col(1);
  const PrimalDual warm = shift_warm_start(first, *p.system);
  const OcpSolution warm_solution = solver.solve(p, terminal, x1, 10, &warm);
  IpoptOcpSolver cold_solver;
  const OcpSolution cold_solution = cold_solver.solve(p, terminal, x1, 10);
  ASSERT_EQ(warm_solution.status, SolveStatus::kSuccess);
  ASSERT_EQ(cold_solution.status, SolveStatus::kSuccess);
  EXPECT_TRUE(warm_solution.warm_started);
  EXPECT_LE((warm_solution.u - cold_solution.u).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_NEAR(warm_solution.objective, cold_solution.objective, 1e-8 * cold_solution.objective);
  EXPECT_LT(warm_solution.iterations, cold_solution.iterations);
}

TEST(OcpSolver, KeepsStateAndInputBoxesAndLeavesTerminalStateFree) {
  const Problem p = make_problem("orbital");
  const ZeroTerminalCost terminal;
  Vector x0(4);
  x0 << 0.3, -0.3, 0.45, 0.45;  // fast start towards the X boundary: the inputs saturate
  IpoptOcpSolver solver;
  const OcpSolution s = solver.solve(p, terminal, x0, 10);
  ASSERT_TRUE(is_usable(s.status)) << to_string(s.status);
  const double tol = 1e-6;
  for (int k = 0; k < 10; ++k) {
    EXPECT_LE(p.system->input_box().violation(s.u.col(k)), tol);
    EXPECT_LE(p.system->state_box().violation(s.x.col(k)), tol);
    EXPECT_LE((s.x.col(k + 1) - p.system->f(s.x.col(k), s.u.col(k))).norm(), 1e-7);
  }
  EXPECT_GE(s.u.cwiseAbs().maxCoeff(), 2.0 - 1e-6);  // saturated somewhere
}

TEST(OcpSolver, NonFiniteInitialStateIsAStatusNotACrash) {
  const Problem p = make_problem("orbital");
  Vector x0(4);
  x0 << std::nan(""), 0.0, 0.0, 0.0;
  IpoptOcpSolver solver;
  EXPECT_EQ(solver.solve(p, ZeroTerminalCost(), x0, 5).status, SolveStatus::kInvalidInput);
}

TEST(OcpSolver, SolvesGoThroughTheMumpsLock) {
  const MumpsLockStats before = mumps_lock_stats_process();
  const Problem p = make_problem("double-integrator");
  IpoptOcpSolver solver;
  Vector x0(2);
  x0 << 1.0, 0.0;
  ASSERT_EQ(solver.solve(p, ZeroTerminalCost(), x0, 3).status, SolveStatus::kSuccess);
  EXPECT_GT(mumps_lock_stats_process().calls, before.calls);
}

TEST(SolverSettings, ValidateNamesTheBadField) {
  SolverSettings s;
  EXPECT_FALSE(s.validate().has_value());
  s.tol = -1.0;
  ASSERT_TRUE(s.validate().has_value());
  EXPECT_NE(s.validate()->find("tol"), std::string::npos);
  s = SolverSettings{};
  s.mu_strategy = "bogus";
  EXPECT_NE(s.validate()->find("mu_strategy"), std::string::npos);
}

// Further Ipopt options are checked against Ipopt's registry before any solve and then applied by
// their registered type (an integer written for a number option is a number).
TEST(SolverSettings, IpoptOptionsAreCheckedAndApplied) {
  EXPECT_EQ(ipopt_option_problem("tol", "1"), std::nullopt);
  EXPECT_EQ(ipopt_option_problem("max_iter", "3"), std::nullopt);
  EXPECT_EQ(ipopt_option_problem("linear_solver", "mumps"), std::nullopt);
  EXPECT_EQ(ipopt_option_problem("max_itr", "3"),
            "unknown Ipopt option 'max_itr' (did you mean 'max_iter'?)");
  EXPECT_EQ(ipopt_option_problem("max_iter", "3.5"), "Ipopt option 'max_iter' takes an integer, got '3.5'");
  EXPECT_EQ(ipopt_option_problem("max_iter", "-2"),
            "Ipopt option 'max_iter' = -2 is outside its valid range");

  SolverSettings s;
  s.ipopt_options["max_itr"] = "3";
  ASSERT_TRUE(s.validate().has_value());
  EXPECT_EQ(*s.validate(), "ipopt: unknown Ipopt option 'max_itr' (did you mean 'max_iter'?)");
  EXPECT_THROW(IpoptOcpSolver{s}, Error);

  // Applied last, over the settings' own max_iter: a cold solve of the orbital OCP stops at 1 iteration.
  s = SolverSettings{};
  s.ipopt_options["max_iter"] = "1";
  IpoptOcpSolver solver(s);
  const Problem p = make_problem("orbital");
  Vector x0(4);
  x0 << 0.4, -0.4, 0.0, 0.0;
  const OcpSolution sol = solver.solve(p, ZeroTerminalCost(), x0, 10);
  EXPECT_EQ(sol.status, SolveStatus::kMaxIterations);
  EXPECT_EQ(sol.iterations, 1);
}

}  // namespace
}  // namespace tcbench
