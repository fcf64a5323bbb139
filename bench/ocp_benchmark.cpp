// OCP solve and closed-loop timings on the orbital problem, per terminal strategy.
//   build/release/bench/ocp_benchmark --benchmark_repetitions=10 --benchmark_out=ocp.json
// Each strategy is trained once (outside the timed region); training time is not measured here.
#include <benchmark/benchmark.h>

#include <map>
#include <memory>

#include "tcbench/closed_loop.hpp"
#include "tcbench/ocp/ipopt_solver.hpp"
#include "tcbench/systems/catalog.hpp"
#include "tcbench/terminal/strategy.hpp"

namespace {

using namespace tcbench;

const Problem& orbital() {
  static const Problem p = make_problem("orbital");
  return p;
}

const TrainedTerminal& trained(const std::string& strategy) {
  static std::map<std::string, TrainedTerminal> cache;
  auto it = cache.find(strategy);
  if (it == cache.end()) it = cache.emplace(strategy, make_strategy(strategy)->train(orbital())).first;
  return it->second;
}

Vector orbital_x0() {
  Vector x0(4);
  x0 << 0.4, -0.4, 0.0, 0.0;
  return x0;
}

// One warm-started solve as in a closed loop: from x(1), warm-started with the shifted solution at x(0).
void BM_WarmSolve(benchmark::State& state, const std::string& strategy) {
  const int N = static_cast<int>(state.range(0));
  const TerminalCost& terminal = *trained(strategy).cost;
  IpoptOcpSolver solver;
  const OcpSolution first = solver.solve(orbital(), terminal, orbital_x0(), N);
  if (!is_usable(first.status)) {
    state.SkipWithError("initial solve failed");
    return;
  }
  const Vector x1 = first.x.col(1);
  const PrimalDual warm = shift_warm_start(first, *orbital().system);
  int iterations = 0;
  for (auto _ : state) {
    const OcpSolution s = solver.solve(orbital(), terminal, x1, N, &warm);
    iterations = s.iterations;
    benchmark::DoNotOptimize(s.objective);
  }
  state.counters["ipopt_iterations"] = iterations;
}

void BM_ColdSolve(benchmark::State& state) {
  const int N = static_cast<int>(state.range(0));
  const TerminalCost& terminal = *trained("lqr").cost;
  IpoptOcpSolver solver;
  for (auto _ : state) benchmark::DoNotOptimize(solver.solve(orbital(), terminal, orbital_x0(), N).objective);
}

// 150-step closed loop from [0.4, -0.4, 0, 0]; the counter reports the time per step.
void BM_ClosedLoop(benchmark::State& state, const std::string& strategy) {
  const int N = static_cast<int>(state.range(0));
  const TerminalCost& terminal = *trained(strategy).cost;
  ClosedLoopSettings settings;
  settings.steps = 150;
  for (auto _ : state) {
    IpoptOcpSolver solver;
    const ClosedLoopResult r = simulate_closed_loop(orbital(), terminal, solver, orbital_x0(), N, settings);
    benchmark::DoNotOptimize(r.closed_loop_cost);
  }
  state.counters["per_step"] = benchmark::Counter(static_cast<double>(state.iterations()) * settings.steps,
                                                  benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

const bool registered = [] {
  for (const auto& name : strategy_names()) {
    benchmark::RegisterBenchmark(("BM_WarmSolve/" + name).c_str(), BM_WarmSolve, name)
        ->Arg(10)
        ->Arg(20)
        ->Arg(40)
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(("BM_ClosedLoop/" + name).c_str(), BM_ClosedLoop, name)
        ->Arg(10)
        ->Arg(40)
        ->Unit(benchmark::kMillisecond);
  }
  benchmark::RegisterBenchmark("BM_ColdSolve/lqr", BM_ColdSolve)
      ->Arg(10)
      ->Arg(40)
      ->Unit(benchmark::kMillisecond);
  return true;
}();

}  // namespace

BENCHMARK_MAIN();
