#include "tcbench/suite/suite.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <filesystem>
#include <optional>
#include <set>

#include "suite/canonical.hpp"
#include "suite/sections.hpp"
#include "tcbench/io/file_text.hpp"

namespace tcbench {

const SolverProfile* SuiteSpec::find_solver_profile(std::string_view profile_name) const {
  for (const auto& p : solver_profiles) {
    if (p.name == profile_name) return &p;
  }
  return nullptr;
}

bool TerminalSpec::runs_on(const SystemSpec& system) const {
  return !file || (file->system == system.name && file->parameters == system.resolved_params);
}

const std::vector<int>& TerminalSpec::horizons_on(const SystemSpec& system) const {
  static const std::vector<int> none;
  if (!runs_on(system)) return none;
  return horizons.empty() ? system.horizons : horizons;
}

std::string output_copy_terminal_file(std::size_t index) {
  return fmt::format("terminal_files/terminal-{}.json", index);
}

bool ReportSpec::shows(const std::string& system, const std::string& terminal, int horizon,
                       std::size_t x0_index) const {
  for (const auto& f : trajectories) {
    if (f.system == system && f.horizon == horizon && f.x0_index == x0_index &&
        std::find(f.terminals.begin(), f.terminals.end(), terminal) != f.terminals.end()) {
      return true;
    }
  }
  return false;
}

namespace {

// Two [[system]] entries with the same problem and parameters may share no (initial state, horizon)
// pair: such scenarios would have the same content and id.
void check_repeated_scenarios(const detail::TomlReader& r, const SuiteSpec& spec) {
  for (std::size_t j = 1; j < spec.systems.size(); ++j) {
    const SystemSpec& b = spec.systems[j];
    const std::string content_b = detail::canonical_system(b.name, b.resolved_params);
    for (std::size_t i = 0; i < j; ++i) {
      const SystemSpec& a = spec.systems[i];
      if (detail::canonical_system(a.name, a.resolved_params) != content_b) continue;
      std::optional<int> common_horizon;
      for (const auto& term : spec.terminals) {
        const auto& hs_a = term.horizons_on(a);
        for (const int h : term.horizons_on(b)) {
          if (std::find(hs_a.begin(), hs_a.end(), h) != hs_a.end()) {
            common_horizon = h;
            break;
          }
        }
        if (common_horizon) break;
      }
      if (!common_horizon) continue;
      std::set<std::string> states_a;
      for (const auto& x : a.initial_states.states) states_a.insert(detail::canonical_vector(x));
      for (const auto& x : b.initial_states.states) {
        const std::string key = detail::canonical_vector(x);
        if (states_a.contains(key)) {
          r.fail(b.location,
                 fmt::format("system[{}] ('{}') repeats scenarios of system[{}] ('{}'): same problem "
                             "and parameters, and both have initial state [{}] and horizon {}",
                             j, b.label, i, a.label, key, *common_horizon));
        }
      }
    }
  }
}

SuiteSpec parse(const detail::TomlReader& r, std::string_view text, SuiteOrigin origin) {
  using namespace detail;
  const toml::table root = r.parse(text);
  r.check_keys(root, "",
               {"suite", "reference", "solver", "system", "terminal", "horizons", "studies", "report"});
  SuiteSpec spec;
  spec.source = r.source();
  parse_suite_table(r, root, spec);
  parse_reference_table(r, root, spec);
  parse_solver_profiles(r, root, spec);
  if (const toml::node* h = root.get("horizons")) spec.horizons = parse_horizons(r, *h, "horizons");
  parse_systems(r, root, spec);
  parse_terminals(r, root, spec, origin);
  parse_studies(r, root, spec);
  parse_report_table(r, root, spec, origin);
  check_repeated_scenarios(r, spec);
  return spec;
}

}  // namespace

SuiteSpec parse_suite_string(std::string_view text, std::string source_name, SuiteOrigin origin) {
  return parse(detail::TomlReader(std::move(source_name)), text, origin);
}

SuiteSpec parse_suite_file(const std::string& path, SuiteOrigin origin) {
  // An ifstream opens a directory without complaint and reads nothing from it.
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    throw SuiteError({path, 1, 1}, "cannot open the suite file: it is a directory");
  }
  const auto text = read_file_text(path);
  if (!text) throw SuiteError({path, 1, 1}, "cannot open the suite file");
  return parse_suite_string(*text, path, origin);
}

}  // namespace tcbench
