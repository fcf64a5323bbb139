// Concurrent solves from several threads give exactly the serial results on every back end (and do not
// crash: without the MUMPS lock, Debian's Ipopt 3.11.9 + sequential MUMPS 5.5.1 abort within a few
// parallel solves; the Riccati back end shares no mutable state at all).
#include <gtest/gtest.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "tcbench/lqr.hpp"
#include "tcbench/ocp/mumps_lock.hpp"
#include "tcbench/ocp/ocp_solver.hpp"
#include "tcbench/systems/catalog.hpp"

namespace tcbench {
namespace {

struct Outcome {
  SolveStatus status;
  double objective;
  Matrix u;
  int iterations;
};

Vector initial_state(int i) {
  // A deterministic spread of initial states inside X.
  Vector x(4);
  x << 0.35 * std::sin(1.0 + i), 0.35 * std::cos(2.0 * i), 0.1 * std::sin(0.5 * i), 0.1 * std::cos(3.0 + i);
  return x;
}

// Every back end, each solver object used by one thread at a time (one per TBB thread).
class Concurrency : public ::testing::TestWithParam<OcpBackend> {
 protected:
  [[nodiscard]] std::unique_ptr<OcpSolver> make_solver() const {
    SolverSettings s;
    s.backend = GetParam();
    return make_ocp_solver(s);
  }
};

TEST_P(Concurrency, ParallelSolvesEqualSerialSolves) {
  constexpr int kSolves = 150;
  const Problem p = make_problem("orbital");
  const QuadraticTerminalCost terminal(lqr_at_origin(p).P);
  // A cold solve and a warm-started one from its shifted plan, over several shapes, so that structures
  // and workspaces are rebuilt and reused.
  auto solve = [&](OcpSolver& solver, int i) {
    const int horizon = 5 + (i % 3) * 5;
    const OcpSolution cold = solver.solve(p, terminal, initial_state(i), horizon);
    const PrimalDual warm = shift_warm_start(cold, *p.system);
    const OcpSolution s = solver.solve(p, terminal, cold.x.col(1), horizon, &warm);
    return Outcome{s.status, s.objective + cold.objective, s.u, s.iterations + cold.iterations};
  };

  std::vector<Outcome> serial;
  {
    const auto solver = make_solver();
    for (int i = 0; i < kSolves; ++i) serial.push_back(solve(*solver, i));
  }

  const MumpsLockStats before = mumps_lock_stats_process();
  std::vector<Outcome> parallel(kSolves);
  tbb::task_arena arena(2);
  arena.execute([&] {
    tbb::enumerable_thread_specific<std::unique_ptr<OcpSolver>> solvers;
    tbb::parallel_for(0, kSolves, [&](int i) {
      auto& solver = solvers.local();
      if (!solver) solver = make_solver();
      parallel[static_cast<std::size_t>(i)] = solve(*solver, i);
    });
  });
  // Ipopt's solves pass through the MUMPS lock; the Riccati back end's never call MUMPS.
  const auto mumps_calls = mumps_lock_stats_process().calls - before.calls;
  if (GetParam() == OcpBackend::kIpopt) {
    EXPECT_GT(mumps_calls, 0u);
  } else {
    EXPECT_EQ(mumps_calls, 0u);
  }

  for (int i = 0; i < kSolves; ++i) {
    const auto& a = serial[static_cast<std::size_t>(i)];
    const auto& b = parallel[static_cast<std::size_t>(i)];
    ASSERT_EQ(a.status, SolveStatus::kSuccess) << "solve " << i;
    ASSERT_EQ(a.status, b.status) << "solve " << i;
    EXPECT_EQ(a.objective, b.objective) << "solve " << i;  // bitwise: same arithmetic, same order
    EXPECT_EQ(a.iterations, b.iterations) << "solve " << i;
    ASSERT_EQ(a.u.cols(), b.u.cols());
    EXPECT_EQ((a.u - b.u).cwiseAbs().maxCoeff(), 0.0) << "solve " << i;
  }
}

INSTANTIATE_TEST_SUITE_P(Backends, Concurrency, ::testing::Values(OcpBackend::kIpopt, OcpBackend::kRiccati),
                         [](const auto& param_info) { return std::string(to_string(param_info.param)); });

}  // namespace
}  // namespace tcbench
