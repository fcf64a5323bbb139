// A tcbench program for the crash-isolation tests (tests/worker_crash_test.cpp): the stock command line
// plus a terminal-cost strategy "faulty" whose cost fails the process that evaluates it, in the way
// its option `fault` says: "abort" (SIGABRT), "exit" (exit code 3) or "hang" (never returns). Its
// training evaluates nothing and it has no cost codec, so the sweep's worker processes train it
// themselves and the fault strikes only there, in a closed loop's first solve.
#include <unistd.h>

#include <cstdlib>
#include <memory>
#include <string>
#include <tcbench/cli/main.hpp>
#include <tcbench/error.hpp>
#include <tcbench/terminal/strategy.hpp>
#include <tcbench/terminal/terminal_cost.hpp>

namespace {

class FaultyCost final : public tcbench::TerminalCost {
 public:
  explicit FaultyCost(std::string fault) : fault_(std::move(fault)) {}
  [[nodiscard]] double value(const tcbench::VectorView& /*x*/) const override {
    fail();
    return 0.0;
  }
  void gradient(const tcbench::VectorView& /*x*/, tcbench::VectorOut g) const override {
    fail();
    g.setZero();
  }
  // The sweep's side files take the Hessian at the origin in the parent: that one is harmless.
  void hessian(const tcbench::VectorView& /*x*/, tcbench::MatrixOut H) const override { H.setZero(); }
  [[nodiscard]] std::string describe() const override { return "faulty (" + fault_ + ")"; }

 private:
  void fail() const {
    if (fault_ == "abort") std::abort();
    if (fault_ == "exit") std::_Exit(3);
    while (true) pause();
  }
  std::string fault_;
};

class FaultyStrategy final : public tcbench::Strategy {
 public:
  explicit FaultyStrategy(std::string fault) : fault_(std::move(fault)) {}
  [[nodiscard]] std::string name() const override { return "faulty"; }
  [[nodiscard]] tcbench::TrainedTerminal train(const tcbench::Problem& /*problem*/) const override {
    tcbench::TrainedTerminal t;
    t.strategy = "faulty";
    t.cost = std::make_shared<FaultyCost>(fault_);
    t.certificate.strategy = "faulty";
    return t;
  }

 private:
  std::string fault_;
};

void register_faulty() {
  tcbench::register_strategy(
      {"faulty",
       "test only: a terminal cost that fails the process evaluating it",
       {{"fault", "abort", "abort, exit or hang"}}},
      [](const tcbench::StrategyOptions& options) -> std::unique_ptr<tcbench::Strategy> {
        const std::string fault = options.contains("fault") ? options.at("fault") : "abort";
        if (fault != "abort" && fault != "exit" && fault != "hang")
          throw tcbench::Error("strategy 'faulty': option 'fault' must be abort, exit or hang, got '" +
                               fault + "'");
        return std::make_unique<FaultyStrategy>(fault);
      });
}

}  // namespace

TCBENCH_MAIN(register_faulty)
