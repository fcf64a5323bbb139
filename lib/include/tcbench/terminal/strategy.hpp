#pragma once
/// \file terminal/strategy.hpp
/// A terminal-cost strategy trains a TerminalCost offline for a Problem and certifies it.
/// Strategies are created by name through a registry shared by the CLI and the suite parser.

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "tcbench/problem.hpp"
#include "tcbench/terminal/certificate.hpp"
#include "tcbench/terminal/terminal_cost.hpp"

namespace tcbench {

/// Result of offline training; immutable and shared read-only by all scenarios that use it.
struct TrainedTerminal {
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
};

class Strategy {
 public:
  virtual ~Strategy() = default;
  [[nodiscard]] virtual std::string name() const = 0;
  /// Trains on the problem. Configuration errors throw tcbench::Error; numerical trouble is
  /// reported in the certificate's checks.
  [[nodiscard]] virtual TrainedTerminal train(const Problem& problem) const = 0;
};

/// All registered strategies in a fixed order.
const std::vector<StrategyInfo>& strategy_catalog();
std::vector<std::string> strategy_names();

/// Creates a strategy by name. Throws tcbench::Error on an unknown name, an unknown option key
/// (with the valid keys) or an option value of the wrong type or range.
std::unique_ptr<Strategy> make_strategy(const std::string& name, const StrategyOptions& options = {});

}  // namespace tcbench
