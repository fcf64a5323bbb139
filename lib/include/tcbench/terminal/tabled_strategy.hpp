#pragma once
/// \file terminal/tabled_strategy.hpp
/// A strategy declared by its option fields: `Fields` (a struct of the option values), an option
/// table (name, description, and per key the default, meaning, reader and check) and a training
/// function. The strategy's header names it and declares the two functions its source defines:
///
///   using MyStrategy = TabledStrategy<MyOptionFields>;
///   const OptionTable<MyOptionFields>& option_table_of(std::type_identity<MyOptionFields>);
///   TrainedTerminal train_terminal(const Problem& problem, const MyStrategy::Options& options);
///
/// Its Options are the fields with the table's defaults, validated on construction; the table is
/// also what `tcbench list` prints and what option parsing reads (factory(), and
/// register_tabled_strategy for a user's strategy).

#include <memory>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "tcbench/terminal/option_reader.hpp"
#include "tcbench/terminal/option_table.hpp"
#include "tcbench/terminal/state_box_check.hpp"
#include "tcbench/terminal/strategy.hpp"

namespace tcbench {

template <class Fields>
class TabledStrategy final : public Strategy {
 public:
  using Options = TabledOptions<Fields>;

  /// Throws tcbench::Error when the options are invalid.
  explicit TabledStrategy(Options options = Options()) : options_(std::move(options)) { options_.validate(); }

  static const OptionTable<Fields>& option_table() { return option_table_of(std::type_identity<Fields>{}); }
  [[nodiscard]] std::string name() const override { return option_table().strategy(); }
  [[nodiscard]] const Options& options() const { return options_; }
  /// The strategy's own training and certificate, then the checks every strategy gets
  /// (add_common_checks: the bound applies, V_f on the whole state box).
  [[nodiscard]] TrainedTerminal train(const Problem& problem) const override {
    TrainedTerminal trained = train_terminal(problem, options_);
    add_common_checks(problem, trained);
    return trained;
  }

  /// Declared options (name, default, meaning), for the registry and `tcbench list`.
  static const std::vector<OptionInfo>& option_infos() { return option_table().infos(); }
  /// Reads and validates the options; throws tcbench::Error naming the bad option.
  static Options from(const OptionReader& reader) {
    Options out;
    option_table().read(reader, out);
    out.validate();
    return out;
  }
  /// The registry's factory: the strategy with the options read by its table.
  static StrategyFactory factory() {
    return [](const StrategyOptions& options) -> std::unique_ptr<Strategy> {
      return std::make_unique<TabledStrategy>(
          from(OptionReader(option_table().strategy(), options, option_infos())));
    };
  }

 private:
  Options options_;
};

/// Registers the TabledStrategy `S` under the name, description and options of its table, with the
/// codec of its costs (optional); see register_strategy for the checks.
template <class S>
void register_tabled_strategy(TerminalCostCodec codec = {}) {
  register_strategy(S::option_table().info(), S::factory(), std::move(codec));
}

}  // namespace tcbench
