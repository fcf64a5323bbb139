#include "tcbench/suite/scenario.hpp"

#include <fmt/format.h>

#include <limits>
#include <unordered_map>

#include "suite/canonical.hpp"

namespace tcbench {
namespace {

// First line of every canonical text; bump when the canonical form changes (all ids change).
constexpr std::string_view kScenarioVersion = "tcbench-scenario/1\n";
constexpr std::string_view kTrainingVersion = "tcbench-training/1\n";

std::string hex16(std::uint64_t h) { return fmt::format("{:016x}", h); }

std::uint64_t splitmix64(std::uint64_t z) {
  z += 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

std::string on_failure_text(FailurePolicy p) { return p == FailurePolicy::kStop ? "stop" : "shifted_plan"; }

// The part of the canonical text after the system and terminal parts.
std::string canonical_rest(int horizon, const VectorView& x0, const ClosedLoopSettings& loop,
                           const ReferenceSettings& reference, const std::string& solver_part) {
  std::string out;
  out += fmt::format("horizon={}\n", horizon);
  out += fmt::format("x0={}\n", detail::canonical_vector(x0));
  out += fmt::format("closed_loop.steps={}\n", loop.steps);
  out += fmt::format("closed_loop.convergence_tol={}\n", detail::canonical_double(loop.convergence_tol));
  out += fmt::format("closed_loop.warm_start={}\n", loop.warm_start ? 1 : 0);
  out += fmt::format("closed_loop.on_failure={}\n", on_failure_text(loop.on_failure));
  out += fmt::format("reference.horizon={}\n", reference.horizon);
  out += solver_part;
  return out;
}

// a * b, saturating at the maximum of size_t.
std::size_t saturating_mul(std::size_t a, std::size_t b) {
  if (a != 0 && b > std::numeric_limits<std::size_t>::max() / a)
    return std::numeric_limits<std::size_t>::max();
  return a * b;
}
std::size_t saturating_add(std::size_t a, std::size_t b) {
  return b > std::numeric_limits<std::size_t>::max() - a ? std::numeric_limits<std::size_t>::max() : a + b;
}

}  // namespace

std::uint64_t fnv1a64(std::string_view text) {
  std::uint64_t h = 14695981039346656037ULL;
  for (const char c : text) {
    h ^= static_cast<unsigned char>(c);
    h *= 1099511628211ULL;
  }
  return h;
}

std::string scenario_canonical_text(const Scenario& s) {
  return std::string(kScenarioVersion) + detail::canonical_system(s.system_name, s.system_params) +
         detail::canonical_terminal(s.terminal_name, s.terminal_options, s.terminal_file.get()) +
         canonical_rest(s.horizon, s.x0, s.closed_loop, s.reference, detail::canonical_solver(s.solver));
}

std::string scenario_id(const Scenario& s) { return hex16(fnv1a64(scenario_canonical_text(s))); }

std::string training_id(const Scenario& s) {
  return hex16(
      fnv1a64(std::string(kTrainingVersion) + detail::canonical_system(s.system_name, s.system_params) +
              detail::canonical_terminal(s.terminal_name, s.terminal_options, s.terminal_file.get())));
}

std::uint64_t scenario_seed(const std::string& id) { return splitmix64(fnv1a64(id)); }

Scenario scenario_at(const Scenario& base, int horizon) {
  Scenario s = base;
  s.horizon = horizon;
  s.id = scenario_id(s);
  return s;
}

std::size_t count_scenarios(const SuiteSpec& spec) {
  std::size_t per_profile = 0;
  for (const auto& sys : spec.systems) {
    for (const auto& term : spec.terminals) {
      per_profile = saturating_add(
          per_profile, saturating_mul(sys.initial_states.states.size(), term.horizons_on(sys).size()));
    }
  }
  return saturating_mul(per_profile, spec.studies.solver_profiles.size());
}

namespace {

// A suite that expands to more scenarios than it allows is most likely a mistake in its grids.
void check_expansion_size(const SuiteSpec& spec, std::size_t total, bool force) {
  if (total > spec.max_scenarios && !force) {
    throw SuiteError(spec.max_scenarios_location,
                     fmt::format("suite '{}' expands to {} scenarios, more than max_scenarios = {} (raise "
                                 "max_scenarios or force the expansion)",
                                 spec.name, total, spec.max_scenarios));
  }
}

// The profiles studies.solver_profiles names, in its order.
std::vector<const SolverProfile*> solver_profiles_of(const SuiteSpec& spec) {
  std::vector<const SolverProfile*> profiles;
  for (const auto& name : spec.studies.solver_profiles) {
    const SolverProfile* p = spec.find_solver_profile(name);
    if (p == nullptr) {
      throw SuiteError(spec.location,
                       fmt::format("studies.solver_profiles names an undefined profile '{}'", name));
    }
    profiles.push_back(p);
  }
  return profiles;
}

// `s` (not yet in `out`) must not share its id with a scenario before it; `seen` indexes `out` by id.
void check_unique_id(const Scenario& s, const std::vector<Scenario>& out,
                     std::unordered_map<std::string, std::size_t>& seen, const SystemSpec& sys) {
  if (auto [it, inserted] = seen.try_emplace(s.id, out.size()); !inserted) {
    // The parser rejects repeated content, so this is a 64-bit hash collision.
    const Scenario& other = out[it->second];
    throw SuiteError(sys.location,
                     fmt::format("scenario id {} is shared by ({}, {}, N={}, x0 #{}) and ({}, {}, N={}, "
                                 "x0 #{})",
                                 s.id, other.system_label, other.terminal_label, other.horizon,
                                 other.x0_index, s.system_label, s.terminal_label, s.horizon, s.x0_index));
  }
}

}  // namespace

std::vector<Scenario> expand(const SuiteSpec& spec, bool force) {
  const std::size_t total = count_scenarios(spec);
  check_expansion_size(spec, total, force);

  const std::vector<const SolverProfile*> profiles = solver_profiles_of(spec);
  std::vector<std::string> solver_parts;
  for (const SolverProfile* p : profiles) solver_parts.push_back(detail::canonical_solver(p->settings));

  std::vector<Scenario> out;
  out.reserve(total);
  std::unordered_map<std::string, std::size_t> seen;
  for (std::size_t si = 0; si < spec.systems.size(); ++si) {
    const SystemSpec& sys = spec.systems[si];
    const std::string system_part = detail::canonical_system(sys.name, sys.resolved_params);
    for (std::size_t ti = 0; ti < spec.terminals.size(); ++ti) {
      const TerminalSpec& term = spec.terminals[ti];
      const std::string terminal_part =
          detail::canonical_terminal(term.name, term.resolved_options, term.file.get());
      const std::string train = hex16(fnv1a64(std::string(kTrainingVersion) + system_part + terminal_part));
      const std::string prefix = std::string(kScenarioVersion) + system_part + terminal_part;
      for (std::size_t pi = 0; pi < profiles.size(); ++pi) {
        for (const int horizon : term.horizons_on(sys)) {
          for (std::size_t xi = 0; xi < sys.initial_states.states.size(); ++xi) {
            Scenario s;
            s.training_id = train;
            s.system_index = si;
            s.system_label = sys.label;
            s.system_name = sys.name;
            s.system_params = sys.resolved_params;
            s.terminal_index = ti;
            s.terminal_label = term.label;
            s.terminal_name = term.name;
            s.terminal_options = term.resolved_options;
            s.terminal_file = term.file;
            s.horizon = horizon;
            s.solver_profile = profiles[pi]->name;
            s.solver = profiles[pi]->settings;
            s.x0_index = xi;
            s.x0 = sys.initial_states.states[xi];
            s.closed_loop = spec.closed_loop;
            s.reference = spec.reference;
            s.id = hex16(fnv1a64(
                prefix + canonical_rest(horizon, s.x0, s.closed_loop, s.reference, solver_parts[pi])));
            check_unique_id(s, out, seen, sys);
            out.push_back(std::move(s));
          }
        }
      }
    }
  }
  return out;
}

}  // namespace tcbench
