#include "tcbench/terminal/certificate.hpp"

#include <algorithm>

namespace tcbench {

void Certificate::set(const std::string& name, double value, std::string how) {
  for (auto& c : constants) {
    if (c.name == name) {
      c.value = value;
      c.how = std::move(how);
      return;
    }
  }
  constants.push_back({name, value, std::move(how)});
}

std::optional<double> Certificate::get(const std::string& name) const {
  for (const auto& c : constants) {
    if (c.name == name) return c.value;
  }
  return std::nullopt;
}

bool Certificate::checks_passed() const {
  return std::all_of(checks.begin(), checks.end(), [](const SelfCheck& c) { return c.passed; });
}

std::vector<std::string> Certificate::failed_checks() const {
  std::vector<std::string> names;
  for (const auto& c : checks) {
    if (!c.passed) names.push_back(c.name);
  }
  return names;
}

}  // namespace tcbench
