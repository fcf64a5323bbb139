#include "tcbench/io/results_schema.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "io/stored_record.hpp"
#include "io/table_columns.hpp"

namespace tcbench {
namespace {

using detail::column;
using detail::columns_of;
using detail::TableColumn;
using R = ResultRecord;

// results.csv: these columns, with x0_1 .. x0_n between the two lists.
const std::vector<TableColumn<R>>& result_columns_before_x0() {
  static const std::vector<TableColumn<R>> columns =
      columns_of(column(kScenarioIdColumn, &R::scenario_id, true), column("system", &R::system, true),
                 column("terminal", &R::terminal, true), column("strategy", &R::strategy),
                 column("solver_profile", &R::solver_profile), column(kBackendColumn, &R::backend),
                 column("horizon", &R::horizon, true), column("x0_index", &R::x0_index, true));
  return columns;
}

const std::vector<TableColumn<R>>& result_columns_after_x0() {
  static const std::vector<TableColumn<R>> columns = columns_of(
      column("steps", &R::steps), column("steps_run", &R::steps_run), column("origin", &R::origin),
      column("status", &R::status, true), column("converged", &R::converged),
      column("closed_loop_cost", &R::closed_loop_cost), column("v_inf", &R::v_inf),
      column("v_inf_status", &R::v_inf_status), column("cost_ratio", &R::cost_ratio),
      column("first_converged_step", &R::first_converged_step),
      column("final_state_norm", &R::final_state_norm),
      column("max_constraint_violation", &R::max_constraint_violation),
      column("solver_failures", &R::solver_failures), column(kIterationsColumn, &R::ipopt_iterations_median),
      column("slow", &R::slow), column("more_steps", &R::more_steps), column("message", &R::message),
      column("solve_time_median_s", &R::solve_time_median_s),
      column("solve_time_p95_s", &R::solve_time_p95_s), column("solve_cpu_median_s", &R::solve_cpu_median_s),
      column("mumps_wait_s", &R::mumps_wait_s), column("scenario_wall_s", &R::scenario_wall_s));
  return columns;
}

std::string x0_column(int i) { return fmt::format("x0_{}", i + 1); }

using H = HorizonRecord;
const std::vector<TableColumn<H>>& horizon_columns() {
  static const std::vector<TableColumn<H>> columns = columns_of(
      column("system", &H::system, true), column("terminal", &H::terminal, true),
      column("strategy", &H::strategy), column("solver_profile", &H::solver_profile),
      column("x0_index", &H::x0_index), column("goal", &H::goal), column("method", &H::method),
      column("horizons_tested", &H::horizons_tested), column("closed_loops", &H::closed_loops),
      column("min_horizon", &H::min_horizon), column("bound", &H::bound),
      column("monotonicity", &H::monotonicity), column("violated_at", &H::violated_at),
      column("steps_limited", &H::steps_limited), column("theoretical_horizon", &H::theoretical_horizon),
      column("conservatism", &H::conservatism));
  return columns;
}

using C = CertificateRecord;
// certificates.csv: these columns, the constants, then the trailing ones.
const std::vector<TableColumn<C>>& certificate_columns_before_constants() {
  static const std::vector<TableColumn<C>> columns =
      columns_of(column("system", &C::system, true), column("terminal", &C::terminal, true),
                 column("strategy", &C::strategy), column("horizon", &C::horizon),
                 column("horizon_source", &C::horizon_source), column("checks_passed", &C::checks_passed),
                 column("failed_checks", &C::failed_checks), column("bound", &C::bound),
                 column("bound_set", &C::bound_set), column("auto_options", &C::auto_options),
                 column("horizon_audit", &C::horizon_audit));
  return columns;
}

const std::vector<TableColumn<C>>& certificate_columns_after_constants() {
  static const std::vector<TableColumn<C>> columns =
      columns_of(column("error", &C::error), column("offline_time_s", &C::offline_time_s),
                 column("offline_cpu_s", &C::offline_cpu_s));
  return columns;
}

template <typename Record>
bool declared(const std::vector<TableColumn<Record>>& columns, std::string_view name) {
  return std::any_of(columns.begin(), columns.end(), [&](const auto& c) { return c.name == name; });
}

}  // namespace

// A ScenarioStatus other than kError is the ClosedLoopStatus of the same value: its name is that one's.
static_assert(static_cast<int>(ScenarioStatus::kConverged) == static_cast<int>(ClosedLoopStatus::kConverged));
static_assert(static_cast<int>(ScenarioStatus::kNotConverged) ==
              static_cast<int>(ClosedLoopStatus::kNotConverged));
static_assert(static_cast<int>(ScenarioStatus::kConstraintViolated) ==
              static_cast<int>(ClosedLoopStatus::kConstraintViolated));
static_assert(static_cast<int>(ScenarioStatus::kSolverFailed) ==
              static_cast<int>(ClosedLoopStatus::kSolverFailed));
static_assert(static_cast<int>(ScenarioStatus::kStopped) == static_cast<int>(ClosedLoopStatus::kStopped));
static_assert(static_cast<int>(ScenarioStatus::kDiverged) == static_cast<int>(ClosedLoopStatus::kDiverged));
static_assert(static_cast<int>(ScenarioStatus::kTimeLimit) == static_cast<int>(ClosedLoopStatus::kTimeLimit));
static_assert(static_cast<int>(ScenarioStatus::kError) == static_cast<int>(ClosedLoopStatus::kTimeLimit) + 1);

std::string_view to_string(ScenarioStatus status) {
  if (status == ScenarioStatus::kError) return "error";
  if (status == ScenarioStatus::kCrashed) return "crashed";
  return to_string(static_cast<ClosedLoopStatus>(status));
}

std::optional<ScenarioStatus> parse_scenario_status(std::string_view text) {
  for (const auto s : kScenarioStatuses) {
    if (to_string(s) == text) return s;
  }
  return std::nullopt;
}

ScenarioStatus scenario_status(ClosedLoopStatus status) { return static_cast<ScenarioStatus>(status); }

bool is_timing_column(std::string_view name) { return name.size() > 2 && name.ends_with("_s"); }

std::vector<std::string> results_header(int max_nx) {
  std::vector<std::string> h;
  detail::append_names(result_columns_before_x0(), h);
  for (int i = 0; i < max_nx; ++i) h.push_back(x0_column(i));
  detail::append_names(result_columns_after_x0(), h);
  return h;
}

std::vector<std::string> result_fields(const ResultRecord& record, int max_nx) {
  std::vector<std::string> fields;
  detail::append_fields(record, result_columns_before_x0(), fields);
  for (int i = 0; i < max_nx; ++i) {
    const auto k = static_cast<std::size_t>(i);
    fields.push_back(k < record.x0.size() ? format_number_or_empty(record.x0[k]) : std::string());
  }
  detail::append_fields(record, result_columns_after_x0(), fields);
  return fields;
}

std::vector<ResultRecord> read_result_records(const CsvTable& table) {
  const auto before = detail::locate_columns(table, result_columns_before_x0());
  const auto after = detail::locate_columns(table, result_columns_after_x0());
  std::vector<std::size_t> x0_at;
  for (int i = 0;; ++i) {
    const auto c = table.column(x0_column(i));
    if (!c) break;
    x0_at.push_back(*c);
  }
  std::vector<ResultRecord> records(table.rows.size());
  for (std::size_t r = 0; r < table.rows.size(); ++r) {
    ResultRecord& record = records[r];
    detail::read_fields(table, r, result_columns_before_x0(), before, record);
    detail::read_fields(table, r, result_columns_after_x0(), after, record);
    for (std::size_t i = 0; i < x0_at.size(); ++i) {
      const std::string& text = table.rows[r][x0_at[i]];
      if (text.empty()) break;  // beyond this system's state dimension
      double v = kMissingNumber;
      detail::parse_field(text, {table.location(r), table.header[x0_at[i]]}, v);
      record.x0.push_back(v);
    }
  }
  return records;
}

ResultRecord detail::stored_result(ResultRecord record, int max_nx) {
  store_fields(record, result_columns_before_x0());
  store_fields(record, result_columns_after_x0());
  // x0_1 .. x0_max_nx, read up to the first empty one.
  std::size_t kept = 0;
  while (kept < record.x0.size() && kept < static_cast<std::size_t>(std::max(max_nx, 0)) &&
         std::isfinite(record.x0[kept]))
    ++kept;
  record.x0.resize(kept);
  return record;
}

ResultRecord read_result_fields(std::vector<std::string> fields, int max_nx, std::string source) {
  CsvTable table{std::move(source), results_header(max_nx), {}, {}};
  if (fields.size() != table.header.size()) {
    throw Error(fmt::format("{}: {} fields, not the {} of a results row", table.source, fields.size(),
                            table.header.size()));
  }
  table.rows.push_back(std::move(fields));
  return std::move(read_result_records(table).front());
}

std::vector<std::string> horizons_header() {
  std::vector<std::string> h;
  detail::append_names(horizon_columns(), h);
  return h;
}

std::vector<std::string> horizon_fields(const HorizonRecord& record) {
  std::vector<std::string> fields;
  detail::append_fields(record, horizon_columns(), fields);
  return fields;
}

CsvTable horizons_table(const std::vector<HorizonRecord>& records, std::string source) {
  CsvTable table{std::move(source), horizons_header(), {}, {}};
  for (const auto& h : records) table.rows.push_back(horizon_fields(h));
  return table;
}

std::vector<HorizonRecord> read_horizon_records(const CsvTable& table) {
  const auto at = detail::locate_columns(table, horizon_columns());
  std::vector<HorizonRecord> records(table.rows.size());
  for (std::size_t r = 0; r < table.rows.size(); ++r) {
    detail::read_fields(table, r, horizon_columns(), at, records[r]);
  }
  return records;
}

std::optional<double> CertificateRecord::constant(std::string_view name) const {
  for (const auto& [n, v] : constants) {
    if (n == name && !std::isnan(v)) return v;
  }
  return std::nullopt;
}

CsvTable certificates_table(const std::vector<CertificateRecord>& records, std::string source) {
  std::vector<std::string> names;  // the union of constant names, in first-seen order
  for (const auto& r : records) {
    for (const auto& [name, value] : r.constants) {
      if (std::find(names.begin(), names.end(), name) == names.end()) names.push_back(name);
    }
  }
  std::vector<std::string> header;
  detail::append_names(certificate_columns_before_constants(), header);
  header.insert(header.end(), names.begin(), names.end());
  detail::append_names(certificate_columns_after_constants(), header);
  CsvTable table{std::move(source), std::move(header), {}, {}};
  for (const auto& r : records) {
    std::vector<std::string> fields;
    detail::append_fields(r, certificate_columns_before_constants(), fields);
    for (const auto& name : names) {
      const auto it = std::find_if(r.constants.begin(), r.constants.end(),
                                   [&](const auto& c) { return c.first == name; });
      fields.push_back(it == r.constants.end() ? std::string() : format_number_or_empty(it->second));
    }
    detail::append_fields(r, certificate_columns_after_constants(), fields);
    table.rows.push_back(std::move(fields));
  }
  return table;
}

std::string certificates_text(const std::vector<CertificateRecord>& records) {
  return csv_text(certificates_table(records, "certificates.csv"));
}

std::vector<std::string> certificate_fixed_columns() {
  std::vector<std::string> names;
  detail::append_names(certificate_columns_before_constants(), names);
  detail::append_names(certificate_columns_after_constants(), names);
  return names;
}

std::vector<CertificateRecord> read_certificate_records(const CsvTable& table) {
  const auto before = detail::locate_columns(table, certificate_columns_before_constants());
  const auto after = detail::locate_columns(table, certificate_columns_after_constants());
  std::vector<std::size_t> constant_at;
  for (std::size_t c = 0; c < table.header.size(); ++c) {
    const std::string& name = table.header[c];
    if (!declared(certificate_columns_before_constants(), name) &&
        !declared(certificate_columns_after_constants(), name)) {
      constant_at.push_back(c);
    }
  }
  std::vector<CertificateRecord> records(table.rows.size());
  for (std::size_t r = 0; r < table.rows.size(); ++r) {
    CertificateRecord& record = records[r];
    detail::read_fields(table, r, certificate_columns_before_constants(), before, record);
    detail::read_fields(table, r, certificate_columns_after_constants(), after, record);
    for (const std::size_t c : constant_at) {
      double v = kMissingNumber;
      detail::parse_field(table.rows[r][c], {table.location(r), table.header[c]}, v);
      record.constants.emplace_back(table.header[c], v);
    }
  }
  return records;
}

}  // namespace tcbench
