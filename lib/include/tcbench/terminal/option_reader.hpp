#pragma once
/// \file terminal/option_reader.hpp
/// Typed access to a strategy's key=value options with validation against the declared keys.

#include <string>
#include <vector>

#include "tcbench/terminal/strategy.hpp"

namespace tcbench {

class OptionReader {
 public:
  /// Throws tcbench::Error when `given` holds a key that `declared` does not (naming the valid keys).
  OptionReader(std::string owner, const StrategyOptions& given, const std::vector<OptionInfo>& declared);

  [[nodiscard]] double number(const std::string& key) const;
  [[nodiscard]] int integer(const std::string& key) const;
  [[nodiscard]] std::string text(const std::string& key) const;

 private:
  [[nodiscard]] const std::string& raw(const std::string& key) const;
  std::string owner_;
  StrategyOptions values_;
};

}  // namespace tcbench
