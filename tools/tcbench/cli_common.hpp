#pragma once
// Shared pieces of the tcbench command-line verbs: usage errors, argument parsing helpers.

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <stdexcept>
#include <string>
#include <vector>

#include "tcbench/linalg.hpp"
#include "tcbench/ocp/ocp_backend.hpp"
#include "tcbench/problem.hpp"
#include "tcbench/suite/suite.hpp"
#include "tcbench/systems/catalog.hpp"
#include "tcbench/terminal/strategy.hpp"

namespace tcbench::cli {

/// The running program's name, which every message of the command line starts with: the file name
/// of argv[0] ("tcbench" for the stock binary, "my-tcbench" for a user's TCBENCH_MAIN program).
/// "tcbench" until tcbench::main sets it.
const std::string& program_name();
/// Sets program_name() from argv[0] (null or empty: "tcbench"; "/proc/self/exe", how a sweep starts
/// its workers, the file it links to).
void set_program_name(const char* argv0);

/// A mistake in the command line: printed as "PROGRAM: message", exit status 2.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Exit statuses (README "Command line", docs/robustness.md "Exit status").
inline constexpr int kExitOk = 0;       ///< every scenario ran to a result (a numerical failure is one)
inline constexpr int kExitFailure = 1;  ///< I/O failure, or a sweep stopped by crashes in a row
inline constexpr int kExitUsage = 2;    ///< usage or input error: nothing was run
/// `run` and `merge`: done, but results.csv holds rows without a result (status `error` or `crashed`).
inline constexpr int kExitScenariosFailed = 3;
inline constexpr int kExitInterrupted = 130;  ///< `run` stopped by SIGINT or SIGTERM (once)

/// The last line on stderr of a `run` or `merge` whose results hold `errors` + `crashed` rows without a
/// result among `rows`: "PROGRAM: 2 of 60 scenarios did not run to a result: 1 error, 1 crashed (see
/// DIR/results.csv, status and message); HINT".
std::string no_result_line(std::size_t errors, std::size_t crashed, std::size_t rows, const std::string& dir,
                           const std::string& hint);

/// Parses "a,b,c" into a vector; throws UsageError naming `flag` on a malformed or non-finite entry.
Vector parse_vector(const std::string& text, const std::string& flag);

/// "FLAG must be one of a, b, c, got 'GOT' (did you mean 'b'?)", the last part when a name is close.
UsageError not_one_of(const std::string& flag, const std::vector<std::string>& names, const std::string& got);

/// The back end named by `--backend` (ipopt, riccati); throws UsageError naming the flag, the valid names
/// and the closest one.
OcpBackend parse_backend_flag(const std::string& name);

/// `--backend FLAG` of run and slurm: every solver profile of `spec` on that back end; throws
/// UsageError naming a profile whose settings the back end cannot take.
void override_backend(SuiteSpec& spec, const std::string& flag);

/// Parses repeated "key=value" into strategy options.
StrategyOptions parse_key_values(const std::vector<std::string>& items, const std::string& flag);

/// The system and terminal strategy a verb works on, as given by its flags.
struct ProblemArgs {
  std::string system;
  std::string terminal;
  std::vector<std::string> strategy_options;   ///< --set key=value
  std::vector<std::string> system_parameters;  ///< --param key=value

  /// The problem with its --param overrides; throws on a bad name or value.
  [[nodiscard]] Problem problem() const;
  /// The --param overrides.
  [[nodiscard]] ParameterOverrides overrides() const;
  [[nodiscard]] StrategyOptions options() const { return parse_key_values(strategy_options, "--set"); }
};

/// Adds --system, --terminal (both required), --set and --param to `cmd`.
void add_problem_options(CLI::App& cmd, ProblemArgs& args);

/// Registration of each verb: adds its subcommand and returns the function that runs it.
using Runner = std::function<int()>;
Runner add_list_command(CLI::App& app);
Runner add_simulate_command(CLI::App& app);
Runner add_horizon_command(CLI::App& app);
Runner add_train_command(CLI::App& app);
Runner add_run_command(CLI::App& app);
Runner add_merge_command(CLI::App& app);
Runner add_compare_command(CLI::App& app);
Runner add_slurm_command(CLI::App& app);

}  // namespace tcbench::cli
