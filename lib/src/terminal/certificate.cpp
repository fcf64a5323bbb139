#include "tcbench/terminal/certificate.hpp"

#include <fmt/format.h>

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

std::string Certificate::horizon_audit() const {
  if (!horizon) return {};
  if (!std::all_of(audits.begin(), audits.end(), [](const SelfCheck& a) { return a.passed; }))
    return kHorizonAuditFailed;
  const bool none_applied = std::all_of(audits.begin(), audits.end(), [](const SelfCheck& a) {
    return a.detail.starts_with(kNotCheckedPrefix);
  });
  return none_applied ? kNotCheckedPrefix : kHorizonAuditPassed;
}

void Certificate::set_auto(const std::string& name, double value) {
  for (auto& a : auto_options) {
    if (a.name == name) {
      a.value = value;
      return;
    }
  }
  auto_options.push_back({name, value});
}

std::string Certificate::auto_options_text() const {
  std::string out;
  for (const auto& a : auto_options)
    out += fmt::format("{}{} = {}", out.empty() ? "" : "; ", a.name, a.value);
  return out;
}

// Six significant digits: the set names where the constants were measured and groups certificates
// measured on the same one; the exact value is the option's (auto_options) or a constant's.
std::string box_set_text(double half_width, int n) {
  return fmt::format("Omega = [-{:.6g}, {:.6g}]^{}", half_width, half_width, n);
}

std::string ball_set_text(double epsilon) { return fmt::format("B_eps = {{x'Qx <= {:.6g}}}", epsilon); }

}  // namespace tcbench
