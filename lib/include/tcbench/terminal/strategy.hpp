#pragma once
/// \file terminal/strategy.hpp
/// A terminal-cost strategy trains a TerminalCost offline for a Problem and certifies it.
/// Strategies are created by name through a registry shared by the CLI and the suite parser.
///
/// The contract of a strategy (a user's as well as a built-in; docs/extending.md):
///  * make (the StrategyFactory) parses and checks the options and throws tcbench::Error naming the
///    option; it trains nothing. The suite parser calls it to validate a suite.
///  * train() runs once per (system, options) of a sweep, before the closed loops, on the thread that
///    runs the sweep; it may use threads of its own (oneTBB) and solve OCPs (make_ocp_solver,
///    ocp/ocp_solver.hpp, one solver per thread). It must be deterministic: the same problem and
///    options give the same cost, bit for bit, so that results do not depend on the run, the thread
///    count or the shard.
///  * The TerminalCost it returns is then shared read-only by every worker thread at once
///    (terminal/terminal_cost.hpp: const, thread-safe, no allocation in the OCP callbacks).
///  * The Certificate (terminal/certificate.hpp) goes to certificates.csv and the report as it is.
///  * Configuration errors throw tcbench::Error; numerical trouble is a failed self-check, not an
///    exception (a throw makes every scenario of that training an `error` row).

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "tcbench/problem.hpp"
#include "tcbench/terminal/certificate.hpp"
#include "tcbench/terminal/cost_codec.hpp"
#include "tcbench/terminal/terminal_cost.hpp"

namespace tcbench {

/// Result of offline training; immutable and shared read-only by all scenarios that use it.
struct TrainedTerminal {
  /// The registered name of the strategy that trained it.
  std::string strategy;
  std::shared_ptr<const TerminalCost> cost;
  Certificate certificate;
  /// Offline (training) time, reported apart from online solve times.
  double offline_time_s = 0.0;
  double offline_cpu_s = 0.0;
};

/// key=value options of a strategy, as given on the command line or in a suite.
using StrategyOptions = std::map<std::string, std::string>;

struct OptionInfo {
  std::string name;
  std::string default_value;
  std::string meaning;
};

struct StrategyInfo {
  std::string name;
  std::string description;
  std::vector<OptionInfo> options;
  /// The version of the strategy's code, e.g. "1.2" (of [A-Za-z0-9_.+-]); empty for none (the
  /// built-ins). A non-empty version enters the ids of every scenario of this strategy
  /// (suite/scenario.hpp), as SystemInfo::version does for a system. Raise it when training changes.
  std::string version = {};
};

class Strategy {
 public:
  virtual ~Strategy() = default;
  [[nodiscard]] virtual std::string name() const = 0;
  /// Trains on the problem. Configuration errors throw tcbench::Error; numerical trouble is
  /// reported in the certificate's checks.
  [[nodiscard]] virtual TrainedTerminal train(const Problem& problem) const = 0;
};

/// Builds a strategy from its options as given (only declared keys; absent ones take their
/// defaults). Throws tcbench::Error naming the option for a bad value, e.g. "strategy 'NAME': option
/// 'KEY' must be positive, got -1".
using StrategyFactory = std::function<std::unique_ptr<Strategy>(const StrategyOptions& options)>;

/// Adds a strategy to the registry, after the built-ins: from then on make_strategy, suites,
/// `tcbench list`, certificates and reports know it like a built-in. `codec` (optional) lets its
/// trained costs be saved and loaded (terminal/cost_codec.hpp). Thread-safe. Throws tcbench::Error,
/// registering nothing, when the name is empty, not of [A-Za-z0-9_.-] or taken, when an option name
/// is empty or repeated, when the factory refuses the declared defaults, when the codec has only
/// one of its two functions, or when the version is neither empty nor of [A-Za-z0-9_.+-].
void register_strategy(StrategyInfo info, StrategyFactory make, TerminalCostCodec codec = {});

/// All registered strategies: the built-ins in a fixed order, then the user's in registration order.
std::vector<StrategyInfo> strategy_catalog();
std::vector<std::string> strategy_names();
/// StrategyInfo::version of the registered strategy of that name; "" when it has none or is unknown.
std::string strategy_version(const std::string& name);

/// Creates a strategy by name. Throws tcbench::Error on an unknown name, an unknown option key
/// (with the valid keys) or an option value of the wrong type or range.
std::unique_ptr<Strategy> make_strategy(const std::string& name, const StrategyOptions& options = {});

/// Every declared option of the strategy: its defaults with `options` applied (what a suite's
/// scenarios carry). Throws tcbench::Error on an unknown name or an undeclared key.
StrategyOptions resolve_strategy_options(const std::string& name, const StrategyOptions& options = {});

/// The codec of the strategy's costs, or an empty one when it registered none. Throws tcbench::Error on
/// an unknown name.
TerminalCostCodec cost_codec(const std::string& name);

}  // namespace tcbench
