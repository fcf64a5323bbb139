// Suite files (lib/src/sweep/suite.cpp) and their expansion into scenarios (lib/src/sweep/scenario.cpp):
// valid files parse to the expected spec, every class of mistake gives its exact "FILE:LINE:COL: message",
// scenario ids are stable content hashes, sampled initial states are deterministic and inside the box,
// and max_scenarios is enforced unless forced.
#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <random>
#include <set>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include "tcbench/io/csv.hpp"
#include "tcbench/suite/scenario.hpp"
#include "tcbench/suite/suite.hpp"
#include "tcbench/systems/catalog.hpp"
#include "tcbench/terminal/strategy.hpp"

namespace tcbench {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::StartsWith;

// The what() of the SuiteError that parsing `text` throws, or a marker when it parses.
std::string parse_error(std::string_view text) {
  try {
    (void)parse_suite_string(text, "t.toml");
  } catch (const SuiteError& e) {
    return e.what();
  } catch (const std::exception& e) {
    return std::string("not a SuiteError: ") + e.what();
  }
  return "(parsed without error)";
}

std::string parse_error_file(const std::string& path) {
  try {
    (void)parse_suite_file(path);
  } catch (const SuiteError& e) {
    return e.what();
  }
  return "(parsed without error)";
}

// Lines 1..12 of the studies fixtures: two solver profiles, one system, one terminal; line 13 is
// [studies], so study keys start on line 14.
constexpr std::string_view kStudiesHead = R"([suite]
name = "t"
[solver.fast]
tol = 1e-7
[solver.fast2]
tol = 1e-7
[[system]]
name = "orbital"
initial_states = [[0.1, 0, 0, 0]]
horizons = [5]
[[terminal]]
name = "none"
[studies]
)";

std::set<std::string> ids_of(const std::vector<Scenario>& scenarios) {
  std::set<std::string> ids;
  for (const auto& s : scenarios) ids.insert(s.id);
  return ids;
}

bool strategy_registered(const std::string& name) {
  const auto names = strategy_names();
  return std::find(names.begin(), names.end(), name) != names.end();
}

// ---------------------------------------------------------------------------------------------
// Valid suites

constexpr std::string_view kMinimal = R"([suite]
name = "minimal"

[[system]]
name = "orbital"
initial_states = [[0.4, -0.4, 0, 0], [0.3, 0.2, 0, 0]]

[[terminal]]
name = "none"

[[terminal]]
name = "lqr"

[horizons]
list = [5, 10]
)";

TEST(SuiteParse, MinimalSuiteGetsTheDocumentedDefaults) {
  const SuiteSpec spec = parse_suite_string(kMinimal, "minimal.toml");
  EXPECT_EQ(spec.source, "minimal.toml");
  EXPECT_EQ(spec.name, "minimal");
  EXPECT_EQ(spec.description, "");
  EXPECT_EQ(spec.closed_loop.steps, 150);
  EXPECT_DOUBLE_EQ(spec.closed_loop.convergence_tol, 1e-3);
  EXPECT_TRUE(spec.closed_loop.warm_start);
  EXPECT_EQ(spec.closed_loop.on_failure, FailurePolicy::kShiftedPlan);
  EXPECT_EQ(spec.seed, 1U);
  EXPECT_EQ(spec.max_scenarios, 20000U);
  EXPECT_EQ(spec.reference.horizon, 300);
  ASSERT_EQ(spec.solver_profiles.size(), 1U);
  EXPECT_EQ(spec.solver_profiles[0].name, "default");
  EXPECT_DOUBLE_EQ(spec.solver_profiles[0].settings.tol, SolverSettings{}.tol);
  EXPECT_THAT(spec.studies.solver_profiles, ElementsAre("default"));
  EXPECT_TRUE(spec.studies.closed_loops);
  EXPECT_TRUE(spec.studies.certificates);
  EXPECT_FALSE(spec.studies.min_horizon.enabled);
  EXPECT_TRUE(spec.studies.curves.empty());
  EXPECT_THAT(spec.horizons, ElementsAre(5, 10));

  ASSERT_EQ(spec.systems.size(), 1U);
  const SystemSpec& sys = spec.systems[0];
  EXPECT_EQ(sys.label, "orbital");
  EXPECT_EQ(sys.name, "orbital");
  EXPECT_TRUE(sys.params.empty());
  EXPECT_EQ(sys.resolved_params.size(), 5U);  // dt, x_max, u_max, q, r with their defaults
  EXPECT_DOUBLE_EQ(sys.resolved_params.at("dt"), 0.05);
  EXPECT_EQ(sys.nx, 4);
  EXPECT_EQ(sys.nu, 2);
  EXPECT_EQ(sys.initial_states.kind, InitialStateKind::kList);
  ASSERT_EQ(sys.initial_states.states.size(), 2U);
  EXPECT_EQ(sys.initial_states.states[1], (Vector(4) << 0.3, 0.2, 0, 0).finished());
  EXPECT_THAT(sys.horizons, ElementsAre(5, 10));
  EXPECT_FALSE(sys.own_horizons);
  EXPECT_EQ(sys.location.line, 4);
  EXPECT_EQ(sys.location.column, 1);

  ASSERT_EQ(spec.terminals.size(), 2U);
  EXPECT_EQ(spec.terminals[0].label, "none");
  EXPECT_EQ(spec.terminals[1].name, "lqr");
  EXPECT_TRUE(spec.terminals[1].options.empty());
}

constexpr std::string_view kFull = R"([suite]
name = "full-suite_2"
description = "every key"
steps = 40
convergence_tol = 1e-4
warm_start = false
on_failure = "stop"
seed = 7
max_scenarios = 500

[reference]
horizon = 120

[solver.default]
tol = 1e-7
max_iter = 200
max_cpu_time = 10
mu_strategy = "adaptive"
ipopt = { min_refinement_steps = 1, bound_push = 1.0, linear_solver = "mumps", honor_original_bounds = true }

[solver.loose]
tol = 1e-5
acceptable_tol = 1e-4
print_level = 0
warm_start_mu_init = 1e-5
warm_start_bound_push = 1e-5
reuse_structure = false
min_refinement_steps = 2
mumps_scaling = true

[[system]]
name = "orbital"
label = "orbital-fine"
params = { dt = 0.025, q = 40 }
initial_states = { grid = { lower = [-0.4, -0.2, 0, 0], upper = [0.4, 0.2, 0, 0], points = [3, 2, 1, 1] } }

[[system]]
name = "chen-allgower"
params = { substeps = 8 }
initial_states = { samples = { lower = [-1, -1], upper = [1, 0.5], count = 5 } }
horizons = { range = { from = 2, to = 8, step = 3 } }

[[terminal]]
name = "lqr"
label = "lqr-dare"

[[terminal]]
name = "none"

[horizons]
range = { from = 10, to = 30, step = 10 }

[studies]
closed_loops = false
min_horizon = { n_min = 2, n_max = 60 }
certificates = false
solver_profiles = ["loose", "default"]

[[studies.curve]]
kind = "seed_horizon_vs_c"
c = { from = 0.05, to = 0.97, step = 0.01 }
gamma = 24.4
epsilon = 0.68
vbar = 50.5
reading = "B"
label = "fitted-B"

[[studies.curve]]
kind = "seed_horizon_vs_c"
c = [0, 0.5]
gamma = 2
epsilon = 1
vbar = 0
)";

TEST(SuiteParse, FullSuiteParsesEveryKey) {
  const SuiteSpec spec = parse_suite_string(kFull, "full.toml");
  EXPECT_EQ(spec.name, "full-suite_2");
  EXPECT_EQ(spec.description, "every key");
  EXPECT_EQ(spec.closed_loop.steps, 40);
  EXPECT_DOUBLE_EQ(spec.closed_loop.convergence_tol, 1e-4);
  EXPECT_FALSE(spec.closed_loop.warm_start);
  EXPECT_EQ(spec.closed_loop.on_failure, FailurePolicy::kStop);
  EXPECT_EQ(spec.seed, 7U);
  EXPECT_EQ(spec.max_scenarios, 500U);
  EXPECT_EQ(spec.max_scenarios_location.line, 9);
  EXPECT_EQ(spec.max_scenarios_location.column, 17);
  EXPECT_EQ(spec.reference.horizon, 120);

  ASSERT_EQ(spec.solver_profiles.size(), 2U);
  const SolverSettings& d = spec.solver_profiles[0].settings;
  EXPECT_EQ(spec.solver_profiles[0].name, "default");
  EXPECT_DOUBLE_EQ(d.tol, 1e-7);
  EXPECT_EQ(d.max_iter, 200);
  EXPECT_DOUBLE_EQ(d.max_cpu_time, 10.0);
  EXPECT_EQ(d.mu_strategy, "adaptive");
  // Integers stay integers, floats always read back as floats, booleans are Ipopt's yes/no.
  EXPECT_EQ(d.ipopt_options, (std::map<std::string, std::string>{{"bound_push", "1.0"},
                                                                 {"honor_original_bounds", "yes"},
                                                                 {"linear_solver", "mumps"},
                                                                 {"min_refinement_steps", "1"}}));
  const SolverProfile* loose = spec.find_solver_profile("loose");
  ASSERT_NE(loose, nullptr);
  EXPECT_DOUBLE_EQ(loose->settings.tol, 1e-5);
  EXPECT_DOUBLE_EQ(loose->settings.acceptable_tol, 1e-4);
  EXPECT_DOUBLE_EQ(loose->settings.warm_start_mu_init, 1e-5);
  EXPECT_DOUBLE_EQ(loose->settings.warm_start_bound_push, 1e-5);
  EXPECT_FALSE(loose->settings.reuse_structure);
  EXPECT_EQ(loose->settings.min_refinement_steps, 2);
  EXPECT_TRUE(loose->settings.mumps_scaling);
  EXPECT_EQ(spec.find_solver_profile("nope"), nullptr);

  ASSERT_EQ(spec.systems.size(), 2U);
  const SystemSpec& orb = spec.systems[0];
  EXPECT_EQ(orb.label, "orbital-fine");
  EXPECT_EQ(orb.params, (ParameterOverrides{{"dt", 0.025}, {"q", 40.0}}));
  EXPECT_DOUBLE_EQ(orb.resolved_params.at("dt"), 0.025);
  EXPECT_DOUBLE_EQ(orb.resolved_params.at("x_max"), 0.5);
  EXPECT_EQ(orb.initial_states.kind, InitialStateKind::kGrid);
  EXPECT_THAT(orb.initial_states.points, ElementsAre(3, 2, 1, 1));
  // Lexicographic, last coordinate fastest.
  ASSERT_EQ(orb.initial_states.states.size(), 6U);
  EXPECT_EQ(orb.initial_states.states[0], (Vector(4) << -0.4, -0.2, 0, 0).finished());
  EXPECT_EQ(orb.initial_states.states[1], (Vector(4) << -0.4, 0.2, 0, 0).finished());
  EXPECT_EQ(orb.initial_states.states[2], (Vector(4) << 0.0, -0.2, 0, 0).finished());
  EXPECT_EQ(orb.initial_states.states[5], (Vector(4) << 0.4, 0.2, 0, 0).finished());
  EXPECT_THAT(orb.horizons, ElementsAre(10, 20, 30));
  EXPECT_FALSE(orb.own_horizons);

  const SystemSpec& ca = spec.systems[1];
  EXPECT_EQ(ca.label, "chen-allgower");
  EXPECT_EQ(ca.nx, 2);
  EXPECT_DOUBLE_EQ(ca.resolved_params.at("substeps"), 8.0);
  EXPECT_EQ(ca.initial_states.kind, InitialStateKind::kSamples);
  EXPECT_EQ(ca.initial_states.count, 5);
  EXPECT_EQ(ca.initial_states.seed, 7U);  // the suite seed
  EXPECT_EQ(ca.initial_states.states.size(), 5U);
  EXPECT_THAT(ca.horizons, ElementsAre(2, 5, 8));
  EXPECT_TRUE(ca.own_horizons);

  ASSERT_EQ(spec.terminals.size(), 2U);
  EXPECT_EQ(spec.terminals[0].label, "lqr-dare");
  EXPECT_EQ(spec.terminals[1].label, "none");

  EXPECT_THAT(spec.horizons, ElementsAre(10, 20, 30));
  EXPECT_FALSE(spec.studies.closed_loops);
  EXPECT_FALSE(spec.studies.certificates);
  EXPECT_TRUE(spec.studies.min_horizon.enabled);
  EXPECT_EQ(spec.studies.min_horizon.n_min, 2);
  EXPECT_EQ(spec.studies.min_horizon.n_max, 60);
  EXPECT_THAT(spec.studies.solver_profiles, ElementsAre("loose", "default"));

  ASSERT_EQ(spec.studies.curves.size(), 2U);
  const CurveSpec& c = spec.studies.curves[0];
  EXPECT_EQ(c.kind, "seed_horizon_vs_c");
  EXPECT_EQ(c.label, "fitted-B");
  ASSERT_EQ(c.x.size(), 93U);  // 0.05, 0.06, ..., 0.97 including both ends
  EXPECT_DOUBLE_EQ(c.x.front(), 0.05);
  EXPECT_EQ(c.x[57], 0.62);  // rounded: the sum 0.05 + 57 * 0.01 alone is 0.6200000000000001
  EXPECT_NEAR(c.x.back(), 0.97, 1e-12);
  EXPECT_LE(c.x.back(), 0.97);
  EXPECT_DOUBLE_EQ(c.gamma, 24.4);
  EXPECT_DOUBLE_EQ(c.epsilon, 0.68);
  EXPECT_DOUBLE_EQ(c.vbar, 50.5);
  EXPECT_THAT(c.readings, ElementsAre(horizon::Reading::kB));
  const CurveSpec& c2 = spec.studies.curves[1];
  EXPECT_EQ(c2.label, "seed_horizon_vs_c");  // defaults to the kind
  EXPECT_THAT(c2.x, ElementsAre(0.0, 0.5));
  EXPECT_THAT(c2.readings, ElementsAre(horizon::Reading::kA, horizon::Reading::kB));

  // 6 states x 3 horizons + 5 states x 3 horizons, x 2 terminals x 2 solver profiles.
  EXPECT_EQ(count_scenarios(spec), (18U + 15U) * 2U * 2U);
}

TEST(SuiteParse, HorizonShorthandsAndMinHorizonBoolean) {
  const SuiteSpec spec = parse_suite_string(R"([suite]
name = "t"
[[system]]
name = "linear-scalar"
initial_states = [[1.0]]
horizons = [3, 1, 2]
[[terminal]]
name = "none"
[studies]
min_horizon = true
)",
                                            "t.toml");
  EXPECT_THAT(spec.systems[0].horizons, ElementsAre(3, 1, 2));  // file order
  EXPECT_TRUE(spec.systems[0].own_horizons);
  EXPECT_TRUE(spec.horizons.empty());
  EXPECT_TRUE(spec.studies.min_horizon.enabled);
  EXPECT_EQ(spec.studies.min_horizon.n_max, 100);
}

TEST(SuiteParse, ReadsFiles) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "tcbench_suite_test";
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "minimal.toml").string();
  {
    std::ofstream out(path);
    out << kMinimal;
  }
  const SuiteSpec spec = parse_suite_file(path);
  EXPECT_EQ(spec.source, path);
  EXPECT_EQ(spec.name, "minimal");
  std::filesystem::remove(path);

  try {
    (void)parse_suite_file(path);
    FAIL() << "a missing file parsed";
  } catch (const SuiteError& e) {
    EXPECT_EQ(std::string(e.what()), path + ":1:1: cannot open the suite file");
    EXPECT_EQ(e.message(), "cannot open the suite file");
    EXPECT_EQ(e.location().file, path);
  }
}

TEST(SuiteParse, CommittedSuitesParseWhenTheirStrategiesAreRegistered) {
  for (const char* file : {"quick.toml", "systems.toml"}) {
    const std::string path = std::string(TCBENCH_SOURCE_DIR) + "/suites/" + file;
    bool all_registered = true;
    for (const char* s : {"none", "lqr", "lqr-tail", "adp-pi", "avi"})
      all_registered &= strategy_registered(s);
    if (!all_registered) {
      // Until every strategy is registered, the only acceptable error is the unknown strategy.
      const std::string message = parse_error_file(path);
      EXPECT_THAT(message, HasSubstr("unknown terminal strategy")) << file;
      continue;
    }
    const SuiteSpec spec = parse_suite_file(path);
    const std::vector<Scenario> scenarios = expand(spec);
    EXPECT_EQ(ids_of(scenarios).size(), scenarios.size()) << file;
    EXPECT_EQ(spec.terminals.size(), 5U) << file;
  }
}

// ---------------------------------------------------------------------------------------------
// Errors: one test per class of mistake, with the exact message and position.

TEST(SuiteErrors, SyntaxErrorsCarryTomlPositions) {
  EXPECT_EQ(parse_error("[suite]\nname = \"t\"\nname = \"u\"\n"),
            "t.toml:3:8: syntax error while parsing key-value pair: cannot redefine existing string 'name'");
  EXPECT_EQ(parse_error("[suite]\nsteps = [1, 2\n"),
            "t.toml:2:15: syntax error while parsing array: encountered end-of-file");
  EXPECT_EQ(
      parse_error("[suite]\nname = \"t\"\nsteps = 1e400\n"),
      "t.toml:3:14: syntax error while parsing floating-point: '1e400' could not be interpreted as a value");
}

TEST(SuiteErrors, MessagesStayOnOneLineWhateverTheyQuote) {
  // Found by tests/fuzz/suite_fuzzer: toml++ quotes what it saw, here a line break.
  EXPECT_EQ(parse_error("[suite]\nname = \"t\"\nwarm_start = t\n"),
            "t.toml:3:15: syntax error while parsing boolean: expected 'true', saw 't\\n'");
  // A quoted key may hold any character; it is named escaped.
  EXPECT_EQ(parse_error("[suite]\nname = \"t\"\n\"st\\neps\\t\\u0001\" = 1\n"),
            "t.toml:3:1: unknown key 'st\\neps\\t\\x01' in [suite] (valid keys: name, description, steps, "
            "convergence_tol, warm_start, on_failure, seed, max_scenarios, scenario_time_limit)");
}

TEST(SuiteErrors, UnknownKeysSuggestTheClosestValidKey) {
  EXPECT_EQ(parse_error("[suite]\nname = \"t\"\nstpes = 150\n"),
            "t.toml:3:1: unknown key 'stpes' in [suite] (did you mean 'steps'?)");
  EXPECT_EQ(
      parse_error("[suite]\nname = \"t\"\ncolour = \"red\"\n"),
      "t.toml:3:1: unknown key 'colour' in [suite] (valid keys: name, description, steps, convergence_tol, "
      "warm_start, on_failure, seed, max_scenarios, scenario_time_limit)");
  EXPECT_EQ(parse_error("[suite]\nname = \"t\"\n[horizon]\nlist = [1]\n"),
            "t.toml:3:2: unknown key 'horizon' at the top level (did you mean 'horizons'?)");
  // The first unknown key in the file is reported, whatever the alphabetical order.
  EXPECT_EQ(parse_error("[suite]\nname = \"t\"\nzz = 1\naa = 2\n"),
            "t.toml:3:1: unknown key 'zz' in [suite] (valid keys: name, description, steps, convergence_tol, "
            "warm_start, on_failure, seed, max_scenarios, scenario_time_limit)");
  EXPECT_EQ(parse_error(R"([suite]
name = "t"
[solver.default]
max_iters = 3
)"),
            "t.toml:4:1: unknown key 'max_iters' in [solver.default] (did you mean 'max_iter'?)");
  EXPECT_EQ(parse_error(R"([suite]
name = "t"
[[system]]
name = "orbital"
initial_states = { grid = { lower = [0, 0, 0, 0], upper = [0, 0, 0, 0], pionts = [1, 1, 1, 1] } }
)"),
            "t.toml:5:73: unknown key 'pionts' in [system[0].initial_states.grid] (did you mean 'points'?)");
  EXPECT_EQ(parse_error(std::string(kStudiesHead) + "min_horizon = { enabled = true, nmax = 3 }\n"),
            "t.toml:14:33: unknown key 'nmax' in [studies.min_horizon] (did you mean 'n_max'?)");
}

TEST(SuiteErrors, MissingRequiredKeysPointAtTheirTable) {
  EXPECT_EQ(parse_error("[[system]]\nname = \"orbital\"\n"), "t.toml:1:1: missing required table [suite]");
  EXPECT_EQ(parse_error("# comment\n[suite]\nsteps = 10\n"),
            "t.toml:2:1: missing required key 'name' in [suite]");
  EXPECT_EQ(parse_error("[suite]\nname = \"t\"\n"),
            "t.toml:1:1: missing required [[system]] entries (at least one)");
  EXPECT_EQ(parse_error(R"([suite]
name = "t"
[[system]]
label = "x"
)"),
            "t.toml:3:1: missing required key 'name' in [system[0]]");
  EXPECT_EQ(parse_error(R"([suite]
name = "t"
[[system]]
name = "orbital"
)"),
            "t.toml:3:1: missing required key 'initial_states' in [system[0]]");
  EXPECT_EQ(
      parse_error(R"([suite]
name = "t"
[[system]]
name = "orbital"
initial_states = [[0.1, 0, 0, 0]]
)"),
      "t.toml:3:1: missing key 'horizons' in [system[0]] (required when the suite has no [horizons] table)");
  EXPECT_EQ(parse_error(R"([suite]
name = "t"
[[system]]
name = "orbital"
initial_states = [[0.1, 0, 0, 0]]
horizons = [5]
)"),
            "t.toml:1:1: missing required [[terminal]] entries (at least one)");
  EXPECT_EQ(
      parse_error(std::string(kStudiesHead) + "[[studies.curve]]\nkind = \"seed_horizon_vs_c\"\nc = [0.1]\n"
                                              "gamma = 2\nvbar = 1\n"),
      "t.toml:14:1: missing required key 'epsilon' in [studies.curve[0]]");
}

TEST(SuiteErrors, WrongTypes) {
  EXPECT_EQ(parse_error("[suite]\nname = \"t\"\nsteps = \"150\"\n"),
            "t.toml:3:9: 'suite.steps' must be an integer, got string");
  EXPECT_EQ(parse_error("[suite]\nname = \"t\"\nsteps = 1.5\n"),
            "t.toml:3:9: 'suite.steps' must be an integer, got float");
  EXPECT_EQ(parse_error("[suite]\nname = 3\n"), "t.toml:2:8: 'suite.name' must be a string, got integer");
  EXPECT_EQ(parse_error("[suite]\nname = \"t\"\nwarm_start = 1\n"),
            "t.toml:3:14: 'suite.warm_start' must be a boolean (true or false), got integer");
  EXPECT_EQ(parse_error("suite = 3\n"), "t.toml:1:9: 'suite' must be a table, got integer");
  EXPECT_EQ(parse_error(R"([suite]
name = "t"
[system]
name = "orbital"
)"),
            "t.toml:3:1: 'system' must be an array of tables: write [[system]], not [system]");
  EXPECT_EQ(parse_error(R"([suite]
name = "t"
[solver]
tol = 1e-6
)"),
            "t.toml:4:7: 'solver.tol' must be a table of solver settings ([solver.tol]), got float; settings "
            "belong "
            "in a named profile such as [solver.default]");
  EXPECT_EQ(parse_error(R"([suite]
name = "t"
[[system]]
name = "orbital"
initial_states = [0.1, 0, 0, 0]
)"),
            "t.toml:5:19: 'system[0].initial_states[0]' must be a state (an array of 4 numbers; "
            "initial_states is a "
            "list of states such as [[0.1, 0.2]]), got float");
  EXPECT_EQ(parse_error(R"([suite]
name = "t"
[[system]]
name = "orbital"
initial_states = [["0.1", 0, 0, 0]]
)"),
            "t.toml:5:20: 'system[0].initial_states[0][0]' must be a number, got string");
}

TEST(SuiteErrors, OutOfRangeAndNonFiniteValues) {
  EXPECT_EQ(parse_error("[suite]\nname = \"t\"\nsteps = 0\n"),
            "t.toml:3:9: 'suite.steps' must be >= 1, got 0");
  EXPECT_EQ(parse_error("[suite]\nname = \"t\"\nsteps = -5\n"),
            "t.toml:3:9: 'suite.steps' must be >= 1, got -5");
  EXPECT_EQ(parse_error("[suite]\nname = \"t\"\nsteps = 3000000000\n"),
            "t.toml:3:9: 'suite.steps' must be <= 2147483647, got 3000000000");
  EXPECT_EQ(parse_error("[suite]\nname = \"t\"\nconvergence_tol = nan\n"),
            "t.toml:3:19: 'suite.convergence_tol' must be finite, got nan");
  EXPECT_EQ(parse_error("[suite]\nname = \"t\"\nconvergence_tol = -inf\n"),
            "t.toml:3:19: 'suite.convergence_tol' must be finite, got -inf");
  EXPECT_EQ(parse_error("[suite]\nname = \"t\"\nconvergence_tol = 0\n"),
            "t.toml:3:19: 'suite.convergence_tol' must be positive, got 0");
  EXPECT_EQ(parse_error("[suite]\nname = \"t\"\nseed = -1\n"),
            "t.toml:3:8: 'suite.seed' must be >= 0, got -1");
  EXPECT_EQ(parse_error("[suite]\nname = \"t\"\nmax_scenarios = 0\n"),
            "t.toml:3:17: 'suite.max_scenarios' must be >= 1, got 0");
  EXPECT_EQ(
      parse_error("[suite]\nname = \"t\"\non_failure = \"stpo\"\n"),
      "t.toml:3:14: 'suite.on_failure' must be one of shifted_plan, stop, got 'stpo' (did you mean 'stop'?)");
  EXPECT_EQ(parse_error("[suite]\nname = \"my suite\"\n"),
            "t.toml:2:8: 'suite.name' must match [A-Za-z0-9_-]+ (it names the output directory "
            "reports/<name>/), got "
            "'my suite'");
  EXPECT_EQ(parse_error("[suite]\nname = \"t\"\n[reference]\nhorizon = 0\n"),
            "t.toml:4:11: 'reference.horizon' must be >= 1, got 0");
  EXPECT_EQ(parse_error("[suite]\nname = \"t\"\n[solver.default]\ntol = -1.0\n"),
            "t.toml:4:7: solver profile 'default': tol must be positive, got -1");
  EXPECT_EQ(parse_error("[suite]\nname = \"t\"\n[solver.default]\ntol = 1e-5\n"),
            "t.toml:3:1: solver profile 'default': acceptable_tol must be >= tol, got 1e-06");
  EXPECT_EQ(parse_error("[suite]\nname = \"t\"\n[solver.default]\nmu_strategy = \"adaptve\"\n"),
            "t.toml:4:15: 'solver.default.mu_strategy' must be one of monotone, adaptive, got 'adaptve' (did "
            "you mean "
            "'adaptive'?)");
  EXPECT_EQ(parse_error("[suite]\nname = \"t\"\n[solver.default]\nipopt = { mu_init = nan }\n"),
            "t.toml:4:21: 'solver.default.ipopt.mu_init' must be finite, got nan");
  // Ipopt options are checked against Ipopt's registry: Ipopt itself would drop them with a warning
  // on the output tcbench silences.
  const std::string ipopt = "[suite]\nname = \"t\"\n[solver.default]\nipopt = { ";
  EXPECT_EQ(parse_error(ipopt + "bound_psh = 0.1 }\n"),
            "t.toml:4:23: solver profile 'default': unknown Ipopt option 'bound_psh' (did you mean "
            "'bound_push'?)");
  EXPECT_EQ(parse_error(ipopt + "frobnicate_the_kkt = 1 }\n"),
            "t.toml:4:32: solver profile 'default': unknown Ipopt option 'frobnicate_the_kkt' (see Ipopt's "
            "list of options)");
  EXPECT_EQ(parse_error(ipopt + "max_iter = 10.0 }\n"),
            "t.toml:4:22: solver profile 'default': Ipopt option 'max_iter' takes an integer, got '10.0'");
  EXPECT_EQ(parse_error(ipopt + "bound_push = -1.0 }\n"),
            "t.toml:4:24: solver profile 'default': Ipopt option 'bound_push' = -1.0 is outside its valid "
            "range");
  EXPECT_EQ(parse_error(ipopt + "bound_push = \"far\" }\n"),
            "t.toml:4:24: solver profile 'default': Ipopt option 'bound_push' takes a number, got 'far'");
  EXPECT_EQ(parse_error(ipopt + "fixed_variable_treatment = \"drop\" }\n"),
            "t.toml:4:38: solver profile 'default': Ipopt option 'fixed_variable_treatment' must be one of "
            "make_parameter, make_constraint, relax_bounds, got 'drop'");
  EXPECT_EQ(parse_error("[suite]\nname = \"t\"\n[solver.\"my profile\"]\ntol = 1e-6\n"),
            "t.toml:3:9: solver profile name 'my profile' must match [A-Za-z0-9_-]+");
}

// A suite around one [[system]] body (lines 3..) with terminal "none" and horizons [5].
std::string with_system(std::string_view body) {
  return "[suite]\nname = \"t\"\n[[system]]\n" + std::string(body) +
         "\n[[terminal]]\nname = \"none\"\n[horizons]\nlist = [5]\n";
}

TEST(SuiteErrors, InitialStates) {
  EXPECT_EQ(parse_error(with_system("name = \"orbital\"\ninitial_states = [[0.4, -0.4, 0]]")),
            "t.toml:5:19: 'system[0].initial_states[0]' has 3 entries, but system 'orbital' has 4 states");
  EXPECT_EQ(
      parse_error(with_system("name = \"orbital\"\ninitial_states = [[0.4, -0.7, 0, 0]]")),
      "t.toml:5:25: 'system[0].initial_states[0][1]' = -0.7 is outside the state box X of system 'orbital' "
      "(x2 must lie in [-0.5, 0.5])");
  // The box follows the parameters: x_max = 1 admits -0.7.
  EXPECT_EQ(parse_error(with_system(
                "name = \"orbital\"\nparams = { x_max = 1 }\ninitial_states = [[0.4, -0.7, 0, 0]]")),
            "(parsed without error)");
  EXPECT_EQ(parse_error(with_system("name = \"orbital\"\ninitial_states = [[0.4, nan, 0, 0]]")),
            "t.toml:5:25: 'system[0].initial_states[0][1]' must be finite, got nan");
  EXPECT_EQ(parse_error(with_system("name = \"orbital\"\ninitial_states = []")),
            "t.toml:5:18: 'system[0].initial_states' must not be empty");
  EXPECT_EQ(parse_error(with_system("name = \"orbital\"\ninitial_states = [[0.1, 0, 0, 0], [0.1, 0, 0, 0]]")),
            "t.toml:5:35: 'system[0].initial_states[1]' repeats system[0].initial_states[0]");
  // -0 and 0 are the same state.
  EXPECT_EQ(
      parse_error(with_system("name = \"orbital\"\ninitial_states = [[0.1, 0, 0, 0], [0.1, -0.0, 0, 0]]")),
      "t.toml:5:35: 'system[0].initial_states[1]' repeats system[0].initial_states[0]");
  EXPECT_EQ(parse_error(with_system("name = \"orbital\"\ninitial_states = \"grid\"")),
            "t.toml:5:18: 'system[0].initial_states' must be an array of states or a table with 'grid' or "
            "'samples', "
            "got string");
  EXPECT_EQ(parse_error(with_system("name = \"orbital\"\ninitial_states = {}")),
            "t.toml:5:18: missing key 'grid' or 'samples' in [system[0].initial_states]");
}

TEST(SuiteErrors, GridsAndSamples) {
  const std::string grid_upper_below_lower = with_system(R"(name = "orbital"
[system.initial_states.grid]
lower = [0.1, 0, 0, 0]
upper = [0.0, 0, 0, 0]
points = [2, 1, 1, 1])");
  EXPECT_EQ(parse_error(grid_upper_below_lower),
            "t.toml:7:10: 'system[0].initial_states.grid.upper[0]' = 0 must be >= lower[0] = 0.1");
  const std::string grid_repeats = with_system(R"(name = "orbital"
[system.initial_states.grid]
lower = [-0.1, 0, 0, 0]
upper = [0.1, 0, 0, 0]
points = [2, 2, 1, 1])");
  EXPECT_EQ(parse_error(grid_repeats),
            "t.toml:8:14: 'system[0].initial_states.grid.points[1]' = 2 would repeat one value: lower[1] == "
            "upper[1] "
            "(use 1)");
  const std::string grid_outside = with_system(R"(name = "orbital"
[system.initial_states.grid]
lower = [-0.1, 0, 0, 0]
upper = [0.6, 0, 0, 0]
points = [2, 1, 1, 1])");
  EXPECT_EQ(
      parse_error(grid_outside),
      "t.toml:7:10: 'system[0].initial_states.grid.upper[0]' = 0.6 is outside the state box X of system "
      "'orbital' (x1 must lie in [-0.5, 0.5])");
  const std::string grid_zero_points = with_system(R"(name = "orbital"
[system.initial_states.grid]
lower = [-0.1, 0, 0, 0]
upper = [0.1, 0, 0, 0]
points = [0, 1, 1, 1])");
  EXPECT_EQ(parse_error(grid_zero_points),
            "t.toml:8:11: 'system[0].initial_states.grid.points[0]' must be >= 1, got 0");
  const std::string grid_too_large = with_system(R"(name = "orbital"
[system.initial_states.grid]
lower = [-0.1, -0.1, -0.1, -0.1]
upper = [0.1, 0.1, 0.1, 0.1]
points = [100, 100, 100, 100])");
  EXPECT_EQ(parse_error(grid_too_large),
            "t.toml:8:10: 'system[0].initial_states.grid.points' makes more than 1000000 grid points (the "
            "per-system "
            "limit)");
  const std::string both = with_system(R"(name = "orbital"
[system.initial_states]
grid = { lower = [0, 0, 0, 0], upper = [0, 0, 0, 0], points = [1, 1, 1, 1] }
samples = { lower = [0, 0, 0, 0], upper = [0, 0, 0, 0], count = 1 })");
  EXPECT_EQ(parse_error(both),
            "t.toml:7:11: [system[0].initial_states] takes either 'grid' or 'samples', not both");
  const std::string samples_zero = with_system(R"(name = "orbital"
[system.initial_states.samples]
lower = [-0.1, 0, 0, 0]
upper = [0.1, 0, 0, 0]
count = 0)");
  EXPECT_EQ(parse_error(samples_zero),
            "t.toml:8:9: 'system[0].initial_states.samples.count' must be >= 1, got 0");
  const std::string samples_point = with_system(R"(name = "orbital"
[system.initial_states.samples]
lower = [0.1, 0, 0, 0]
upper = [0.1, 0, 0, 0]
count = 2)");
  EXPECT_EQ(parse_error(samples_point),
            "t.toml:5:1: 'system[0].initial_states' generates the same initial state twice (states 0 and 1)");
  const std::string samples_missing_upper = with_system(R"(name = "orbital"
[system.initial_states.samples]
lower = [0.1, 0, 0, 0]
count = 2)");
  EXPECT_EQ(parse_error(samples_missing_upper),
            "t.toml:5:1: missing required key 'upper' in [system[0].initial_states.samples]");
}

TEST(SuiteErrors, SystemsAndParameters) {
  EXPECT_EQ(parse_error(with_system("name = \"orbitl\"\ninitial_states = [[0.1, 0, 0, 0]]")),
            "t.toml:4:8: unknown system 'orbitl' (did you mean 'orbital'?)");
  EXPECT_THAT(parse_error(with_system("name = \"pendulum\"\ninitial_states = [[0.1, 0, 0, 0]]")),
              StartsWith("t.toml:4:8: unknown system 'pendulum' (valid: orbital, chen-allgower, "));
  EXPECT_EQ(parse_error(
                with_system("name = \"orbital\"\nparams = { dtt = 0.1 }\ninitial_states = [[0.1, 0, 0, 0]]")),
            "t.toml:5:12: system 'orbital' has no parameter 'dtt' (did you mean 'dt'?)");
  // Range checks of make_problem, positioned at the value.
  EXPECT_EQ(parse_error(
                with_system("name = \"orbital\"\nparams = { dt = -0.1 }\ninitial_states = [[0.1, 0, 0, 0]]")),
            "t.toml:5:17: system 'orbital': parameter 'dt' must be positive, got -0.1");
  EXPECT_EQ(
      parse_error(with_system("name = \"orbital\"\nparams = { r = 0 }\ninitial_states = [[0.1, 0, 0, 0]]")),
      "t.toml:5:16: system 'orbital': parameter 'r' must be positive, got 0");
  EXPECT_EQ(parse_error(with_system(
                "name = \"chen-allgower\"\nparams = { substeps = 2.5 }\ninitial_states = [[0.1, 0]]")),
            "t.toml:5:23: system 'chen-allgower': parameter 'substeps' must be a positive integer, got 2.5");
  EXPECT_EQ(parse_error(
                with_system("name = \"orbital\"\nparams = { dt = inf }\ninitial_states = [[0.1, 0, 0, 0]]")),
            "t.toml:5:17: 'system[0].params.dt' must be finite, got inf");
  EXPECT_EQ(parse_error(with_system(
                "name = \"orbital\"\nparams = { dt = \"fast\" }\ninitial_states = [[0.1, 0, 0, 0]]")),
            "t.toml:5:17: 'system[0].params.dt' must be a number, got string");
  EXPECT_EQ(
      parse_error(with_system("name = \"orbital\"\nlabel = \"a b\"\ninitial_states = [[0.1, 0, 0, 0]]")),
      "t.toml:5:9: 'system[0].label' must be a non-empty label of the characters [A-Za-z0-9_.-], got 'a b'");
}

TEST(SuiteErrors, TerminalsAndOptions) {
  const std::string head = R"([suite]
name = "t"
[[system]]
name = "orbital"
initial_states = [[0.1, 0, 0, 0]]
horizons = [5]
[[terminal]]
)";
  EXPECT_EQ(parse_error(head + "name = \"lqrr\"\n"),
            "t.toml:8:8: unknown terminal strategy 'lqrr' (did you mean 'lqr'?)");
  EXPECT_EQ(parse_error(head + "name = \"none\"\noptions = { tail = 3 }\n"),
            "t.toml:9:13: strategy 'none' has no option 'tail' (valid options: riccati_steps, ocp_samples, "
            "ocp_horizon, omega, seed)");
  EXPECT_EQ(parse_error(head + "name = \"none\"\noptions = 3\n"),
            "t.toml:9:11: 'terminal[0].options' must be a table, got integer");
  EXPECT_EQ(parse_error(head + "name = \"none\"\n[[terminal]]\nname = \"none\"\n"),
            "t.toml:10:8: duplicate terminal label 'none' (terminal[0] at t.toml:8:8 has it too); the label "
            "defaults to "
            "the name: give one a 'label'");
  EXPECT_EQ(
      parse_error(head + "name = \"lqr\"\nlabel = \"a\"\n[[terminal]]\nname = \"lqr\"\nlabel = \"b\"\n"),
      "t.toml:10:1: terminal[1] ('b') has the same strategy and options as terminal[0] ('a'): its scenarios "
      "would repeat");
}

TEST(SuiteErrors, StrategyOptionsAreValidatedByTheStrategy) {
  if (!strategy_registered("avi")) GTEST_SKIP() << "strategy 'avi' is not registered yet";
  const std::string head = R"([suite]
name = "t"
[[system]]
name = "orbital"
initial_states = [[0.1, 0, 0, 0]]
horizons = [5]
[[terminal]]
name = "avi"
)";
  EXPECT_EQ(parse_error(head + "options = { trian_samples = 80 }\n"),
            "t.toml:9:13: strategy 'avi' has no option 'trian_samples' (did you mean 'train_samples'?)");
  EXPECT_EQ(parse_error(head + "options = { train_samples = 8.5 }\n"),
            "t.toml:9:29: strategy 'avi': option 'train_samples' must be an integer, got '8.5'");
  EXPECT_EQ(
      parse_error(head + "options = { train_samples = 80, degrees = [2, 3], scale_features = false }\n"),
      "(parsed without error)");
  const SuiteSpec spec = parse_suite_string(
      head + "options = { train_samples = 80, degrees = [2, 3], scale_features = false, omega = 0.1 }\n",
      "t.toml");
  EXPECT_EQ(spec.terminals[0].options,
            (StrategyOptions{
                {"degrees", "2,3"}, {"omega", "0.1"}, {"scale_features", "0"}, {"train_samples", "80"}}));
  EXPECT_EQ(spec.terminals[0].resolved_options.at("tolerance"), "0.01");  // a catalog default
}

TEST(SuiteErrors, DuplicateLabelsAndRepeatedScenarios) {
  const std::string tail = "[[terminal]]\nname = \"none\"\n[horizons]\nlist = [5]\n";
  EXPECT_EQ(parse_error(R"([suite]
name = "t"
[[system]]
name = "orbital"
initial_states = [[0.1, 0, 0, 0]]
[[system]]
name = "orbital"
initial_states = [[0.2, 0, 0, 0]]
)" + tail),
            "t.toml:7:8: duplicate system label 'orbital' (system[0] at t.toml:4:8 has it too); the label "
            "defaults to "
            "the name: give one a 'label'");
  EXPECT_EQ(parse_error(R"([suite]
name = "t"
[[system]]
name = "orbital"
label = "a"
initial_states = [[0.1, 0, 0, 0]]
[[system]]
name = "chen-allgower"
label = "a"
initial_states = [[0.2, 0]]
)" + tail),
            "t.toml:9:9: duplicate system label 'a' (system[0] at t.toml:5:9 has it too)");
  EXPECT_EQ(parse_error(R"([suite]
name = "t"
[[system]]
name = "orbital"
label = "a"
initial_states = [[0.1, 0, 0, 0], [0.2, 0, 0, 0]]
[[system]]
name = "orbital"
label = "b"
params = { dt = 0.05 }
initial_states = [[0.3, 0, 0, 0], [0.2, 0, 0, 0]]
)" + tail),
            "t.toml:7:1: system[1] ('b') repeats scenarios of system[0] ('a'): same problem and parameters, "
            "and both "
            "have initial state [0.2,0,0,0] and horizon 5");
  // Different parameters, or no common horizon: no repetition.
  EXPECT_EQ(parse_error(R"([suite]
name = "t"
[[system]]
name = "orbital"
label = "a"
initial_states = [[0.1, 0, 0, 0]]
[[system]]
name = "orbital"
label = "b"
params = { dt = 0.1 }
initial_states = [[0.1, 0, 0, 0]]
[[system]]
name = "orbital"
label = "c"
initial_states = [[0.1, 0, 0, 0]]
horizons = [6]
)" + tail),
            "(parsed without error)");
}

TEST(SuiteErrors, Horizons) {
  const std::string head = R"([suite]
name = "t"
[[system]]
name = "orbital"
initial_states = [[0.1, 0, 0, 0]]
[[terminal]]
name = "none"
[horizons]
)";
  EXPECT_EQ(parse_error(head + "list = [5, 0]\n"), "t.toml:9:12: 'horizons.list[1]' must be >= 1, got 0");
  EXPECT_EQ(parse_error(head + "list = [5, -3]\n"), "t.toml:9:12: 'horizons.list[1]' must be >= 1, got -3");
  EXPECT_EQ(parse_error(head + "list = [5, 5]\n"),
            "t.toml:9:12: 'horizons.list[1]': horizon 5 is listed twice (also at index 0)");
  EXPECT_EQ(parse_error(head + "list = []\n"), "t.toml:9:8: 'horizons.list' must not be empty");
  EXPECT_EQ(parse_error(head + "list = [5.0]\n"),
            "t.toml:9:9: 'horizons.list[0]' must be an integer, got float");
  EXPECT_EQ(parse_error(head + "range = { from = 10, to = 5 }\n"),
            "t.toml:9:27: 'horizons.range.to' (5) must be >= from (10)");
  EXPECT_EQ(parse_error(head + "range = { from = 0, to = 5 }\n"),
            "t.toml:9:18: 'horizons.range.from' must be >= 1, got 0");
  EXPECT_EQ(parse_error(head + "range = { from = 1, to = 5, step = 0 }\n"),
            "t.toml:9:36: 'horizons.range.step' must be >= 1, got 0");
  EXPECT_EQ(parse_error(head + "list = [5]\nrange = { from = 1, to = 5 }\n"),
            "t.toml:10:9: [horizons] takes either 'list' or 'range', not both");
  EXPECT_EQ(parse_error(head + "lst = [5]\n"),
            "t.toml:9:1: unknown key 'lst' in [horizons] (did you mean 'list'?)");
  EXPECT_EQ(parse_error(head), "t.toml:8:1: missing key 'list' or 'range' in [horizons]");
}

TEST(SuiteErrors, Studies) {
  const std::string head(kStudiesHead);
  EXPECT_EQ(parse_error(head + "solver_profiles = [\"fats\"]\n"),
            "t.toml:14:20: unknown solver profile 'fats' (did you mean 'fast'?)");
  EXPECT_EQ(parse_error(head + "solver_profiles = [\"default\", \"default\"]\n"),
            "t.toml:14:31: 'studies.solver_profiles[1]': solver profile 'default' is listed twice");
  EXPECT_EQ(
      parse_error(head + "solver_profiles = [\"fast\", \"fast2\"]\n"),
      "t.toml:14:28: solver profile 'fast2' has the same settings as 'fast': its scenarios would repeat");
  EXPECT_EQ(parse_error(head + "solver_profiles = []\n"),
            "t.toml:14:19: 'studies.solver_profiles' must not be empty");
  EXPECT_EQ(parse_error(head + "min_horizon = { n_min = 10, n_max = 5 }\n"),
            "t.toml:14:37: 'studies.min_horizon.n_max' (5) must be >= n_min (10)");
  EXPECT_EQ(parse_error(head + "min_horizon = \"yes\"\n"),
            "t.toml:14:15: 'studies.min_horizon' must be a boolean or a table, got string");

  const std::string curve =
      head + "[[studies.curve]]\nkind = \"seed_horizon_vs_c\"\ngamma = 24.4\nepsilon = 0.68\nvbar = 50.5\n";
  // Lines: 14 [[studies.curve]], 15 kind, 16 gamma, 17 epsilon, 18 vbar, 19 what follows.
  EXPECT_EQ(parse_error(curve + "c = { from = 0.05, to = 1.0, step = 0.01 }\n"),
            "t.toml:19:25: 'studies.curve[0].c.to' must lie in [0, 1), got 1");
  EXPECT_EQ(parse_error(curve + "c = [0.5, -0.1]\n"),
            "t.toml:19:11: 'studies.curve[0].c[1]' must lie in [0, 1), got -0.1");
  EXPECT_EQ(parse_error(curve + "c = { from = 0.05, to = 0.5, step = 0 }\n"),
            "t.toml:19:37: 'studies.curve[0].c.step' must be positive, got 0");
  EXPECT_EQ(parse_error(curve + "c = [0.5]\nreading = \"C\"\n"),
            "t.toml:20:11: 'studies.curve[0].reading' must be one of A, B, both, got 'C'");
  EXPECT_EQ(
      parse_error(curve + "c = [0.5]\nreading = \"bth\"\n"),
      "t.toml:20:11: 'studies.curve[0].reading' must be one of A, B, both, got 'bth' (did you mean 'both'?)");
  EXPECT_EQ(parse_error(head + "[[studies.curve]]\nkind = \"seed_horizon\"\n"),
            "t.toml:15:8: 'studies.curve[0].kind' must be one of seed_horizon_vs_c, ka_horizon_vs_tail, got "
            "'seed_horizon'");
  EXPECT_EQ(
      parse_error(
          head +
          "[[studies.curve]]\nkind = \"seed_horizon_vs_c\"\nc = [0.5]\ngamma = 1\nepsilon = 1\nvbar = 1\n"),
      "t.toml:17:9: 'studies.curve[0].gamma' must be > 1, got 1");
  EXPECT_EQ(parse_error(head + "[studies.curve]\nkind = \"seed_horizon_vs_c\"\n"),
            "t.toml:14:1: 'studies.curve' must be an array of tables: write [[studies.curve]], not "
            "[studies.curve]");
}

TEST(SuiteParse, TerminalHorizonsCurvesFromCertificatesAndReport) {
  const std::string text = std::string(kStudiesHead) +
                           R"([[studies.curve]]
kind = "ka_horizon_vs_tail"
label = "ka"
tail = { from = 0, to = 14, step = 7 }
C = 3.66
rho = 0.91
epsilon = 0.5
vbar = 50.5
[[studies.curve]]
kind = "seed_horizon_vs_c"
label = "own"
c = [0.1]
certificate = { system = "orbital", terminal = "none" }
[report]
notes = "../tests/CMakeLists.txt"
trajectory_files = "figures"
[[report.trajectories]]
label = "f"
system = "orbital"
horizon = 5
[[report.horizon_match]]
system = "orbital"
terminal = "none"
horizon = 5
)";
  const std::string path = std::string(TCBENCH_SOURCE_DIR) + "/suites/t.toml";
  const SuiteSpec spec = parse_suite_string(text, path);
  ASSERT_EQ(spec.studies.curves.size(), 2U);
  // Theory §4.4: C = 3.66, rho = 0.91, eps = 0.5, vbar = 50.5 gives 262 at M = 0 and 210 for M >= 14.
  const CurveTable ka = evaluate_curve(spec.studies.curves[0]);
  EXPECT_THAT(ka.header, ElementsAre("tail", "horizon"));
  ASSERT_EQ(ka.rows.size(), 3U);
  EXPECT_THAT(ka.rows[0], ElementsAre(0.0, 262.0));
  EXPECT_THAT(ka.rows[2], ElementsAre(14.0, 210.0));
  // From a certificate: the constants come from the map; the theory §5.4 reading-B row gives 127; reading
  // A with the same inputs: N_0 = ceil((50.5 - 24.4 * 0.68) / 0.68) = 50, gamma_vbar = 50.5 / 0.68 =
  // 74.26, ln(74.26) / ln(24.4 / 23.4) = 102.9, so 50 + 103 = 153.
  const CurveSpec& own = spec.studies.curves[1];
  ASSERT_TRUE(own.certificate.has_value());
  EXPECT_EQ(own.certificate->terminal, "none");
  const CurveTable t = evaluate_curve(own, {{"gamma", 24.4}, {"epsilon", 0.68}, {"vbar", 50.5}});
  EXPECT_THAT(t.header, ElementsAre("c", "horizon_a", "horizon_b"));
  EXPECT_THAT(t.rows.at(0), ElementsAre(0.1, 153.0, 127.0));
  EXPECT_THROW((void)evaluate_curve(own, {{"gamma", 24.4}}), Error);
  // The notes file is read relative to the suite file.
  EXPECT_EQ(spec.report.notes_path, "../tests/CMakeLists.txt");
  EXPECT_NE(spec.report.notes_text.find("gtest"), std::string::npos);
  ASSERT_EQ(spec.report.trajectories.size(), 1U);
  EXPECT_THAT(spec.report.trajectories[0].terminals, ElementsAre("none"));
  ASSERT_EQ(spec.report.horizon_matches.size(), 1U);
  EXPECT_TRUE(spec.report.horizon_matches[0].terminals.empty());  // every other terminal: none here
  // Only the figures' closed loops keep a trajectory file.
  EXPECT_FALSE(spec.report.all_trajectory_files);
  EXPECT_TRUE(spec.report.shows("orbital", "none", 5, 0));
  EXPECT_FALSE(spec.report.shows("orbital", "none", 6, 0));
  EXPECT_FALSE(spec.report.shows("orbital", "lqr", 5, 0));

  // A terminal's own horizons replace the system's for that terminal only.
  const SuiteSpec grid = parse_suite_string(R"([suite]
name = "t"
[[system]]
name = "orbital"
initial_states = [[0.1, 0, 0, 0], [0.2, 0, 0, 0]]
horizons = [5, 6, 7]
[[terminal]]
name = "none"
[[terminal]]
name = "lqr"
horizons = [40]
)",
                                            "t.toml");
  EXPECT_EQ(count_scenarios(grid), 2U * 3U + 2U * 1U);
  const std::vector<Scenario> scenarios = expand(grid);
  ASSERT_EQ(scenarios.size(), 8U);
  EXPECT_EQ(scenarios[6].terminal_label, "lqr");
  EXPECT_EQ(scenarios[6].horizon, 40);
  EXPECT_EQ(scenarios[7].horizon, 40);
}

TEST(SuiteErrors, CurvesFromCertificatesAndReport) {
  const std::string head(kStudiesHead);
  EXPECT_EQ(parse_error(head + "[[studies.curve]]\nkind = \"seed_horizon_vs_c\"\nc = [0.1]\n"
                               "certificate = { system = \"orbital\", terminal = \"nne\" }\n"),
            "t.toml:17:48: unknown terminal label 'nne' (did you mean 'none'?)");
  EXPECT_EQ(
      parse_error(head + "[[studies.curve]]\nkind = \"seed_horizon_vs_c\"\nc = [0.1]\n"
                         "certificate = { system = \"orbital\", terminal = \"none\" }\ngamma = 2\n"),
      "t.toml:18:9: 'studies.curve[0].gamma' comes from the certificate; give either 'certificate' or the "
      "constants, not both");
  EXPECT_EQ(parse_error(head + "[[studies.curve]]\nkind = \"ka_horizon_vs_tail\"\ntail = [14]\nC = 3.66\n"
                               "rho = 1.0\nepsilon = 0.5\nvbar = 50\n"),
            "t.toml:18:7: 'studies.curve[0].rho' must lie in (0, 1), got 1");
  EXPECT_EQ(parse_error(head + "[[studies.curve]]\nkind = \"ka_horizon_vs_tail\"\ntail = [-1]\n"),
            "t.toml:16:9: 'studies.curve[0].tail[0]' must be >= 0, got -1");
  EXPECT_EQ(parse_error(head + "[report]\nnotes = \"no-such-file.md\"\n"),
            "t.toml:15:9: 'report.notes': cannot read 'no-such-file.md'");
  EXPECT_EQ(parse_error(head + "[[report.trajectories]]\nlabel = \"f\"\nsystem = \"orbital\"\nhorizon = 6\n"),
            "t.toml:17:11: terminal 'none' does not run system 'orbital' at horizon 6");
  EXPECT_EQ(parse_error(head + "[[report.trajectories]]\nlabel = \"f\"\nsystem = \"orbital\"\nhorizon = 5\n"
                               "terminals = [\"lqr\"]\n"),
            "t.toml:18:14: unknown terminal label 'lqr' (valid: none)");
  EXPECT_EQ(parse_error(head +
                        "[[report.horizon_match]]\nsystem = \"orbital\"\nterminal = \"none\"\nhorizon = 7\n"),
            "t.toml:17:11: terminal 'none' does not run system 'orbital' at horizon 7");
  EXPECT_EQ(parse_error(head + "[[report.horizon_match]]\nsystem = \"orbitl\"\n"),
            "t.toml:15:10: unknown system label 'orbitl' (did you mean 'orbital'?)");
}

// ---------------------------------------------------------------------------------------------
// Scenario ids

constexpr std::string_view kGrid = R"([suite]
name = "grid"
steps = 50

[solver.loose]
tol = 1e-6

[[system]]
name = "orbital"
params = { dt = 0.05, q = 40 }
initial_states = [[0.4, -0.4, 0, 0], [0.3, 0.2, 0, 0], [-0.1, 0.1, 0.05, 0]]

[[system]]
name = "chen-allgower"
initial_states = [[0.5, -0.5], [-1, 1]]
horizons = [3, 4]

[[terminal]]
name = "none"

[[terminal]]
name = "lqr"

[horizons]
list = [5, 10, 20]

[studies]
solver_profiles = ["default", "loose"]
)";

// The same content: tables, keys, entries and list elements reordered, labels changed, defaults
// spelled out, numbers written differently.
constexpr std::string_view kGridReordered = R"([horizons]
list = [20, 5, 10]

[studies]
solver_profiles = ["loose", "default"]

[[terminal]]
label = "dare"
name = "lqr"

[[terminal]]
name = "none"

[[system]]
horizons = [4, 3]
initial_states = [[-1.0, 1.0], [5e-1, -0.5]]
name = "chen-allgower"
label = "ca"

[[system]]
name = "orbital"
params = { q = 40.0, x_max = 0.5, dt = 5e-2 }
initial_states = [[0.3, 0.2, 0, 0], [-0.1, 0.1, 0.05, -0.0], [0.4, -0.4, 0, 0]]

[solver.loose]
tol = 0.000001

[suite]
steps = 50
name = "other-name"
convergence_tol = 1e-3
)";

TEST(ScenarioIds, ExpansionOrderAndContent) {
  const SuiteSpec spec = parse_suite_string(kGrid, "grid.toml");
  const std::vector<Scenario> scenarios = expand(spec);
  // (3 states x 3 horizons + 2 x 2) x 2 terminals x 2 profiles.
  ASSERT_EQ(scenarios.size(), (9U + 4U) * 2U * 2U);
  EXPECT_EQ(count_scenarios(spec), scenarios.size());
  // Order: system, terminal, solver profile, horizon, initial state.
  const Scenario& s0 = scenarios[0];
  EXPECT_EQ(s0.system_label, "orbital");
  EXPECT_EQ(s0.terminal_label, "none");
  EXPECT_EQ(s0.solver_profile, "default");
  EXPECT_EQ(s0.horizon, 5);
  EXPECT_EQ(s0.x0_index, 0U);
  EXPECT_EQ(scenarios[1].x0_index, 1U);
  EXPECT_EQ(scenarios[3].horizon, 10);
  EXPECT_EQ(scenarios[9].solver_profile, "loose");
  EXPECT_DOUBLE_EQ(scenarios[9].solver.tol, 1e-6);
  EXPECT_EQ(scenarios[18].terminal_label, "lqr");
  EXPECT_EQ(scenarios[36].system_label, "chen-allgower");
  EXPECT_EQ(scenarios[36].horizon, 3);
  EXPECT_EQ(scenarios.back().x0, (Vector(2) << -1, 1).finished());

  EXPECT_EQ(s0.system_name, "orbital");
  EXPECT_DOUBLE_EQ(s0.system_params.at("q"), 40.0);
  EXPECT_DOUBLE_EQ(s0.system_params.at("r"), 1.0);  // resolved default
  EXPECT_EQ(s0.terminal_name, "none");
  EXPECT_EQ(s0.closed_loop.steps, 50);
  EXPECT_EQ(s0.reference.horizon, 300);
  EXPECT_EQ(s0.x0, (Vector(4) << 0.4, -0.4, 0, 0).finished());

  for (const auto& s : scenarios) {
    EXPECT_EQ(s.id.size(), 16U);
    EXPECT_EQ(s.id.find_first_not_of("0123456789abcdef"), std::string::npos) << s.id;
    EXPECT_EQ(s.id, scenario_id(s));
    EXPECT_EQ(s.training_id, training_id(s));
  }
  EXPECT_EQ(ids_of(scenarios).size(), scenarios.size()) << "ids must be distinct across the grid";

  // One training per (system, terminal).
  std::set<std::string> trainings;
  for (const auto& s : scenarios) trainings.insert(s.training_id);
  EXPECT_EQ(trainings.size(), 4U);
}

TEST(ScenarioIds, ReorderedEquivalentFileGivesTheSameIds) {
  const auto a = expand(parse_suite_string(kGrid, "a.toml"));
  const auto b = expand(parse_suite_string(kGridReordered, "b.toml"));
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(ids_of(a), ids_of(b));
  // Labels differ but content does not.
  const auto it = std::find_if(b.begin(), b.end(), [&](const Scenario& s) { return s.id == a[20].id; });
  ASSERT_NE(it, b.end());
  EXPECT_EQ(it->terminal_name, a[20].terminal_name);
  EXPECT_EQ(it->horizon, a[20].horizon);
  EXPECT_EQ(it->x0, a[20].x0);
}

TEST(ScenarioIds, TheScenarioTimeLimitIsAResourceLimitNotPartOfTheIds) {
  const std::string base(kGrid);
  const auto at = base.find("[suite]\n") + std::string("[suite]\n").size();
  const std::string limited = base.substr(0, at) + "scenario_time_limit = 2.5\n" + base.substr(at);
  const SuiteSpec spec = parse_suite_string(limited, "a.toml");
  EXPECT_DOUBLE_EQ(spec.closed_loop.time_limit_s, 2.5);
  EXPECT_EQ(parse_suite_string(kGrid, "a.toml").closed_loop.time_limit_s,
            std::numeric_limits<double>::infinity());
  EXPECT_EQ(ids_of(expand(spec)), ids_of(expand(parse_suite_string(kGrid, "a.toml"))));
  EXPECT_EQ(parse_error("[suite]\nname = \"t\"\nscenario_time_limit = 0\n"),
            "t.toml:3:23: 'suite.scenario_time_limit' must be positive, got 0");
  EXPECT_EQ(parse_error("[suite]\nname = \"t\"\nscenario_time_limit = inf\n"),
            "t.toml:3:23: 'suite.scenario_time_limit' must be finite, got inf");
}

TEST(ScenarioIds, ContentChangesChangeTheIds) {
  const auto base = ids_of(expand(parse_suite_string(kGrid, "a.toml")));
  const auto variant = [&](std::string_view from, std::string_view to) {
    std::string text(kGrid);
    const auto pos = text.find(from);
    EXPECT_NE(pos, std::string::npos) << from;
    text.replace(pos, from.size(), to);
    return ids_of(expand(parse_suite_string(text, "b.toml")));
  };
  const auto count_common = [&](const std::set<std::string>& other) {
    std::vector<std::string> common;
    std::set_intersection(base.begin(), base.end(), other.begin(), other.end(), std::back_inserter(common));
    return common.size();
  };
  // Changing one horizon changes exactly the ids of that horizon's scenarios (3 states x 2 x 2).
  const auto horizon = variant("list = [5, 10, 20]", "list = [5, 11, 20]");
  EXPECT_EQ(horizon.size(), base.size());
  EXPECT_EQ(count_common(horizon), base.size() - 12U);
  // A parameter, a component of x0, the steps, a solver setting: each changes the ids it touches.
  EXPECT_EQ(count_common(variant("q = 40", "q = 41")), 4U * 2U * 2U);  // only chen-allgower's stay
  EXPECT_EQ(count_common(variant("[0.3, 0.2, 0, 0]", "[0.3, 0.2, 0, 1e-9]")), base.size() - 3U * 2U * 2U);
  // x0 enters with round-trip precision: one ulp is a different state.
  EXPECT_EQ(count_common(variant("[0.3, 0.2, 0, 0]", "[0.30000000000000004, 0.2, 0, 0]")), base.size() - 12U);
  EXPECT_EQ(count_common(variant("steps = 50", "steps = 51")), 0U);
  EXPECT_EQ(count_common(variant("tol = 1e-6", "tol = 5e-7")), base.size() / 2U);
  // Labels and the suite name are not content.
  EXPECT_EQ(variant("name = \"grid\"", "name = \"renamed\""), base);
}

// The back end is a profile setting; only a non-default one enters the ids, so that suites written before
// back ends keep theirs.
TEST(ScenarioIds, OnlyANonDefaultBackEndEntersTheIds) {
  const auto with_loose = [&](std::string_view extra) {
    std::string text(kGrid);
    text.replace(text.find("[solver.loose]\n"), 15, "[solver.loose]\n" + std::string(extra));
    return parse_suite_string(text, "b.toml");
  };
  const auto base = ids_of(expand(parse_suite_string(kGrid, "a.toml")));
  EXPECT_EQ(ids_of(expand(with_loose("backend = \"ipopt\"\n"))), base);
  const SuiteSpec riccati = with_loose("backend = \"riccati\"\n");
  EXPECT_EQ(riccati.find_solver_profile("loose")->settings.backend, OcpBackend::kRiccati);
  EXPECT_EQ(riccati.find_solver_profile("default")->settings.backend, OcpBackend::kIpopt);
  const auto scenarios = expand(riccati);
  std::vector<std::string> common;
  const auto ids = ids_of(scenarios);
  std::set_intersection(base.begin(), base.end(), ids.begin(), ids.end(), std::back_inserter(common));
  EXPECT_EQ(common.size(), base.size() / 2U);  // the default profile's
  for (const auto& sc : scenarios) {
    EXPECT_EQ(scenario_canonical_text(sc).find("solver.backend=riccati\n") != std::string::npos,
              sc.solver_profile == "loose");
  }
}

TEST(SuiteErrors, BackEnds) {
  const std::string head = "[suite]\nname = \"t\"\n[solver.fast]\n";
  const std::string riccati = head + "backend = \"riccati\"\n";
  const std::string ipopt_only =
      " configures the Ipopt back end only; this profile has backend = \"riccati\" (remove the key, or use "
      "backend = \"ipopt\")";
  const std::vector<std::pair<std::string, std::string>> cases{
      {head + "backend = \"ricati\"\n",
       "t.toml:4:11: 'solver.fast.backend' must be one of ipopt, riccati, got 'ricati' (did you mean "
       "'riccati'?)"},
      {riccati + "mumps_scaling = false\n",
       "t.toml:5:17: solver profile 'fast': 'mumps_scaling'" + ipopt_only},
      {riccati + "ipopt = { max_soc = 2 }\n", "t.toml:5:9: solver profile 'fast': 'ipopt'" + ipopt_only},
      {riccati + "mu_strategy = \"adaptive\"\n",
       "t.toml:5:15: solver profile 'fast': mu_strategy must be 'monotone' with backend 'riccati' (its "
       "barrier "
       "update is monotone), got 'adaptive'"},
  };
  for (const auto& [text, message] : cases) EXPECT_EQ(parse_error(text), message) << text;
}

// The committed paper results were written before a system or strategy could declare a version: the
// paper suite still expands to their ids, because only a declared version enters the canonical text
// and no built-in declares one.
TEST(ScenarioIds, ThePaperSuiteKeepsTheIdsOfItsCommittedResults) {
  const std::string root = TCBENCH_SOURCE_DIR;
  const std::vector<Scenario> all = expand(parse_suite_file(root + "/suites/paper.toml"));
  const CsvTable committed = read_csv_file(root + "/reports/paper/results.csv");
  std::set<std::string> grid;
  for (const auto& row : committed.rows) {
    if (row[committed.require_column("origin")] == "grid")
      grid.insert(row[committed.require_column("scenario_id")]);
  }
  EXPECT_EQ(ids_of(all), grid);
}

TEST(ScenarioIds, CanonicalTextAndHash) {
  // FNV-1a 64 reference values.
  EXPECT_EQ(fnv1a64(""), 0xcbf29ce484222325ULL);
  EXPECT_EQ(fnv1a64("a"), 0xaf63dc4c8601ec8cULL);
  EXPECT_EQ(fnv1a64("foobar"), 0x85944171f73967e8ULL);

  const auto scenarios = expand(parse_suite_string(kGrid, "a.toml"));
  const std::string text = scenario_canonical_text(scenarios[1]);
  EXPECT_THAT(text, StartsWith("tcbench-scenario/1\nsystem.name=orbital\nsystem.param.dt=0.05\n"));
  // Every declared option of the strategy enters, defaults filled in, sorted by name.
  EXPECT_THAT(
      text,
      HasSubstr("\nterminal.name=none\nterminal.option.ocp_horizon=60\nterminal.option.ocp_samples=0\n"
                "terminal.option.omega=auto\nterminal.option.riccati_steps=1000\nterminal.option.seed=1\n"
                "horizon=5\nx0=0.3,0.2,0,0\nclosed_loop.steps=50\n"));
  EXPECT_THAT(text, HasSubstr("\nsolver.tol=1e-08\n"));
  EXPECT_EQ(scenarios[1].id, fmt::format("{:016x}", fnv1a64(text)));

  // Seeds derive from ids: deterministic and distinct.
  EXPECT_EQ(scenario_seed(scenarios[0].id), scenario_seed(std::string(scenarios[0].id)));
  std::set<std::uint64_t> seeds;
  for (const auto& s : scenarios) seeds.insert(scenario_seed(s.id));
  EXPECT_EQ(seeds.size(), scenarios.size());
}

TEST(ScenarioIds, ParsingAndExpandingConcurrentlyGivesTheSerialResult) {
  const auto serial = expand(parse_suite_string(kGrid, "a.toml"));
  std::vector<std::vector<std::string>> ids(4);
  std::vector<std::thread> threads;
  for (std::size_t t = 0; t < ids.size(); ++t) {
    threads.emplace_back([&ids, t] {
      for (const auto& s : expand(parse_suite_string(t % 2 == 0 ? kGrid : kGridReordered, "b.toml"))) {
        ids[t].push_back(s.id);
      }
    });
  }
  for (auto& th : threads) th.join();
  std::vector<std::string> expected;
  for (const auto& s : serial) expected.push_back(s.id);
  EXPECT_EQ(ids[0], expected);  // same order too
  EXPECT_EQ(ids[2], expected);
  for (auto& v : ids) std::sort(v.begin(), v.end());
  std::sort(expected.begin(), expected.end());
  for (const auto& v : ids) EXPECT_EQ(v, expected);
}

TEST(ScenarioIds, MaxScenariosIsEnforcedUnlessForced) {
  std::string text(kGrid);
  text.replace(text.find("steps = 50"), 10, "steps = 50\nmax_scenarios = 51");
  const SuiteSpec spec = parse_suite_string(text, "g.toml");
  EXPECT_EQ(count_scenarios(spec), 52U);
  try {
    (void)expand(spec);
    FAIL() << "expansion beyond max_scenarios succeeded";
  } catch (const SuiteError& e) {
    EXPECT_EQ(std::string(e.what()),
              "g.toml:4:17: suite 'grid' expands to 52 scenarios, more than max_scenarios = 51 (raise "
              "max_scenarios "
              "or force the expansion)");
  }
  EXPECT_EQ(expand(spec, /*force=*/true).size(), 52U);

  // Without the key the error points at [suite]; exactly at the limit is fine.
  SuiteSpec defaulted = parse_suite_string(kGrid, "g.toml");
  defaulted.max_scenarios = 52;
  EXPECT_EQ(expand(defaulted).size(), 52U);
  defaulted.max_scenarios = 10;
  try {
    (void)expand(defaulted);
    FAIL() << "expansion beyond max_scenarios succeeded";
  } catch (const SuiteError& e) {
    EXPECT_EQ(e.location().line, 1);
    EXPECT_EQ(e.location().column, 1);
  }
}

// ---------------------------------------------------------------------------------------------
// Sampled initial states

std::string samples_suite(std::string_view extra_suite_keys, std::string_view samples) {
  return "[suite]\nname = \"s\"\n" + std::string(extra_suite_keys) + "\n[[system]]\nname = \"orbital\"\n" +
         "initial_states = { samples = { " + std::string(samples) + " } }\n" +
         "[[terminal]]\nname = \"none\"\n[horizons]\nlist = [5]\n";
}

TEST(InitialStates, SamplesAreDeterministicAndInsideTheirBounds) {
  const std::string text =
      samples_suite("seed = 3", "lower = [-0.4, -0.3, 0, -0.1], upper = [0.4, 0.3, 0, 0.2], count = 200");
  const SuiteSpec a = parse_suite_string(text, "a.toml");
  const SuiteSpec b = parse_suite_string(text, "b.toml");
  const auto& sa = a.systems[0].initial_states.states;
  const auto& sb = b.systems[0].initial_states.states;
  ASSERT_EQ(sa.size(), 200U);
  ASSERT_EQ(sb.size(), 200U);
  const Problem problem = make_problem("orbital");
  const Box& X = problem.system->state_box();
  const Vector lo = (Vector(4) << -0.4, -0.3, 0, -0.1).finished();
  const Vector hi = (Vector(4) << 0.4, 0.3, 0, 0.2).finished();
  Vector min = sa[0], max = sa[0];
  for (std::size_t i = 0; i < sa.size(); ++i) {
    EXPECT_EQ(sa[i], sb[i]) << "sample " << i;
    EXPECT_TRUE(X.contains(sa[i])) << "sample " << i;
    EXPECT_TRUE((sa[i].array() >= lo.array()).all() && (sa[i].array() <= hi.array()).all()) << "sample " << i;
    min = min.cwiseMin(sa[i]);
    max = max.cwiseMax(sa[i]);
  }
  // They fill the box (200 uniform samples come within 10% of each end) and honour lower == upper.
  for (int k : {0, 1, 3}) {
    EXPECT_LT(min[k], lo[k] + 0.1 * (hi[k] - lo[k])) << k;
    EXPECT_GT(max[k], hi[k] - 0.1 * (hi[k] - lo[k])) << k;
  }
  EXPECT_EQ(min[2], 0.0);
  EXPECT_EQ(max[2], 0.0);

  // Golden values: std::mt19937_64 is fully specified by the standard and the mapping to [lo, hi] is
  // our own, so these are the same on every platform. They were reproduced independently with a
  // Python mt19937_64 seeded with fnv1a64("tcbench.initial_states.samples:3").
  EXPECT_EQ(sa[0][0], -0.3519897831022277);
  EXPECT_EQ(sa[0][1], -0.21870087821790782);
  EXPECT_EQ(sa[0][3], -0.09868122501141306);
  // A golden id: it changes only with the canonical text's version line or the content it hashes
  // (last changed when the default omega of "none" became "auto", docs/theory.md §8.2).
  EXPECT_EQ(expand(a)[0].id, "24abb9db465e2511");
  EXPECT_EQ(ids_of(expand(a)), ids_of(expand(b)));
}

TEST(InitialStates, SeedsSelectDifferentSamples) {
  const std::string bounds = "lower = [-0.4, -0.4, 0, 0], upper = [0.4, 0.4, 0, 0], count = 5";
  const auto states = [&](std::string_view suite_keys, std::string_view extra) {
    return parse_suite_string(samples_suite(suite_keys, std::string(bounds) + std::string(extra)), "t.toml")
        .systems[0]
        .initial_states.states;
  };
  const auto default_seed = states("", "");
  EXPECT_EQ(default_seed, states("seed = 1", ""));              // the default suite seed is 1
  EXPECT_EQ(states("seed = 9", ""), states("", ", seed = 9"));  // an own seed overrides the suite's
  EXPECT_NE(default_seed, states("seed = 2", ""));
  // The samples' generator is decorrelated from a raw std::mt19937_64(seed) stream.
  std::mt19937_64 raw(1);
  const double u = static_cast<double>(raw() >> 11) * 0x1.0p-53;
  EXPECT_NE(default_seed[0][0], -0.4 + u * 0.8);
}

TEST(InitialStates, GridMidpointsAndEndpoints) {
  const SuiteSpec spec = parse_suite_string(R"([suite]
name = "g"
[[system]]
name = "chen-allgower"
initial_states = { grid = { lower = [-1, 0.25], upper = [1, 0.75], points = [5, 1] } }
[[terminal]]
name = "none"
[horizons]
list = [5]
)",
                                            "g.toml");
  const auto& states = spec.systems[0].initial_states.states;
  ASSERT_EQ(states.size(), 5U);
  EXPECT_EQ(states[0], (Vector(2) << -1.0, 0.5).finished());
  EXPECT_EQ(states[1], (Vector(2) << -0.5, 0.5).finished());
  EXPECT_EQ(states[2], (Vector(2) << 0.0, 0.5).finished());
  EXPECT_EQ(states[4], (Vector(2) << 1.0, 0.5).finished());
}

}  // namespace
}  // namespace tcbench
