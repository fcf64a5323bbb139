// OCP solves and closed loops, per system and terminal strategy.
//   build/release/bench/tcbench_benchmarks --benchmark_filter=BM_WarmSolve --benchmark_repetitions=10
// Each strategy is trained once, outside the timed region (training is timed in training_benchmark.cpp).
#include <benchmark/benchmark.h>

#include "bench_problems.hpp"
#include "tcbench/closed_loop.hpp"
#include "tcbench/ocp/ipopt_solver.hpp"

namespace {

using namespace tcbench;
using tcbench::bench::initial_state;
using tcbench::bench::problem;
using tcbench::bench::trained;

// One warm-started solve as in a closed loop: from x(1), warm-started with the shifted solution at x(0).
void BM_WarmSolve(benchmark::State& state, const std::string& system, const std::string& strategy) {
  const int N = static_cast<int>(state.range(0));
  const Problem& p = problem(system);
  const TerminalCost& terminal = *trained(system, strategy).cost;
  IpoptOcpSolver solver;
  const OcpSolution first = solver.solve(p, terminal, initial_state(system), N);
  if (!is_usable(first.status)) {
    state.SkipWithError("initial solve failed");
    return;
  }
  const Vector x1 = first.x.col(1);
  const PrimalDual warm = shift_warm_start(first, *p.system);
  int iterations = 0;
  for (auto _ : state) {
    const OcpSolution s = solver.solve(p, terminal, x1, N, &warm);
    iterations = s.iterations;
    benchmark::DoNotOptimize(s.objective);
  }
  state.counters["ipopt_iterations"] = iterations;
}

// A cold solve (no warm start, fresh structure) from the benchmark's initial state.
void BM_ColdSolve(benchmark::State& state, const std::string& system) {
  const int N = static_cast<int>(state.range(0));
  const TerminalCost& terminal = *trained(system, "lqr").cost;
  IpoptOcpSolver solver;
  for (auto _ : state) {
    benchmark::DoNotOptimize(solver.solve(problem(system), terminal, initial_state(system), N).objective);
  }
}

// 150-step closed loop; the per_step counter is the time per MPC step.
void BM_ClosedLoop(benchmark::State& state, const std::string& system, const std::string& strategy) {
  const int N = static_cast<int>(state.range(0));
  const TerminalCost& terminal = *trained(system, strategy).cost;
  ClosedLoopSettings settings;
  settings.steps = 150;
  for (auto _ : state) {
    IpoptOcpSolver solver;
    const ClosedLoopResult r =
        simulate_closed_loop(problem(system), terminal, solver, initial_state(system), N, settings);
    benchmark::DoNotOptimize(r.closed_loop_cost);
  }
  state.counters["per_step"] = benchmark::Counter(static_cast<double>(state.iterations()) * settings.steps,
                                                  benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

const bool registered = [] {
  for (const std::string system : {"orbital", "chen-allgower"}) {
    for (const auto& strategy : strategy_names()) {
      benchmark::RegisterBenchmark(("BM_WarmSolve/" + system + "/" + strategy).c_str(), BM_WarmSolve, system,
                                   strategy)
          ->Arg(10)
          ->Arg(20)
          ->Arg(40)
          ->Unit(benchmark::kMillisecond);
    }
    benchmark::RegisterBenchmark(("BM_ColdSolve/" + system).c_str(), BM_ColdSolve, system)
        ->Arg(10)
        ->Arg(40)
        ->Unit(benchmark::kMillisecond);
  }
  for (const auto& strategy : strategy_names()) {
    benchmark::RegisterBenchmark(("BM_ClosedLoop/orbital/" + strategy).c_str(), BM_ClosedLoop, "orbital",
                                 strategy)
        ->Arg(10)
        ->Arg(40)
        ->Unit(benchmark::kMillisecond);
  }
  return true;
}();

}  // namespace
