#include <fmt/format.h>
#include <fmt/ranges.h>

#include <functional>

#include "tcbench/error.hpp"
#include "tcbench/terminal/adp_policy_iteration.hpp"
#include "tcbench/terminal/approximate_value_iteration.hpp"
#include "tcbench/terminal/basic_strategies.hpp"
#include "tcbench/terminal/lqr_finite_tail.hpp"
#include "tcbench/terminal/option_reader.hpp"
#include "tcbench/terminal/strategy.hpp"

namespace tcbench {
namespace {

struct Entry {
  StrategyInfo info;
  std::function<std::unique_ptr<Strategy>(const OptionReader&)> make;
};

// One line per strategy: its name, description, declared options and factory.
template <class S>
Entry entry(std::string name, std::string description) {
  return {{std::move(name), std::move(description), S::option_infos()},
          [](const OptionReader& r) { return std::make_unique<S>(S::from(r)); }};
}

const std::vector<Entry>& entries() {
  static const std::vector<Entry> all = {
      entry<NoneStrategy>("none", "no terminal cost, V_f = 0 (certificate: Grune's alpha_N bound)"),
      entry<LqrStrategy>("lqr", "V_f = x'Px, P the DARE solution of the linearisation at the origin"),
      entry<LqrFiniteTailStrategy>("lqr-tail",
                                   "Kohler-Allgower finite tail: cost of M steps of u = Kx on the model"),
      entry<AdpPolicyIteration>("adp-pi", "ADP policy iteration from the LQR law on a monomial basis"),
      entry<ApproximateValueIteration>("avi",
                                       "approximate value iteration from V = 0 on a monomial basis (seed)"),
  };
  return all;
}

}  // namespace

const std::vector<StrategyInfo>& strategy_catalog() {
  static const std::vector<StrategyInfo> infos = [] {
    std::vector<StrategyInfo> out;
    for (const auto& e : entries()) out.push_back(e.info);
    return out;
  }();
  return infos;
}

std::vector<std::string> strategy_names() {
  std::vector<std::string> names;
  for (const auto& e : entries()) names.push_back(e.info.name);
  return names;
}

std::unique_ptr<Strategy> make_strategy(const std::string& name, const StrategyOptions& options) {
  for (const auto& e : entries()) {
    if (e.info.name == name) return e.make(OptionReader(name, options, e.info.options));
  }
  throw Error(
      fmt::format("unknown terminal strategy '{}' (valid: {})", name, fmt::join(strategy_names(), ", ")));
}

}  // namespace tcbench
