// Closed loops against invariants: constraints hold, the MPC value decreases, failures are recorded.
#include <gtest/gtest.h>

#include <limits>

#include "tcbench/closed_loop.hpp"
#include "tcbench/error.hpp"
#include "tcbench/lqr.hpp"
#include "tcbench/ocp/ipopt_solver.hpp"
#include "tcbench/reference.hpp"
#include "tcbench/systems/catalog.hpp"

namespace tcbench {
namespace {

Vector orbital_x0() {
  Vector x0(4);
  x0 << 0.4, -0.4, 0.0, 0.0;
  return x0;
}

TEST(ClosedLoop, OrbitalWithLqrAtN10ConvergesAndKeepsConstraints) {
  const Problem p = make_problem("orbital");
  const QuadraticTerminalCost terminal(lqr_at_origin(p).P);
  IpoptOcpSolver solver;
  ClosedLoopSettings settings;
  settings.steps = 150;
  const ClosedLoopResult r = simulate_closed_loop(p, terminal, solver, orbital_x0(), 10, settings);
  EXPECT_TRUE(r.converged);
  EXPECT_EQ(r.status, ClosedLoopStatus::kConverged);
  EXPECT_EQ(r.solver_failures, 0);
  EXPECT_LE(r.max_constraint_violation, 1e-6);
  EXPECT_GE(r.first_converged_step, 0);
  EXPECT_LT(r.final_state_norm, 1e-3);
  ASSERT_EQ(r.x.cols(), 151);
  for (int k = 0; k < 150; ++k) {
    EXPECT_TRUE(p.system->state_box().contains(r.x.col(k), 1e-6));
    EXPECT_TRUE(p.system->input_box().contains(r.u.col(k), 1e-6));
    EXPECT_NEAR(r.stage_costs(k), p.cost.value(r.x.col(k), r.u.col(k)), 1e-12);
  }
  EXPECT_NEAR(r.closed_loop_cost, r.stage_costs.sum(), 1e-9);
  // Lyapunov decrease of the MPC value: V_N(x(k+1)) <= V_N(x(k)) - alpha l(x(k), u(k)) with alpha > 0.
  for (int k = 0; k + 1 < 150; ++k) {
    EXPECT_LE(r.steps[k + 1].objective - r.steps[k].objective, -0.5 * r.stage_costs(k) + 1e-9)
        << "step " << k;
  }
}

TEST(ClosedLoop, CostRatioAgainstReferenceIsAboutOneForLongHorizons) {
  const Problem p = make_problem("orbital");
  const QuadraticTerminalCost terminal(lqr_at_origin(p).P);
  IpoptOcpSolver solver, reference_solver;
  ClosedLoopSettings settings;
  settings.steps = 150;
  const ClosedLoopResult r = simulate_closed_loop(p, terminal, solver, orbital_x0(), 40, settings);
  const ReferenceResult ref = infinite_horizon_cost(p, reference_solver, orbital_x0());
  ASSERT_EQ(ref.status, SolveStatus::kSuccess);
  EXPECT_LT(ref.terminal_state_norm, 1e-6);
  // The closed loop cannot beat the infinite-horizon optimum by more than the cost it leaves after
  // 150 steps, which is tiny here (||x(150)|| < 1e-3).
  EXPECT_NEAR(r.closed_loop_cost / ref.v_inf, 1.0, 1e-4);
}

// A solver that fails at chosen steps, to exercise the fallback policy deterministically.
class FailingSolver final : public OcpSolver {
 public:
  FailingSolver(OcpSolver& inner, std::vector<int> failing_calls)
      : inner_(inner), failing_(std::move(failing_calls)) {}
  OcpSolution solve(const Problem& problem, const TerminalCost& terminal, const VectorView& x0, int horizon,
                    const PrimalDual* warm) override {
    const int call = calls_++;
    OcpSolution s = inner_.solve(problem, terminal, x0, horizon, warm);
    if (std::find(failing_.begin(), failing_.end(), call) != failing_.end())
      s.status = SolveStatus::kMaxIterations;
    return s;
  }

 private:
  OcpSolver& inner_;
  std::vector<int> failing_;
  int calls_ = 0;
};

TEST(ClosedLoop, FailedSolveUsesShiftedPlanAndIsRecorded) {
  const Problem p = make_problem("orbital");
  const QuadraticTerminalCost terminal(lqr_at_origin(p).P);
  IpoptOcpSolver inner;
  FailingSolver solver(inner, {3, 4});
  ClosedLoopSettings settings;
  settings.steps = 20;
  const ClosedLoopResult r = simulate_closed_loop(p, terminal, solver, orbital_x0(), 10, settings);
  EXPECT_EQ(r.solver_failures, 2);
  EXPECT_EQ(r.status, ClosedLoopStatus::kSolverFailed);
  EXPECT_FALSE(r.converged);
  ASSERT_EQ(r.steps.size(), 20u);
  EXPECT_TRUE(r.steps[3].used_fallback);
  EXPECT_TRUE(r.steps[4].used_fallback);
  EXPECT_EQ(r.steps[3].status, SolveStatus::kMaxIterations);
  EXPECT_FALSE(r.steps[5].used_fallback);
  EXPECT_EQ(r.u.cols(), 20);
}

TEST(ClosedLoop, StopPolicyStopsAtTheFirstFailure) {
  const Problem p = make_problem("orbital");
  const QuadraticTerminalCost terminal(lqr_at_origin(p).P);
  IpoptOcpSolver inner;
  FailingSolver solver(inner, {2});
  ClosedLoopSettings settings;
  settings.steps = 20;
  settings.on_failure = FailurePolicy::kStop;
  const ClosedLoopResult r = simulate_closed_loop(p, terminal, solver, orbital_x0(), 10, settings);
  EXPECT_EQ(r.status, ClosedLoopStatus::kStopped);
  EXPECT_EQ(r.u.cols(), 2);
  EXPECT_EQ(r.steps.size(), 3u);
}

// A solver that always "succeeds" with zero inputs, so that the plant runs open loop; here straight
// into the orbital model's singularity.
class ZeroInputSolver final : public OcpSolver {
 public:
  OcpSolution solve(const Problem& problem, const TerminalCost&, const VectorView& x0, int horizon,
                    const PrimalDual*) override {
    OcpSolution s;
    s.status = SolveStatus::kSuccess;
    s.horizon = horizon;
    s.u = Matrix::Zero(problem.nu(), horizon);
    s.x = Matrix::Zero(problem.nx(), horizon + 1);
    s.x.col(0) = x0;
    return s;
  }
};

TEST(ClosedLoop, AStateOutsideTheModelsDomainEndsTheLoopAsDiverged) {
  const Problem p = make_problem("orbital", {{"x_max", 20.0}});
  ZeroInputSolver solver;
  ClosedLoopSettings settings;
  settings.steps = 10;
  settings.warm_start = false;
  // One explicit Euler step with dt = 0.05 takes x1 from -0.5 to exactly -1, i.e. r = 0, where the
  // gravity term r^-3 is infinite; the step after that produces NaN (0 * inf).
  Vector x0(4);
  x0 << -0.5, 0.0, -10.0, 0.0;
  const ClosedLoopResult r = simulate_closed_loop(p, ZeroTerminalCost(), solver, x0, 5, settings);
  EXPECT_EQ(r.status, ClosedLoopStatus::kDiverged);
  EXPECT_EQ(to_string(r.status), "diverged");
  EXPECT_FALSE(r.converged);
  EXPECT_EQ(r.x(0, 1), -1.0);
  ASSERT_EQ(r.x.cols(), 3);  // x(0), x(1) and the non-finite x(2)
  EXPECT_FALSE(r.x.col(2).allFinite());
  EXPECT_EQ(r.final_state_norm, std::numeric_limits<double>::infinity());
  EXPECT_EQ(r.steps.size(), 2u);
}

TEST(ClosedLoop, TheTimeLimitStopsTheLoopAfterItsFirstStep) {
  const Problem p = make_problem("orbital");
  ZeroInputSolver solver;
  ClosedLoopSettings settings;
  settings.steps = 10;
  settings.warm_start = false;
  settings.time_limit_s = 1e-300;  // spent by the time any step has run
  const ClosedLoopResult r = simulate_closed_loop(p, ZeroTerminalCost(), solver, orbital_x0(), 5, settings);
  EXPECT_EQ(r.status, ClosedLoopStatus::kTimeLimit);
  EXPECT_EQ(to_string(r.status), "time_limit");
  EXPECT_FALSE(r.converged);
  EXPECT_EQ(r.steps.size(), 1u);
  EXPECT_EQ(r.x.cols(), 2);
  settings.time_limit_s = 0.0;
  EXPECT_THROW((void)simulate_closed_loop(p, ZeroTerminalCost(), solver, orbital_x0(), 5, settings), Error);
}

TEST(Quantile, InterpolatesOrderStatistics) {
  EXPECT_DOUBLE_EQ(quantile({3.0, 1.0, 2.0}, 0.5), 2.0);
  EXPECT_DOUBLE_EQ(quantile({1.0, 2.0, 3.0, 4.0}, 0.5), 2.5);
  EXPECT_DOUBLE_EQ(quantile({1.0, 2.0}, 0.95), 1.95);
  EXPECT_DOUBLE_EQ(quantile({}, 0.5), 0.0);
}

}  // namespace
}  // namespace tcbench
