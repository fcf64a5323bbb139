#pragma once
/// \file terminal/option_table.hpp
/// A strategy's name, description and key=value options, each declared once: per key its name, its
/// default (as the text a user would type), its meaning, how its text is read into the strategy's
/// Options struct and how the stored value is checked. The Options struct's defaults (the default
/// texts, read like user input: TabledOptions), the StrategyInfo line of `tcbench list`, option
/// parsing and validation all come from it.

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "tcbench/error.hpp"
#include "tcbench/terminal/option_reader.hpp"
#include "tcbench/terminal/strategy.hpp"
#include "tcbench/value_check.hpp"

namespace tcbench {

template <class O>
struct OptionSpec {
  std::string name;
  std::string default_text;
  std::string meaning;
  /// Reads the key's text into the struct. A text of the wrong type throws (OptionReader's
  /// message); a value that cannot be stored (a negative seed) is a complaint. Empty for a field
  /// that is set in code only: it is checked, but it is no key.
  std::function<Complaint(const OptionReader& reader, const std::string& key, O& out)> read;
  /// Checks the stored value (empty: always valid).
  std::function<Complaint(const O& options)> check;
};

/// A key whose text is read by `parse` (a member function of OptionReader, or any function of the
/// reader and the key) into `field`, which `check` validates.
template <class O, class M, class T, class Parse>
OptionSpec<O> option(std::string name, std::string default_text, std::string meaning, T M::*field,
                     Parse parse, ValueCheck<T> check = nullptr) {
  OptionSpec<O> spec{std::move(name), std::move(default_text), std::move(meaning), nullptr, nullptr};
  spec.read = [field, parse](const OptionReader& r, const std::string& key, O& o) -> Complaint {
    o.*field = std::invoke(parse, r, key);
    return std::nullopt;
  };
  if (check) spec.check = [field, check](const O& o) { return check(o.*field); };
  return spec;
}

template <class O, class M>
OptionSpec<O> integer_option(std::string name, std::string default_text, std::string meaning, int M::*field,
                             ValueCheck<int> check = nullptr) {
  return option<O>(std::move(name), std::move(default_text), std::move(meaning), field,
                   &OptionReader::integer, std::move(check));
}

template <class O, class M>
OptionSpec<O> number_option(std::string name, std::string default_text, std::string meaning, double M::*field,
                            ValueCheck<double> check = nullptr) {
  return option<O>(std::move(name), std::move(default_text), std::move(meaning), field, &OptionReader::number,
                   std::move(check));
}

/// A seed: an integer >= 0 (checked as it is read, since the stored value is unsigned).
template <class O, class M>
OptionSpec<O> seed_option(std::string name, std::string default_text, std::string meaning,
                          std::uint64_t M::*field) {
  OptionSpec<O> spec{std::move(name), std::move(default_text), std::move(meaning), nullptr, nullptr};
  spec.read = [field](const OptionReader& r, const std::string& key, O& o) -> Complaint {
    const int v = r.integer(key);
    if (v < 0) return fmt::format("must be >= 0, got {}", v);
    o.*field = static_cast<std::uint64_t>(v);
    return std::nullopt;
  };
  return spec;
}

/// vbar: "auto" (nullopt) or a finite number >= 0; `says_value` adds ", got VALUE" to the complaint.
template <class O, class M>
OptionSpec<O> vbar_option(std::string name, std::string meaning, std::optional<double> M::*field,
                          bool says_value) {
  const auto parse = [](const OptionReader& r, const std::string& key) -> std::optional<double> {
    if (r.text(key) == "auto") return std::nullopt;
    return r.number(key);
  };
  const ValueCheck<std::optional<double>> check = [says_value](const std::optional<double>& v) -> Complaint {
    if (!v || (std::isfinite(*v) && *v >= 0.0)) return std::nullopt;
    return says_value ? fmt::format("must be 'auto' or a finite number >= 0, got {}", *v)
                      : std::string("must be 'auto' or a finite number >= 0");
  };
  return option<O>(std::move(name), "auto", std::move(meaning), field, parse, check);
}

/// An option that is "auto" (nullopt: derived from the problem when the strategy trains,
/// docs/theory.md §8.2) or a value `check` accepts. `meaning` states the rule first, so that
/// `tcbench list` shows "KEY=auto (auto: RULE; ...)".
template <class O, class M, class T>
OptionSpec<O> auto_option(std::string name, std::string meaning, std::optional<T> M::*field,
                          ValueCheck<T> check) {
  OptionSpec<O> spec{std::move(name), "auto", std::move(meaning), nullptr, nullptr};
  spec.read = [field](const OptionReader& r, const std::string& key, O& o) -> Complaint {
    const std::string text = r.text(key);
    if (text == "auto") {
      o.*field = std::nullopt;
      return std::nullopt;
    }
    T v{};
    const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
    if (ec != std::errc() || end != text.data() + text.size() || !std::isfinite(static_cast<double>(v))) {
      return fmt::format("must be 'auto' or {}, got '{}'",
                         std::is_integral_v<T> ? "an integer" : "a finite number", text);
    }
    o.*field = v;
    return std::nullopt;
  };
  spec.check = [field, check](const O& o) -> Complaint {
    return o.*field ? check(*(o.*field)) : std::nullopt;
  };
  return spec;
}

/// Strategy `strategy` (its registry name), its `description` for `tcbench list` and its options,
/// read and checked in the order given; `listing` (the keys in the order of `tcbench list`) and
/// `check_order` (the order of the checks) default to it. The orders decide which complaint a
/// request with several bad options gets.
template <class O>
class OptionTable {
 public:
  OptionTable(std::string strategy, std::string description, std::vector<OptionSpec<O>> specs,
              const std::vector<std::string>& listing = {}, const std::vector<std::string>& check_order = {})
      : strategy_(std::move(strategy)), description_(std::move(description)), specs_(std::move(specs)) {
    for (const std::size_t i : order(listing)) {
      if (specs_[i].read) infos_.push_back({specs_[i].name, specs_[i].default_text, specs_[i].meaning});
    }
    check_order_ = order(check_order);
  }

  [[nodiscard]] const std::string& strategy() const { return strategy_; }
  [[nodiscard]] const std::string& description() const { return description_; }
  /// The keys (name, default, meaning) in the order of `tcbench list`.
  [[nodiscard]] const std::vector<OptionInfo>& infos() const { return infos_; }
  [[nodiscard]] StrategyInfo info() const { return {strategy_, description_, infos_}; }

  /// Stores every key's default into `out`.
  void set_defaults(O& out) const { read(OptionReader(strategy_, {}, infos_), out); }
  /// Reads every key (the reader supplies the defaults of keys not given); throws tcbench::Error
  /// "strategy 'NAME': ..." at the first bad one.
  void read(const OptionReader& reader, O& out) const {
    for (const auto& spec : specs_) {
      if (!spec.read) continue;
      if (Complaint c = spec.read(reader, spec.name, out)) throw Error(message(spec.name, *c));
    }
  }
  /// "option 'KEY' ..." for the first stored value that fails its check.
  [[nodiscard]] Complaint first_complaint(const O& options) const {
    for (const std::size_t i : check_order_) {
      if (!specs_[i].check) continue;
      if (Complaint c = specs_[i].check(options)) return keyed(specs_[i].name, *c);
    }
    return std::nullopt;
  }
  /// Throws tcbench::Error "strategy 'NAME': ..." when a stored value fails its check.
  void validate(const O& options) const {
    if (Complaint c = first_complaint(options)) throw Error(fmt::format("strategy '{}': {}", strategy_, *c));
  }
  /// "strategy 'NAME': option 'KEY' ...", the one form of every strategy's complaints.
  [[nodiscard]] std::string message(const std::string& key, const std::string& complaint) const {
    return fmt::format("strategy '{}': {}", strategy_, keyed(key, complaint));
  }

 private:
  // "option 'KEY' ...": the one form of a complaint about a key, in read() and in the checks alike.
  [[nodiscard]] static std::string keyed(const std::string& key, const std::string& complaint) {
    return fmt::format("option '{}' {}", key, complaint);
  }
  // Indices of the specs in the order of `keys` (every key once; empty: declaration order).
  [[nodiscard]] std::vector<std::size_t> order(const std::vector<std::string>& keys) const {
    std::vector<std::size_t> out;
    for (std::size_t i = 0; i < specs_.size(); ++i) out.push_back(i);
    if (keys.empty()) return out;
    if (keys.size() != specs_.size()) throw Error("option table: an order must name every key once");
    for (std::size_t k = 0; k < keys.size(); ++k) {
      const auto it =
          std::find_if(specs_.begin(), specs_.end(), [&](const auto& s) { return s.name == keys[k]; });
      if (it == specs_.end()) throw Error(fmt::format("option table: no key '{}'", keys[k]));
      out[k] = static_cast<std::size_t>(it - specs_.begin());
    }
    return out;
  }

  std::string strategy_;
  std::string description_;
  std::vector<OptionSpec<O>> specs_;
  std::vector<OptionInfo> infos_;
  std::vector<std::size_t> check_order_;
};

/// The Options struct of the strategy whose option fields are `Fields`, with the defaults and checks
/// of its option table: the strategy's source defines
///   const OptionTable<Fields>& option_table_of(std::type_identity<Fields>);
template <class Fields>
struct TabledOptions : Fields {
  /// The table's defaults.
  TabledOptions() { option_table_of(std::type_identity<Fields>{}).set_defaults(*this); }
  /// Throws tcbench::Error "strategy 'NAME': ..." naming the first invalid field.
  void validate() const { option_table_of(std::type_identity<Fields>{}).validate(*this); }
};

}  // namespace tcbench
