#pragma once
/// \file suite/scenario.hpp
/// The expansion of a SuiteSpec into scenarios: one closed loop per
/// (system, terminal, solver profile, horizon, initial state), each with a stable id.
///
/// Ids. scenario_id() is the FNV-1a 64-bit hash, printed as 16 lower-case hex digits, of the
/// scenario's canonical text (scenario_canonical_text): the system name and ALL its parameters
/// (catalog defaults filled in, sorted by name) and its registered version if it declares one, the
/// strategy name, its version if it declares one, and all its options (likewise),
/// the horizon, x0 printed with round-trip precision, the closed-loop settings, the reference
/// horizon and every field of the solver profile (Ipopt pass-through options sorted); for a cost read
/// from a terminal file also the digest of the numbers that define it (not the file's name). Labels, file
/// order, the x0 index, the profile's name and the thread count do not enter, so a reordered but
/// equivalent suite gives the same ids, and a shard K/N selected by id is the same on every machine.
/// Changing a library default changes the ids of the scenarios that rely on it, deliberately: the
/// content changed.
///
/// Order. expand() lists scenarios by system, then terminal, then solver profile (in the order of
/// studies.solver_profiles), then horizon, then initial state, each in file order.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "tcbench/suite/suite.hpp"

namespace tcbench {

struct Scenario {
  std::string id;  ///< scenario_id(*this)
  /// Hash of the system and terminal content alone: scenarios with equal training_id share one
  /// trained terminal cost (train once per (system, strategy, options)).
  std::string training_id;

  std::size_t system_index = 0;  ///< into SuiteSpec::systems
  std::string system_label;
  std::string system_name;
  ParameterOverrides system_params;  ///< resolved: every parameter of the problem

  std::size_t terminal_index = 0;  ///< into SuiteSpec::terminals
  std::string terminal_label;
  std::string terminal_name;
  StrategyOptions terminal_options;  ///< resolved: every declared option of the strategy
  /// The terminal file the cost is read from instead of training (TerminalSpec::file), or null.
  std::shared_ptr<const TerminalFile> terminal_file;

  int horizon = 0;
  std::string solver_profile;  ///< name of the profile
  SolverSettings solver;       ///< its settings
  std::size_t x0_index = 0;    ///< into the system's initial_states.states
  Vector x0;

  ClosedLoopSettings closed_loop;  ///< steps, convergence_tol, warm_start, on_failure
  ReferenceSettings reference;     ///< V_inf settings
  /// Not one of the suite's grid points: a minimal-horizon search asked for this horizon.
  bool from_search = false;
};

/// `base` at another horizon, with its id (what a search runs); from_search is left to the caller.
Scenario scenario_at(const Scenario& base, int horizon);

/// The canonical text the id hashes (one "key=value" per line, values escaped); for manifests and
/// debugging.
std::string scenario_canonical_text(const Scenario& scenario);

/// 16 hex digits: FNV-1a 64 of scenario_canonical_text(scenario). Ignores scenario.id.
std::string scenario_id(const Scenario& scenario);

/// The training key: FNV-1a 64 of the system and terminal parts of the canonical text.
std::string training_id(const Scenario& scenario);

/// Seed for anything random in a scenario: splitmix64 of the FNV-1a 64 hash of the id text.
std::uint64_t scenario_seed(const std::string& id);

/// Number of scenarios expand() would produce, without building them.
std::size_t count_scenarios(const SuiteSpec& spec);

/// All scenarios of the suite in the documented order. Throws SuiteError (at max_scenarios, or at
/// [suite] when it was not given) when there are more than spec.max_scenarios, unless `force`.
std::vector<Scenario> expand(const SuiteSpec& spec, bool force = false);

/// FNV-1a 64-bit hash of `text` (offset basis 14695981039346656037, prime 1099511628211).
std::uint64_t fnv1a64(std::string_view text);

}  // namespace tcbench
