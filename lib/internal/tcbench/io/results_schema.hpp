#pragma once
/// \file io/results_schema.hpp
/// The tables a sweep writes, declared once: results.csv (one row per scenario), horizons.csv (one
/// row per system and terminal) and certificates.csv (one row per trained terminal). docs/metrics.md
/// documents every column. Each table is a typed record plus its column list; the writer
/// (sweep), the report, the horizons analysis, `tcbench merge` and `tcbench compare` all go through
/// these declarations, so a column's name, position and text form exist in exactly one place.
///
/// Text forms: numbers with round-trip precision, an empty field for "not available" (NaN, an
/// absent optional, and non-finite numbers, which no column can hold), booleans `true`/`false`,
/// statuses by their enum's to_string. Reading is strict about the values it finds (a field that
/// does not parse names file, line and column) and lenient about absent columns: only the columns a
/// table marks required must be present, so that a file of an older tcbench stays readable.
///
/// Timings. A column holds a timing exactly when its name ends in `_s` (seconds); no other column
/// name does. That rule lets `tcbench compare` and `tcbench merge` treat timings apart from results
/// on any file, by name alone.

#include <array>
#include <cstddef>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "tcbench/closed_loop.hpp"
#include "tcbench/io/csv.hpp"

namespace tcbench {

/// The `status` of a results.csv row: the closed loop's outcome (the ClosedLoopStatus of the same
/// value, by its name), or `error` when the scenario raised before or while it ran (the row's
/// `message` says what), or `crashed` when the worker process that ran it died or hung.
enum class ScenarioStatus {
  kConverged,
  kNotConverged,
  kConstraintViolated,
  kSolverFailed,
  kStopped,
  kDiverged,
  kTimeLimit,
  kError,
  kCrashed,  ///< the worker process solving it died or hung (the message says how); not a closed-loop status
};

/// Every status, in the order reports list them.
inline constexpr std::array kScenarioStatuses = {
    ScenarioStatus::kConverged,    ScenarioStatus::kNotConverged, ScenarioStatus::kConstraintViolated,
    ScenarioStatus::kSolverFailed, ScenarioStatus::kStopped,      ScenarioStatus::kDiverged,
    ScenarioStatus::kTimeLimit,    ScenarioStatus::kError,        ScenarioStatus::kCrashed,
};

/// Whether a row of this status holds a result: every closed-loop status does, a numerical failure
/// included (`not_converged`, `stopped`, ...); `error` and `crashed` do not (the scenario did not run
/// to an outcome). `tcbench run` exits 3 while its results hold such rows, and `--resume` runs them
/// again.
[[nodiscard]] constexpr bool has_result(ScenarioStatus status) {
  return status != ScenarioStatus::kError && status != ScenarioStatus::kCrashed;
}

/// The closed-loop statuses by their own names (closed_loop.hpp), and "error".
std::string_view to_string(ScenarioStatus status);
std::optional<ScenarioStatus> parse_scenario_status(std::string_view text);
ScenarioStatus scenario_status(ClosedLoopStatus status);

/// Whether a column of any tcbench table holds a timing (its name ends in `_s`).
[[nodiscard]] bool is_timing_column(std::string_view name);

/// A number that is not available (an empty field).
inline constexpr double kMissingNumber = std::numeric_limits<double>::quiet_NaN();

/// The `origin` of a results.csv row: a closed loop of the suite's grid, or one only a minimal-horizon
/// search ran (docs/metrics.md). A closed loop both name is a grid row.
inline constexpr std::string_view kGridOrigin = "grid";
inline constexpr std::string_view kSearchOrigin = "search";

/// Name of the first column of results.csv, the key that pairs rows across files.
inline constexpr std::string_view kScenarioIdColumn = "scenario_id";
/// Name of the column of the OCP back end (ocp/ocp_backend.hpp) that solved a row.
inline constexpr std::string_view kBackendColumn = "backend";
/// Name of the column of the median solver iterations per closed-loop step.
inline constexpr std::string_view kIterationsColumn = "ipopt_iterations_median";

/// One row of results.csv.
struct ResultRecord {
  std::string scenario_id;
  std::string system;    ///< system label
  std::string terminal;  ///< terminal label
  std::string strategy;  ///< registered strategy behind the label
  std::string solver_profile;
  std::string backend;  ///< the profile's OCP back end (ocp/ocp_backend.hpp); empty in files without it
  int horizon = 0;
  std::size_t x0_index = 0;
  std::vector<double> x0;
  int steps = 0;
  int steps_run = 0;  ///< steps the loop actually took (fewer than `steps` when it stopped early)
  std::string origin{kGridOrigin};
  ScenarioStatus status = ScenarioStatus::kError;
  bool converged = false;
  double closed_loop_cost = kMissingNumber;
  double v_inf = kMissingNumber;
  std::string v_inf_status;
  double cost_ratio = kMissingNumber;  ///< only for a converged loop
  std::optional<int> first_converged_step;
  double final_state_norm = kMissingNumber;
  double max_constraint_violation = kMissingNumber;
  std::optional<int> solver_failures;
  double ipopt_iterations_median = kMissingNumber;
  /// A loop that ran every step cleanly and did not converge, but still fell geometrically at the end,
  /// fast enough to reach the tolerance within as many steps again (closed_loop.hpp, is_slow): its
  /// status stays `not_converged`, this verdict tells it apart from one that stalls or grows.
  bool slow = false;
  /// For such a loop that falls geometrically (slow or not): the steps it would still need at its
  /// final rate (tail_decay.hpp); empty otherwise.
  std::optional<int> more_steps;
  std::string message;  ///< why the loop did not converge, or the error; empty for a converged loop
  double solve_time_median_s = kMissingNumber;
  double solve_time_p95_s = kMissingNumber;
  double solve_cpu_median_s = kMissingNumber;
  double mumps_wait_s = kMissingNumber;
  double scenario_wall_s = kMissingNumber;

  static constexpr double kNotAvailable = std::numeric_limits<double>::quiet_NaN();
};

/// Column names of results.csv for a suite whose largest state dimension is `max_nx`
/// (x0_1 .. x0_max_nx stand after x0_index; a smaller system leaves its extra ones empty).
std::vector<std::string> results_header(int max_nx);
/// The fields of one row, in results_header(max_nx) order.
std::vector<std::string> result_fields(const ResultRecord& record, int max_nx);
/// Every row of a results.csv table. Requires the columns scenario_id, system, terminal, horizon,
/// x0_index and status; throws tcbench::Error "SOURCE:LINE: 'column' must be ..., got '...'" for a
/// field that does not parse.
std::vector<ResultRecord> read_result_records(const CsvTable& table);
/// One row from its fields (a worker's answer, a row just written): the record results.csv gives
/// back for them, e.g. an infinity missing as it is there. `source` names the row in the errors of
/// read_result_records, and when the fields are not as many as results_header(max_nx).
ResultRecord read_result_fields(std::vector<std::string> fields, int max_nx, std::string source);

/// The `bound` of a search that found nothing while some of its loops failed on a non-finite model value.
inline constexpr std::string_view kModelNotFiniteBound = "model_not_finite";

/// One row of horizons.csv: the empirical minimal horizon of one system, terminal, solver profile
/// and initial state for one goal, found by a search ([studies] min_horizon) or read off the grid.
struct HorizonRecord {
  std::string system;
  std::string terminal;
  std::string strategy;
  std::string solver_profile;
  std::size_t x0_index = 0;
  std::string goal;  ///< SearchGoal::label(): "converges", "cost_ratio_within=0.001", "matches avi at N = 10"
  std::string method;                ///< "search" or "grid"
  std::vector<int> horizons_tested;  ///< in the order a search evaluated them; ascending for the grid
  int closed_loops = 0;              ///< closed loops the search spent (the horizons tested)
  std::optional<int> min_horizon;
  /// "exact": N - 1 was tested and failed (or N = 1); "at_most": nothing smaller was tested, so the
  /// minimum may lie below; "above_range": nothing tested met the goal; kModelNotFiniteBound: nothing
  /// did, and loops failed on a non-finite model value; "reference_failed": a horizon match whose
  /// reference did not converge; "incomplete": a closed loop it needs ran in another shard.
  std::string bound;
  std::string monotonicity;  ///< "verified", "violated" or "not_checked" (to_string(Monotonicity))
  std::optional<int> violated_at;
  /// A tested horizon below min_horizon (any, without one) had a slow loop (ResultRecord::slow): with
  /// more closed-loop steps the minimum may lie lower, or exist.
  bool steps_limited = false;
  std::optional<int> theoretical_horizon;  ///< the certificate's (goal "converges" only)
  double conservatism = kMissingNumber;    ///< theoretical / min_horizon
};

std::vector<std::string> horizons_header();
std::vector<std::string> horizon_fields(const HorizonRecord& record);
/// horizons.csv as a table (`source` its name in messages): what a file written from it holds.
CsvTable horizons_table(const std::vector<HorizonRecord>& records, std::string source);
/// Requires the columns system and terminal.
std::vector<HorizonRecord> read_horizon_records(const CsvTable& table);

/// One row of certificates.csv. The constant columns are the union over the rows written together,
/// in the order they first appear (certificates_text).
struct CertificateRecord {
  std::string system;
  std::string terminal;
  std::string strategy;
  std::optional<int> horizon;
  std::string horizon_source;
  bool checks_passed = false;
  std::string failed_checks;  ///< the names of the failed self-checks, separated by "; "
  std::string bound;          ///< the theorem and reading the horizon rests on (Certificate::bound)
  std::string bound_set;      ///< the set its constants were measured on (Certificate::bound_set)
  std::string auto_options;   ///< Certificate::auto_options_text(): "omega = 0.171356; vbar = 50"
  /// Certificate::horizon_audit(): "passed", "failed" (the theoretical horizon is not backed), "not
  /// checked", or empty without a horizon.
  std::string horizon_audit;
  /// name -> value, in the certificate's order.
  std::vector<std::pair<std::string, double>> constants;
  std::string error;  ///< why training failed (then there are no constants)
  double offline_time_s = kMissingNumber;
  double offline_cpu_s = kMissingNumber;

  /// The constant of that name, if the certificate has it with a value.
  [[nodiscard]] std::optional<double> constant(std::string_view name) const;
};

/// The whole certificates.csv as a table: header (fixed columns, the union of constant names, error,
/// timings) and one row per record, in the given order; `source` is its name in messages.
CsvTable certificates_table(const std::vector<CertificateRecord>& records, std::string source);
/// csv_text(certificates_table(records)).
std::string certificates_text(const std::vector<CertificateRecord>& records);
/// Requires the columns system and terminal; every column that is not a fixed one is a constant.
std::vector<CertificateRecord> read_certificate_records(const CsvTable& table);
/// The fixed columns of certificates.csv (those of certificates_text besides the constants).
std::vector<std::string> certificate_fixed_columns();

}  // namespace tcbench
