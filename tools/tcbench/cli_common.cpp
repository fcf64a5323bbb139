#include "cli_common.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <charconv>
#include <cmath>
#include <filesystem>

#include "tcbench/spelling.hpp"
#include "tcbench/systems/catalog.hpp"

namespace tcbench::cli {
namespace {

std::string& name_storage() {
  static std::string name = "tcbench";
  return name;
}

}  // namespace

const std::string& program_name() { return name_storage(); }

void set_program_name(const char* argv0) {
  std::filesystem::path path = argv0 != nullptr ? argv0 : "";
  if (path == "/proc/self/exe") {
    std::error_code ec;
    path = std::filesystem::read_symlink(path, ec);
  }
  const std::string name = path.filename().string();
  name_storage() = name.empty() ? "tcbench" : name;
}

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

UsageError not_one_of(const std::string& flag, const std::vector<std::string>& names,
                      const std::string& got) {
  const auto best = closest_name(got, names);
  return UsageError(fmt::format("{} must be one of {}, got '{}'{}", flag, fmt::join(names, ", "), got,
                                best ? fmt::format(" (did you mean '{}'?)", *best) : std::string()));
}

OcpBackend parse_backend_flag(const std::string& name) {
  if (const auto backend = parse_ocp_backend(name)) return *backend;
  throw not_one_of("--backend", {kOcpBackendNames.names.begin(), kOcpBackendNames.names.end()}, name);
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
  cmd.add_option("--system", args.system, fmt::format("System name (see '{} list')", program_name()))
      ->required();
  cmd.add_option("--terminal", args.terminal,
                 fmt::format("Terminal-cost strategy (see '{} list')", program_name()))
      ->required();
  cmd.add_option("--set", args.strategy_options, "Strategy option key=value (repeatable)");
  cmd.add_option("--param", args.system_parameters, "System parameter key=value (repeatable)");
}

std::string no_result_line(std::size_t errors, std::size_t crashed, std::size_t rows, const std::string& dir,
                           const std::string& hint) {
  return fmt::format(
      "{}: {} of {} scenarios did not run to a result: {} error, {} crashed (see {}/results.csv, status "
      "and message); {}",
      program_name(), errors + crashed, rows, errors, crashed, dir, hint);
}

}  // namespace tcbench::cli
