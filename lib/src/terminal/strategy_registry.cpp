#include <fmt/format.h>

#include <algorithm>
#include <set>

#include "named_registry.hpp"
#include "tcbench/error.hpp"
#include "tcbench/spelling.hpp"
#include "tcbench/terminal/adp_policy_iteration.hpp"
#include "tcbench/terminal/approximate_value_iteration.hpp"
#include "tcbench/terminal/lqr_finite_tail_strategy.hpp"
#include "tcbench/terminal/lqr_strategy.hpp"
#include "tcbench/terminal/none_strategy.hpp"
#include "tcbench/terminal/option_reader.hpp"
#include "tcbench/terminal/strategy.hpp"
#include "terminal/builtin_cost_codecs.hpp"

namespace tcbench {
namespace {

struct Entry {
  StrategyInfo info;
  StrategyFactory make;
  TerminalCostCodec codec;
};

// A TabledStrategy: its table names, describes and parses it.
template <class S>
Entry tabled_entry(TerminalCostCodec codec) {
  return {S::option_table().info(), S::factory(), std::move(codec)};
}

void check_entry(const Entry& e, const std::vector<Entry>& registered) {
  const std::string& name = e.info.name;
  if (!e.make) throw Error(fmt::format("register_strategy: strategy '{}' has no factory", name));
  if (static_cast<bool>(e.codec.save) != static_cast<bool>(e.codec.restore))
    throw Error(
        fmt::format("register_strategy: strategy '{}': a cost codec needs both save and restore", name));
  if (!detail::is_registry_name(name))
    throw Error(
        fmt::format("register_strategy: the name '{}' must be non-empty and of [A-Za-z0-9_.-]", name));
  for (const auto& r : registered) {
    if (r.info.name == name) throw Error(fmt::format("register_strategy: '{}' is already registered", name));
  }
  if (!e.info.version.empty() && !detail::is_version_text(e.info.version)) {
    throw Error(fmt::format("register_strategy: strategy '{}': the version '{}' must be of [A-Za-z0-9_.+-]",
                            name, e.info.version));
  }
  std::set<std::string> options;
  for (const auto& o : e.info.options) {
    if (o.name.empty())
      throw Error(fmt::format("register_strategy: strategy '{}' has an option without a name", name));
    if (!options.insert(o.name).second)
      throw Error(fmt::format("register_strategy: strategy '{}' lists option '{}' twice", name, o.name));
  }
  try {
    (void)e.make({});
  } catch (const std::exception& x) {
    throw Error(fmt::format("register_strategy: strategy '{}' refuses its own defaults: {}", name, x.what()));
  }
}

detail::NamedRegistry<Entry>& registry() {
  static detail::NamedRegistry<Entry> strategies(
      {tabled_entry<NoneStrategy>(detail::zero_cost_codec()),
       tabled_entry<LqrStrategy>(detail::quadratic_cost_codec()),
       tabled_entry<LqrFiniteTailStrategy>(detail::finite_tail_cost_codec()),
       tabled_entry<AdpPolicyIteration>(detail::basis_cost_codec()),
       tabled_entry<ApproximateValueIteration>(detail::basis_cost_codec())},
      check_entry);
  return strategies;
}

}  // namespace

void register_strategy(StrategyInfo info, StrategyFactory make, TerminalCostCodec codec) {
  registry().add({std::move(info), std::move(make), std::move(codec)});
}

std::vector<StrategyInfo> strategy_catalog() { return registry().infos(); }

std::vector<std::string> strategy_names() { return registry().names(); }

std::string strategy_version(const std::string& name) { return registry().version(name); }

namespace {

Entry find_entry(const std::string& name) {
  auto e = registry().find(name);
  if (!e) {
    throw Error(fmt::format("unknown terminal strategy '{}'{}", name, name_hint(name, strategy_names())));
  }
  return std::move(*e);
}

}  // namespace

std::unique_ptr<Strategy> make_strategy(const std::string& name, const StrategyOptions& options) {
  const Entry e = find_entry(name);
  (void)OptionReader(name, options, e.info.options);  // an undeclared key is refused here for every strategy
  return e.make(options);
}

StrategyOptions resolve_strategy_options(const std::string& name, const StrategyOptions& options) {
  const Entry e = find_entry(name);
  (void)OptionReader(name, options, e.info.options);
  StrategyOptions out = options;
  for (const auto& o : e.info.options) out.emplace(o.name, o.default_value);
  return out;
}

TerminalCostCodec cost_codec(const std::string& name) { return find_entry(name).codec; }

}  // namespace tcbench
