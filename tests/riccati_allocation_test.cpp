// RiccatiOcpSolver::solve_into allocates nothing once it has solved a problem of the same shape: warm-
// started closed-loop steps (quadratic and learned terminal costs, compiled-in and dynamic sizes), cold
// solves, and solves that run the restoration phase. Heap allocations are counted by interposing malloc
// (malloc_counter.hpp).
#include <gtest/gtest.h>

#include "malloc_counter.hpp"
#include "tcbench/lqr.hpp"
#include "tcbench/ocp/riccati_solver.hpp"
#include "tcbench/systems/catalog.hpp"
#include "tcbench/systems/linear.hpp"
#include "tcbench/terminal/strategy.hpp"

namespace tcbench {
namespace {

#ifdef TCBENCH_COUNT_MALLOC
using test::allocations_in;

TEST(RiccatiNoAllocation, CounterSeesEigenAllocations) { test::expect_counter_sees_eigen_allocations(); }

// A few steps of a closed loop; after the first (cold) solve, every warm-started step is counted.
void expect_allocation_free_loop(const Problem& p, const TerminalCost& terminal, const Vector& x0, int N) {
  RiccatiOcpSolver solver;
  OcpSolution out;
  solver.solve_into(p, terminal, x0, N, nullptr, out);
  ASSERT_EQ(out.status, SolveStatus::kSuccess);
  Vector x = x0;
  int iterations = 0;
  for (int step = 0; step < 5; ++step) {
    // The closed loop's own bookkeeping (shifting, applying u_0) allocates; the solve must not.
    const PrimalDual warm = shift_warm_start(out, *p.system);
    x = p.system->f(x, out.u.col(0));
    const long n = allocations_in([&] { solver.solve_into(p, terminal, x, N, &warm, out); });
    EXPECT_EQ(n, 0) << "step " << step;
    ASSERT_EQ(out.status, SolveStatus::kSuccess);
    EXPECT_TRUE(out.warm_started);
    iterations += out.iterations;
  }
  EXPECT_GE(iterations, 5);  // real solves, not no-ops
  // A cold solve of the same shape reuses the workspace too.
  EXPECT_EQ(allocations_in([&] { solver.solve_into(p, terminal, x0, N, nullptr, out); }), 0);
  EXPECT_EQ(out.status, SolveStatus::kSuccess);
}

TEST(RiccatiNoAllocation, WarmStartedClosedLoopStepsOnOrbital) {
  const Problem p = make_problem("orbital");
  const QuadraticTerminalCost lqr(lqr_at_origin(p).P);
  Vector x0(4);
  x0 << 0.4, -0.4, 0.0, 0.0;
  for (int N : {10, 40}) {
    SCOPED_TRACE(N);
    expect_allocation_free_loop(p, lqr, x0, N);
    expect_allocation_free_loop(p, ZeroTerminalCost(), x0, N);
  }
  const TrainedTerminal avi = make_strategy("avi")->train(p);
  expect_allocation_free_loop(p, *avi.cost, x0, 10);
}

TEST(RiccatiNoAllocation, DynamicSizesAndOtherShapes) {
  expect_allocation_free_loop(make_problem("chen-allgower"), ZeroTerminalCost(),
                              (Vector(2) << -0.68, -0.86).finished(), 10);
  Matrix A(3, 3), B(3, 2);
  A << 1.1, 0.2, 0.0, 0.0, 0.9, 0.3, 0.1, 0.0, 1.05;
  B << 0.5, 0.0, 0.1, 1.0, 0.0, 0.3;
  const Problem p{make_linear_system("linear-3x2", A, B, Box::uniform(3, -10, 10), Box::uniform(2, -1, 1)),
                  StageCost(Matrix::Identity(3, 3), Matrix::Identity(2, 2))};
  expect_allocation_free_loop(p, QuadraticTerminalCost(lqr_at_origin(p).P),
                              (Vector(3) << 1.0, -2.0, 0.5).finished(), 12);
}
// The restoration phase's problem, its interior-point method and their workspace are allocated with the
// shape too: a solve that runs it (here it proves the problem locally infeasible, as in
// riccati_solver_test's fault tests) allocates nothing either.
TEST(RiccatiNoAllocation, SolvesThatRunTheRestorationPhase) {
  const Problem p = make_problem("chen-allgower");
  const Vector x0 = (Vector(2) << 1.8, 2.55).finished();  // the state constraints cannot be met
  RiccatiOcpSolver solver;
  OcpSolution out;
  solver.solve_into(p, ZeroTerminalCost(), x0, 20, nullptr, out);
  ASSERT_EQ(out.status, SolveStatus::kInfeasible);
  EXPECT_EQ(allocations_in([&] { solver.solve_into(p, ZeroTerminalCost(), x0, 20, nullptr, out); }), 0);
  EXPECT_EQ(out.status, SolveStatus::kInfeasible);
  EXPECT_EQ(solver.last_stats().restorations, 1);
}
#else
TEST(RiccatiNoAllocation, SkippedWithoutGlibcOrUnderSanitizers) {
  GTEST_SKIP() << "malloc interposition needs glibc and no sanitizer allocator";
}
#endif

}  // namespace
}  // namespace tcbench
