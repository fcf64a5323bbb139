#pragma once
/// \file suite/suite.hpp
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
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "tcbench/closed_loop.hpp"
#include "tcbench/error.hpp"
#include "tcbench/horizon_curve.hpp"
#include "tcbench/io/terminal_file.hpp"
#include "tcbench/io/toml_error.hpp"
#include "tcbench/linalg.hpp"
#include "tcbench/ocp/ocp_solver.hpp"
#include "tcbench/reference.hpp"
#include "tcbench/systems/catalog.hpp"
#include "tcbench/terminal/strategy.hpp"

namespace tcbench {

/// A mistake in a suite file (or a grid that exceeds its limit): what() is exactly
/// "FILE:LINE:COL: message", one line.
using SuiteError = TomlError;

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

/// What every [[system]] and [[terminal]] entry has.
struct SuiteEntry {
  std::string label;  ///< unique among the entries of its kind; defaults to `name`
  std::string name;   ///< a registered system (system_catalog()) or strategy (strategy_catalog())
  SourceLocation location;
};

/// One [[system]] entry.
struct SystemSpec : SuiteEntry {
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
};

/// One [[terminal]] entry.
struct TerminalSpec : SuiteEntry {
  /// The options as written (TOML values converted to text, see docs/suite-format.md).
  StrategyOptions options;
  /// Every declared option of the strategy: the catalog defaults with `options` applied (for a
  /// terminal read from a file, the options it was trained with).
  StrategyOptions resolved_options;
  /// Horizons of this terminal on every system (`horizons` of the entry); empty: each system's own.
  /// Lets an expensive variant (e.g. another sample seed) run at a few horizons only.
  std::vector<int> horizons;
  /// `file`: the trained cost read from a terminal file (io/terminal_file.hpp) instead of training;
  /// null for a terminal that is trained. Checked against every system it runs on.
  std::shared_ptr<const TerminalFile> file;

  /// Whether this terminal runs on `system`: always, except that a terminal read from a file runs
  /// only on the systems it was trained for (same name and parameters).
  [[nodiscard]] bool runs_on(const SystemSpec& system) const;
  /// The horizons this terminal runs on `system` (none where it does not run).
  [[nodiscard]] const std::vector<int>& horizons_on(const SystemSpec& system) const;
};

/// A named solver profile ([solver.NAME]); "default" always exists.
struct SolverProfile {
  std::string name;
  SolverSettings settings;
  SourceLocation location;
};

/// studies.min_horizon: the search of the empirical minimal horizon over [n_min, n_max] per system,
/// terminal, solver profile and initial state (sweep/horizon_search.hpp): the smallest N whose loop
/// converges, and with `cost_ratio_within` also the smallest N whose cost is within 1 + delta of V_inf;
/// every [[report.horizon_match]] then searches too.
struct MinHorizonStudy {
  bool enabled = false;
  int n_min = 1;
  int n_max = 100;
  /// Horizons above the found N that must meet the goal too (the monotonicity check).
  int verify = 3;
  std::optional<double> cost_ratio_within;
  SourceLocation location;
};

/// One [[report.trajectories]]: a figure of closed-loop states and inputs of chosen terminals of one
/// system at one horizon and one initial state (e.g. the seed's Fig. 2 and 3).
struct TrajectoryFigureSpec {
  std::string label;   ///< unique among the figures; names the plots
  std::string system;  ///< system label
  int horizon = 0;
  std::size_t x0_index = 0;
  std::vector<std::string> terminals;  ///< terminal labels, in plot order (default: all)
  std::string title;
  SourceLocation location;
};

/// One [[report.horizon_match]]: which horizon each other terminal needs to be as good as a reference
/// closed loop (e.g. the seed's "N = 45 without terminal cost matches AVI at N = 10").
struct HorizonMatchSpec {
  std::string system;                  ///< system label
  std::string terminal;                ///< the reference terminal label
  int horizon = 0;                     ///< the reference horizon
  std::vector<std::string> terminals;  ///< the terminals compared (default: every other terminal)
  SourceLocation location;
};

/// [report]: what the report adds beyond the sweep's files.
struct ReportSpec {
  /// `notes`: a Markdown file (path relative to the suite file) included verbatim at the end of the
  /// report; its text is read at parse time and copied to DIR/notes.md by the sweeper.
  std::string notes_path;
  std::string notes_text;
  std::vector<TrajectoryFigureSpec> trajectories;
  std::vector<HorizonMatchSpec> horizon_matches;
  /// `trajectory_files`: "all" (default) writes trajectories/<id>.csv for every scenario; "figures"
  /// only for the scenarios the figures show (a full grid of trajectories can be tens of MB).
  bool all_trajectory_files = true;

  /// Whether a figure shows this closed loop (system label, terminal label, horizon, x0 index).
  [[nodiscard]] bool shows(const std::string& system, const std::string& terminal, int horizon,
                           std::size_t x0_index) const;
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
  ReportSpec report;
  SourceLocation location;                ///< of [suite]
  SourceLocation max_scenarios_location;  ///< of max_scenarios, or of [suite] when not given

  /// The profile of that name, or nullptr.
  [[nodiscard]] const SolverProfile* find_solver_profile(std::string_view name) const;
};

/// Where a suite file comes from. A sweep keeps a verbatim copy of its suite in the output directory
/// (DIR/suite.toml), the text of its [report] notes file beside it (DIR/notes.md) and its terminal
/// files in DIR/terminal_files/, so that the report and `tcbench merge` can read the copy without the
/// suite's original neighbours.
enum class SuiteOrigin {
  kUserFile,    ///< [report] notes and terminal files are paths relative to the suite file
  kOutputCopy,  ///< they are read from notes.md and terminal_files/ next to the file
};

/// Where an output directory keeps the file of [[terminal]] entry `index` (0-based), relative to it:
/// "terminal_files/terminal-INDEX.json".
std::string output_copy_terminal_file(std::size_t index);

/// Reads and parses a suite file; messages name the file as `path`. An unreadable file throws
/// SuiteError at position 1:1.
SuiteSpec parse_suite_file(const std::string& path, SuiteOrigin origin = SuiteOrigin::kUserFile);

/// Parses suite text; messages name it `source_name` (which also locates the notes file).
SuiteSpec parse_suite_string(std::string_view text, std::string source_name,
                             SuiteOrigin origin = SuiteOrigin::kUserFile);

}  // namespace tcbench
