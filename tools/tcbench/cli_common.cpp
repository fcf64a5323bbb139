#include "cli_common.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <charconv>
#include <cmath>

#include "tcbench/spelling.hpp"
#include "tcbench/systems/catalog.hpp"

namespace tcbench::cli {

Vector parse_vector(const std::string& text, const std::string& flag) {
  std::vector<double> values;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t end = std::min(text.find(',', start), text.size());
    std::string item = text.substr(start, end - start);
    // Trim spaces so that "0.4, -0.4" works when quoted.
    item.erase(0, item.find_first_not_of(' '));
    item.erase(item.find_last_not_of(' ') + 1);
    double v = 0.0;
    auto [ptr, ec] = std::from_chars(item.data(), item.data() + item.size(), v);
    if (item.empty() || ec != std::errc() || ptr != item.data() + item.size()) {
      throw UsageError(fmt::format(
          "{}: '{}' is not a number (expected comma-separated numbers, e.g. 0.4,-0.4,0,0)", flag, item));
    }
    if (!std::isfinite(v)) throw UsageError(fmt::format("{}: entries must be finite, got '{}'", flag, item));
    values.push_back(v);
    if (end == text.size()) break;
    start = end + 1;
  }
  return Eigen::Map<Vector>(values.data(), static_cast<Eigen::Index>(values.size()));
}

OcpBackend parse_backend_flag(const std::string& name) {
  if (const auto backend = parse_ocp_backend(name)) return *backend;
  const std::vector<std::string> names(kOcpBackendNames.names.begin(), kOcpBackendNames.names.end());
  const auto best = closest_name(name, names);
  throw UsageError(fmt::format("--backend must be one of {}, got '{}'{}", fmt::join(names, ", "), name,
                               best ? fmt::format(" (did you mean '{}'?)", *best) : std::string()));
}

// --backend (run, slurm): every solver profile of the suite on that back end, so that one suite file serves
// the cross-check of the back ends (docs/benchmarking.md) without a copy per back end. Scenario ids hash only
// a non-default back end, so `--backend ipopt` leaves an Ipopt suite's ids as they are. A profile setting
// the other back end cannot use (an Ipopt-only key away from its default) is a usage error naming it.
void override_backend(SuiteSpec& spec, const std::string& flag) {
  const OcpBackend backend = parse_backend_flag(flag);
  for (auto& p : spec.solver_profiles) {
    p.settings.backend = backend;
    if (auto problem = p.settings.validate()) {
      throw UsageError(fmt::format("--backend {}: solver profile '{}' ({}): {}", flag, p.name,
                                   p.location.to_string(), *problem));
    }
  }
}

StrategyOptions parse_key_values(const std::vector<std::string>& items, const std::string& flag) {
  StrategyOptions out;
  for (const auto& item : items) {
    const auto eq = item.find('=');
    if (eq == std::string::npos || eq == 0) {
      throw UsageError(fmt::format("{}: expected key=value, got '{}'", flag, item));
    }
    out[item.substr(0, eq)] = item.substr(eq + 1);
  }
  return out;
}

ParameterOverrides ProblemArgs::overrides() const {
  ParameterOverrides out;
  for (const auto& [k, v] : parse_key_values(system_parameters, "--param"))
    out[k] = parse_vector(v, "--param " + k)(0);
  return out;
}

Problem ProblemArgs::problem() const { return make_problem(system, overrides()); }

void add_problem_options(CLI::App& cmd, ProblemArgs& args) {
  cmd.add_option("--system", args.system, "System name (see 'tcbench list')")->required();
  cmd.add_option("--terminal", args.terminal, "Terminal-cost strategy (see 'tcbench list')")->required();
  cmd.add_option("--set", args.strategy_options, "Strategy option key=value (repeatable)");
  cmd.add_option("--param", args.system_parameters, "System parameter key=value (repeatable)");
}

std::string no_result_line(std::size_t errors, std::size_t crashed, std::size_t rows, const std::string& dir,
                           const std::string& hint) {
  return fmt::format(
      "tcbench: {} of {} scenarios did not run to a result: {} error, {} crashed (see {}/results.csv, status "
      "and message); {}",
      errors + crashed, rows, errors, crashed, dir, hint);
}

nlohmann::json json_number(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

}  // namespace tcbench::cli
