#include <fmt/format.h>
#include <fmt/ranges.h>

#include <functional>

#include "tcbench/error.hpp"
#include "tcbench/terminal/basic_strategies.hpp"
#include "tcbench/terminal/option_reader.hpp"
#include "tcbench/terminal/strategy.hpp"

namespace tcbench {
namespace {

struct Entry {
  StrategyInfo info;
  std::function<std::unique_ptr<Strategy>(const OptionReader&)> make;
};

const std::vector<Entry>& entries() {
  static const std::vector<Entry> all = {
      {{"none", "no terminal cost, V_f = 0", {}},
       [](const OptionReader&) { return std::make_unique<NoneStrategy>(); }},
      {{"lqr", "V_f = x'Px with P the DARE solution of the linearisation at the origin", {}},
       [](const OptionReader&) { return std::make_unique<LqrStrategy>(); }},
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
