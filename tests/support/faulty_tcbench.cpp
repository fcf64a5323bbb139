// A tcbench program for the crash-isolation and exit-status tests (tests/worker_crash_test.cpp,
// tests/exit_status_test.cpp): the stock command line plus a terminal-cost strategy "faulty" whose
// cost fails the process that evaluates it, in the way its option `fault` says: "abort" (SIGABRT),
// "exit" (exit code 3), "kill" (SIGKILL, as the kernel's OOM killer would) or "hang" (never returns).
// Its training evaluates nothing and it has no cost codec, so the sweep's worker processes train it
// themselves and the fault strikes only there, in a closed loop's first solve.
//
// The environment changes the fault without changing the suite (whose options enter the scenario ids),
// so that a test can rerun the very scenarios that failed:
//   FAULTY_TCBENCH_FAULT=KIND   this fault instead of the option's; "none": no fault
//   FAULTY_TCBENCH_FAULT_FILE=PATH   the fault strikes only in the first process to create PATH
//   FAULTY_TCBENCH_WORKERS_UNREGISTERED=1   worker processes do not register "faulty" nor the system
//       "faulty-integrator" (a double integrator only this program has), like a user's program whose
//       setup skips its registrations there: the sweep refuses to start
//   FAULTY_TCBENCH_WORKERS_DIFFER=1   worker processes register "faulty" with another version than the
//       parent, like a setup whose registrations depend on the mode: the sweep refuses to start
//   FAULTY_TCBENCH_VERSION=V   the program declares itself as "faulty_tcbench" version V
//       (tcbench/program.hpp)
//   FAULTY_TCBENCH_SYSTEM_VERSION=V   "faulty-integrator" declares version V (it enters scenario ids)
// Where no fault strikes the cost is x'Px with the LQR's P, a cost whose loops converge.
#include <fcntl.h>
#include <unistd.h>

#include <csignal>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <memory>
#include <string>
#include <tcbench/cli/main.hpp>
#include <tcbench/error.hpp>
#include <tcbench/lqr.hpp>
#include <tcbench/program.hpp>
#include <tcbench/sweep/worker.hpp>
#include <tcbench/systems/catalog.hpp>
#include <tcbench/systems/linear.hpp>
#include <tcbench/terminal/strategy.hpp>
#include <tcbench/terminal/terminal_cost.hpp>

namespace {

// The fault this process strikes with, decided at its first evaluation of the cost.
std::string fault_in_this_process(const std::string& option) {
  const char* kind = std::getenv("FAULTY_TCBENCH_FAULT");
  const std::string fault = kind != nullptr ? kind : option;
  const char* file = std::getenv("FAULTY_TCBENCH_FAULT_FILE");
  if (file == nullptr || fault == "none") return fault;
  const int fd = ::open(file, O_CREAT | O_EXCL | O_WRONLY, 0644);
  if (fd < 0) return "none";  // another process struck already
  ::close(fd);
  return fault;
}

class FaultyCost final : public tcbench::TerminalCost {
 public:
  FaultyCost(std::string fault, tcbench::Matrix P) : fault_(std::move(fault)), harmless_(std::move(P)) {}
  [[nodiscard]] double value(const tcbench::VectorView& x) const override {
    fail();
    return harmless_.value(x);
  }
  void gradient(const tcbench::VectorView& x, tcbench::VectorOut g) const override {
    fail();
    harmless_.gradient(x, g);
  }
  // The sweep's side files take the Hessian at the origin in the parent: that one is harmless.
  void hessian(const tcbench::VectorView& x, tcbench::MatrixOut H) const override { harmless_.hessian(x, H); }
  [[nodiscard]] std::string describe() const override { return "faulty (" + fault_ + ")"; }

 private:
  void fail() const {
    static const std::string fault = fault_in_this_process(fault_);
    if (fault == "none") return;
    if (fault == "abort") std::abort();
    if (fault == "exit") std::_Exit(3);
    if (fault == "kill") std::raise(SIGKILL);
    while (true) pause();
  }
  std::string fault_;
  tcbench::QuadraticTerminalCost harmless_;
};

class FaultyStrategy final : public tcbench::Strategy {
 public:
  explicit FaultyStrategy(std::string fault) : fault_(std::move(fault)) {}
  [[nodiscard]] std::string name() const override { return "faulty"; }
  [[nodiscard]] tcbench::TrainedTerminal train(const tcbench::Problem& problem) const override {
    tcbench::TrainedTerminal t;
    t.strategy = "faulty";
    t.cost = std::make_shared<FaultyCost>(fault_, tcbench::lqr_at_origin(problem).P);
    t.certificate.strategy = "faulty";
    return t;
  }

 private:
  std::string fault_;
};

tcbench::Problem make_integrator(const tcbench::ResolvedParameters& /*parameters*/) {
  tcbench::Matrix A(2, 2), B(2, 1);
  A << 1, 1, 0, 1;
  B << 0.5, 1;
  return {tcbench::make_linear_system("faulty-integrator", A, B, tcbench::Box::uniform(2, -10, 10),
                                      tcbench::Box::uniform(1, -1, 1)),
          tcbench::StageCost(tcbench::Matrix::Identity(2, 2), tcbench::Matrix::Identity(1, 1))};
}

bool is_sweep_worker() {
  std::ifstream in("/proc/self/cmdline", std::ios::binary);
  const std::string cmdline((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return cmdline.find(tcbench::kSweepWorkerFlag) != std::string::npos;
}

std::string environment_text(const char* name) {
  const char* value = std::getenv(name);
  return value != nullptr ? value : "";
}

void register_faulty() {
  if (const std::string version = environment_text("FAULTY_TCBENCH_VERSION"); !version.empty())
    tcbench::declare_program({"faulty_tcbench", version});
  if (std::getenv("FAULTY_TCBENCH_WORKERS_UNREGISTERED") != nullptr && is_sweep_worker()) return;
  tcbench::register_system({"faulty-integrator",
                            "test only: a double integrator, A = [1 1; 0 1], B = [0.5; 1]",
                            {},
                            environment_text("FAULTY_TCBENCH_SYSTEM_VERSION")},
                           make_integrator);
  const bool differ = std::getenv("FAULTY_TCBENCH_WORKERS_DIFFER") != nullptr && is_sweep_worker();
  tcbench::register_strategy(
      {"faulty",
       "test only: a terminal cost that fails the process evaluating it",
       {{"fault", "abort", "abort, exit, kill or hang"}},
       differ ? "worker" : ""},
      [](const tcbench::StrategyOptions& options) -> std::unique_ptr<tcbench::Strategy> {
        const std::string fault = options.contains("fault") ? options.at("fault") : "abort";
        if (fault != "abort" && fault != "exit" && fault != "kill" && fault != "hang")
          throw tcbench::Error("strategy 'faulty': option 'fault' must be abort, exit, kill or hang, got '" +
                               fault + "'");
        return std::make_unique<FaultyStrategy>(fault);
      });
}

}  // namespace

TCBENCH_MAIN(register_faulty)
