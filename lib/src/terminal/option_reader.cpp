#include "tcbench/terminal/option_reader.hpp"

#include <fmt/format.h>

#include <charconv>
#include <cmath>

#include "tcbench/error.hpp"
#include "tcbench/spelling.hpp"

namespace tcbench {

OptionReader::OptionReader(std::string owner, const StrategyOptions& given,
                           const std::vector<OptionInfo>& declared)
    : owner_(std::move(owner)) {
  std::vector<std::string> valid;
  for (const auto& d : declared) {
    values_[d.name] = d.default_value;
    valid.push_back(d.name);
  }
  for (const auto& [key, value] : given) {
    if (!values_.contains(key)) {
      throw Error(fmt::format("strategy '{}' has no option '{}'{}", owner_, key,
                              valid.empty() ? std::string(" (valid: none)") : name_hint(key, valid)));
    }
    values_[key] = value;
  }
}

const std::string& OptionReader::raw(const std::string& key) const {
  auto it = values_.find(key);
  if (it == values_.end())
    throw Error(fmt::format("strategy '{}': option '{}' is not declared", owner_, key));
  return it->second;
}

double OptionReader::number(const std::string& key) const {
  const std::string& s = raw(key);
  double v = 0.0;
  auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || end != s.data() + s.size() || !std::isfinite(v)) {
    throw Error(fmt::format("strategy '{}': option '{}' must be a finite number, got '{}'", owner_, key, s));
  }
  return v;
}

int OptionReader::integer(const std::string& key) const {
  const std::string& s = raw(key);
  int v = 0;
  auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || end != s.data() + s.size()) {
    throw Error(fmt::format("strategy '{}': option '{}' must be an integer, got '{}'", owner_, key, s));
  }
  return v;
}

std::string OptionReader::text(const std::string& key) const { return raw(key); }

}  // namespace tcbench
