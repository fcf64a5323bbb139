#pragma once
/// \file sweep/suite.hpp
/// A benchmark suite: the TOML file that `tcbench run SUITE` reads, parsed and validated into a
/// SuiteSpec. The format is documented key by key in docs/suite-format.md.
///
/// Validation is complete before any work starts: syntax, unknown keys (with a did-you-mean
/// suggestion), types, required keys, ranges, non-finite numbers, system and strategy names,
/// system parameters (the Problem is built with make_problem), strategy options (the Strategy is
/// created with make_strategy, but not trained), initial states against the state box X, duplicate
/// labels and duplicate grid entries. Every mistake throws one SuiteError whose what() is exactly
///
///     FILE:LINE:COL: what is wrong
///
/// with the position of the offending node (for a missing key: the position of its table).
///
/// A SuiteSpec is plain data: everything the sweeper needs to expand the grid (sweep/scenario.hpp)
/// without looking at the TOML again. Initial states given as a grid or as samples are resolved
/// into explicit vectors here, deterministically.

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "tcbench/closed_loop.hpp"
#include "tcbench/error.hpp"
#include "tcbench/horizon.hpp"
#include "tcbench/linalg.hpp"
#include "tcbench/ocp/ocp_solver.hpp"
#include "tcbench/reference.hpp"
#include "tcbench/systems/catalog.hpp"
#include "tcbench/terminal/strategy.hpp"

namespace tcbench {

/// A position in a suite file: 1-based line and column (in characters of the line, as toml++ counts).
struct SourceLocation {
  std::string file;
  int line = 1;
  int column = 1;

  /// "FILE:LINE:COL".
  [[nodiscard]] std::string to_string() const;
};

/// A mistake in a suite file (or a grid that exceeds its limit). what() is exactly
/// "FILE:LINE:COL: message", one line.
class SuiteError : public Error {
 public:
  SuiteError(SourceLocation location, const std::string& message);

  [[nodiscard]] const SourceLocation& location() const { return location_; }
  /// The message without the position prefix.
  [[nodiscard]] const std::string& message() const { return message_; }

 private:
  SourceLocation location_;
  std::string message_;
};

/// Hard ceiling on the initial states one [[system]] may generate (grid or samples), enforced at
/// parse time so that a typo in `points` cannot exhaust memory. Independent of max_scenarios.
inline constexpr std::size_t kMaxInitialStatesPerSystem = 1'000'000;
/// Hard ceiling on the points of a curve's c range and of a horizon range.
inline constexpr std::size_t kMaxRangePoints = 1'000'000;

/// How a system's initial states were given; `states` always holds the resolved list.
enum class InitialStateKind {
  kList,     ///< explicit list of vectors
  kGrid,     ///< tensor grid: points[i] equally spaced values in [lower[i], upper[i]] per coordinate
  kSamples,  ///< `count` seeded uniform samples in [lower, upper]
};

struct InitialStateSpec {
  InitialStateKind kind = InitialStateKind::kList;
  /// Grid and samples only: the bounds (each inside the state box X).
  Vector lower;
  Vector upper;
  /// Grid only: points per coordinate (>= 1; 1 gives the midpoint).
  std::vector<int> points;
  /// Samples only: number of samples and the seed of their generator (the suite seed unless given).
  int count = 0;
  std::uint64_t seed = 0;
  /// The resolved initial states, each of size nx and inside X, pairwise distinct. Grid order is
  /// lexicographic with the last coordinate varying fastest; samples in generation order.
  std::vector<Vector> states;
  SourceLocation location;
};

/// One [[system]] entry.
struct SystemSpec {
  std::string label;  ///< unique among the systems; defaults to `name`
  std::string name;   ///< a registered problem (system_catalog())
  /// The overrides as written in the file.
  ParameterOverrides params;
  /// Every parameter of the problem: the catalog defaults with the overrides applied. This is what
  /// scenarios carry and what their ids hash (so an id changes when a library default changes).
  ParameterOverrides resolved_params;
  int nx = 0;
  int nu = 0;
  InitialStateSpec initial_states;
  /// Horizons of this system: its own `horizons` if given, else the suite's [horizons].
  std::vector<int> horizons;
  bool own_horizons = false;
  SourceLocation location;
};

/// One [[terminal]] entry.
struct TerminalSpec {
  std::string label;  ///< unique among the terminals; defaults to `name`
  std::string name;   ///< a registered strategy (strategy_catalog())
  /// The options as written (TOML values converted to text, see docs/suite-format.md).
  StrategyOptions options;
  /// Every declared option of the strategy: the catalog defaults with `options` applied.
  StrategyOptions resolved_options;
  SourceLocation location;
};

/// A named solver profile ([solver.NAME]); "default" always exists.
struct SolverProfile {
  std::string name;
  SolverSettings settings;
  SourceLocation location;
};

/// studies.min_horizon: the empirical minimal stabilising horizon, searched over [n_min, n_max].
struct MinHorizonStudy {
  bool enabled = false;
  int n_min = 1;
  int n_max = 100;
  SourceLocation location;
};

/// One [[studies.curve]]: a theoretical horizon curve, currently kind "seed_horizon_vs_c" (N_vbar of
/// the seed's Theorem 5 against c = c_e + c_delta, horizon::seed_horizon).
struct CurveSpec {
  std::string kind;
  std::string label;  ///< unique among the curves; defaults to `kind`
  std::vector<double> c;
  double gamma = 0.0;
  double epsilon = 0.0;
  double vbar = 0.0;
  /// The readings to plot, in the order A, B ("both" gives both).
  std::vector<horizon::Reading> readings;
  SourceLocation location;
};

struct StudiesSpec {
  bool closed_loops = true;
  MinHorizonStudy min_horizon;
  bool certificates = true;
  /// The solver profiles that form a scenario axis, in the order given (default {"default"}).
  std::vector<std::string> solver_profiles{"default"};
  std::vector<CurveSpec> curves;
};

/// A parsed, validated suite.
struct SuiteSpec {
  std::string source;  ///< file name used in messages
  std::string name;    ///< [A-Za-z0-9_-]+, the default output directory reports/<name>/
  std::string description;
  /// steps, convergence_tol, warm_start and on_failure of every closed loop.
  ClosedLoopSettings closed_loop;
  /// Base seed of sampled initial states (scenario seeds derive from ids, see scenario_seed).
  std::uint64_t seed = 1;
  /// Expansions larger than this are refused unless forced (see expand()).
  std::size_t max_scenarios = 20000;
  ReferenceSettings reference;
  /// Every defined profile, "default" first, then the others by name.
  std::vector<SolverProfile> solver_profiles;
  std::vector<SystemSpec> systems;
  std::vector<TerminalSpec> terminals;
  /// The suite-wide horizons ([horizons]); empty when every system has its own.
  std::vector<int> horizons;
  StudiesSpec studies;
  SourceLocation location;                ///< of [suite]
  SourceLocation max_scenarios_location;  ///< of max_scenarios, or of [suite] when not given

  /// The profile of that name, or nullptr.
  [[nodiscard]] const SolverProfile* find_solver_profile(std::string_view name) const;
};

/// Reads and parses a suite file; messages name the file as `path`. An unreadable file throws
/// SuiteError at position 1:1.
SuiteSpec parse_suite_file(const std::string& path);

/// Parses suite text; messages name it `source_name`.
SuiteSpec parse_suite_string(std::string_view text, std::string source_name);

}  // namespace tcbench
