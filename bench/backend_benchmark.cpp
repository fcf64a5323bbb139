// The two OcpSolver back ends side by side: the per-step solve of a closed loop on the orbital problem.
//   build/release/bench/tcbench_benchmarks --benchmark_filter=BM_ClosedLoopStep
//     --benchmark_repetitions=10 --benchmark_report_aggregates_only=true   (one command line)
// Untimed set-up runs the 150-step closed loop from the benchmark's initial state once per (terminal, N)
// and records every step's state and warm start (the shifted previous solution, exactly what
// simulate_closed_loop passes). The timed loop replays those warm-started solves in order, so one
// benchmark iteration is one closed-loop step and the time is the mean over the whole loop. The loop is
// recorded with the Riccati back end, whose closed loops agree with Ipopt's to 1e-9
// (riccati_solver_test), so both back ends solve the same problems from the same warm starts, and the
// set-up stays short when CI runs every benchmark once.
#include <benchmark/benchmark.h>

#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "bench_problems.hpp"
#include "tcbench/ocp/ocp_solver.hpp"
#include "tcbench/ocp/riccati_solver.hpp"

namespace {

using namespace tcbench;
using tcbench::bench::initial_state;
using tcbench::bench::problem;
using tcbench::bench::trained;

constexpr int kLoopSteps = 150;  // ClosedLoopSettings' default

std::unique_ptr<OcpSolver> make_backend(const std::string& backend) {
  SolverSettings settings;
  settings.backend = parse_ocp_backend(backend).value();
  return make_ocp_solver(settings);
}

struct RecordedStep {
  Vector x;
  PrimalDual warm;
};

// Steps 1..K-1 of the closed loop (step 0 is a cold solve and not part of the replay), recorded once per
// (terminal, N); empty when a solve fails, which the benchmark reports as an error.
const std::vector<RecordedStep>& recorded_loop(const std::string& strategy, int horizon) {
  static std::map<std::pair<std::string, int>, std::vector<RecordedStep>> cache;
  const auto key = std::make_pair(strategy, horizon);
  if (auto it = cache.find(key); it != cache.end()) return it->second;
  const Problem& p = problem("orbital");
  const TerminalCost& terminal = *trained("orbital", strategy).cost;
  RiccatiOcpSolver solver;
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
  return cache.emplace(key, std::move(steps)).first->second;
}

void BM_ClosedLoopStep(benchmark::State& state, const std::string& backend, const std::string& strategy) {
  const int N = static_cast<int>(state.range(0));
  const Problem& p = problem("orbital");
  const TerminalCost& terminal = *trained("orbital", strategy).cost;
  const std::vector<RecordedStep>& steps = recorded_loop(strategy, N);
  const std::unique_ptr<OcpSolver> solver = make_backend(backend);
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
  for (const std::string_view backend : kOcpBackendNames.names) {
    for (const std::string strategy : {"lqr", "avi"}) {
      benchmark::RegisterBenchmark(("BM_ClosedLoopStep/" + std::string(backend) + "/" + strategy).c_str(),
                                   BM_ClosedLoopStep, std::string(backend), strategy)
          ->Arg(10)
          ->Arg(40)
          ->Arg(100)
          ->Unit(benchmark::kMicrosecond);
    }
  }
  return true;
}();

}  // namespace
