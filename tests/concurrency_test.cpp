// Concurrent solves from several threads give exactly the serial results (and do not crash: without the
// MUMPS lock, Debian's Ipopt 3.11.9 + sequential MUMPS 5.5.1 abort within a few parallel solves).
#include <gtest/gtest.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <memory>

#include "tcbench/lqr.hpp"
#include "tcbench/ocp/ipopt_solver.hpp"
#include "tcbench/ocp/mumps_lock.hpp"
#include "tcbench/systems/catalog.hpp"

namespace tcbench {
namespace {

struct Outcome {
  SolveStatus status;
  double objective;
  Matrix u;
};

Vector initial_state(int i) {
  // A deterministic spread of initial states inside X.
  Vector x(4);
  x << 0.35 * std::sin(1.0 + i), 0.35 * std::cos(2.0 * i), 0.1 * std::sin(0.5 * i), 0.1 * std::cos(3.0 + i);
  return x;
}

TEST(Concurrency, ParallelSolvesEqualSerialSolves) {
  constexpr int kSolves = 200;
  const Problem p = make_problem("orbital");
  const QuadraticTerminalCost terminal(lqr_at_origin(p).P);
  auto solve = [&](IpoptOcpSolver& solver, int i) {
    const int horizon = 5 + (i % 3) * 5;  // several shapes, so structures are rebuilt and reused
    const OcpSolution s = solver.solve(p, terminal, initial_state(i), horizon);
    return Outcome{s.status, s.objective, s.u};
  };

  std::vector<Outcome> serial;
  {
    IpoptOcpSolver solver;
    for (int i = 0; i < kSolves; ++i) serial.push_back(solve(solver, i));
  }

  const MumpsLockStats before = mumps_lock_stats_process();
  std::vector<Outcome> parallel(kSolves);
  tbb::task_arena arena(2);
  arena.execute([&] {
    tbb::enumerable_thread_specific<std::unique_ptr<IpoptOcpSolver>> solvers;
    tbb::parallel_for(0, kSolves, [&](int i) {
      auto& solver = solvers.local();
      if (!solver) solver = std::make_unique<IpoptOcpSolver>();
      parallel[static_cast<std::size_t>(i)] = solve(*solver, i);
    });
  });
  EXPECT_GT(mumps_lock_stats_process().calls, before.calls);

  int usable = 0;
  for (int i = 0; i < kSolves; ++i) {
    const auto& a = serial[static_cast<std::size_t>(i)];
    const auto& b = parallel[static_cast<std::size_t>(i)];
    ASSERT_EQ(a.status, b.status) << "solve " << i;
    usable += is_usable(a.status);
    EXPECT_EQ(a.objective, b.objective) << "solve " << i;  // bitwise: same arithmetic, same order
    ASSERT_EQ(a.u.cols(), b.u.cols());
    EXPECT_EQ((a.u - b.u).cwiseAbs().maxCoeff(), 0.0) << "solve " << i;
  }
  EXPECT_EQ(usable, kSolves);
}

}  // namespace
}  // namespace tcbench
