// The two OcpSolver back ends side by side: the per-step solve of a closed loop on the orbital problem.
//   build/release/bench/tcbench_benchmarks --benchmark_filter=BM_ClosedLoopStep
//     --benchmark_repetitions=10 --benchmark_report_aggregates_only=true   (one command line)
// Untimed set-up runs the 150-step closed loop from the benchmark's initial state with the back end under
// test and records every step's state and warm start (the shifted previous solution, exactly what
// simulate_closed_loop passes). The timed loop then replays those warm-started solves in order, so one
// benchmark iteration is one closed-loop step and the time is the mean over the whole loop.
#include <benchmark/benchmark.h>

#include <memory>
#include <string>
#include <vector>

#include "bench_problems.hpp"
#include "tcbench/ocp/ipopt_solver.hpp"
#include "tcbench/ocp/riccati_solver.hpp"

namespace {

using namespace tcbench;
using tcbench::bench::initial_state;
using tcbench::bench::problem;
using tcbench::bench::trained;

constexpr int kLoopSteps = 150;  // ClosedLoopSettings' default

std::unique_ptr<OcpSolver> make_backend(const std::string& backend) {
  if (backend == "ipopt") return std::make_unique<IpoptOcpSolver>();
  return std::make_unique<RiccatiOcpSolver>();
}

struct RecordedStep {
  Vector x;
  PrimalDual warm;
};

// Steps 1..K-1 of the closed loop (step 0 is a cold solve and not part of the replay); empty when a
// solve fails, which the benchmark reports as an error.
std::vector<RecordedStep> record_loop(OcpSolver& solver, const Problem& p, const TerminalCost& terminal,
                                      int horizon) {
  std::vector<RecordedStep> steps;
  Vector x = initial_state("orbital");
  OcpSolution sol = solver.solve(p, terminal, x, horizon);
  for (int k = 1; k < kLoopSteps && is_usable(sol.status); ++k) {
    RecordedStep step{p.system->f(x, sol.u.col(0)), shift_warm_start(sol, *p.system)};
    x = step.x;
    sol = solver.solve(p, terminal, step.x, horizon, &step.warm);
    steps.push_back(std::move(step));
  }
  if (!is_usable(sol.status)) steps.clear();
  return steps;
}

void BM_ClosedLoopStep(benchmark::State& state, const std::string& backend, const std::string& strategy) {
  const int N = static_cast<int>(state.range(0));
  const Problem& p = problem("orbital");
  const TerminalCost& terminal = *trained("orbital", strategy).cost;
  const std::unique_ptr<OcpSolver> solver = make_backend(backend);
  const std::vector<RecordedStep> steps = record_loop(*solver, p, terminal, N);
  if (steps.empty()) {
    state.SkipWithError("a closed-loop solve failed");
    return;
  }
  std::size_t k = 0;
  long iterations = 0;
  for (auto _ : state) {
    const OcpSolution s = solver->solve(p, terminal, steps[k].x, N, &steps[k].warm);
    iterations += s.iterations;
    benchmark::DoNotOptimize(s.objective);
    k = (k + 1) % steps.size();
  }
  state.counters["iterations"] =
      static_cast<double>(iterations) /
      static_cast<double>(std::max<benchmark::IterationCount>(1, state.iterations()));
}

const bool registered = [] {
  for (const std::string backend : {"ipopt", "riccati"}) {
    for (const std::string strategy : {"lqr", "avi"}) {
      benchmark::RegisterBenchmark(("BM_ClosedLoopStep/" + backend + "/" + strategy).c_str(),
                                   BM_ClosedLoopStep, backend, strategy)
          ->Arg(10)
          ->Arg(40)
          ->Arg(100)
          ->Unit(benchmark::kMicrosecond);
    }
  }
  return true;
}();

}  // namespace
