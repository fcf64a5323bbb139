#pragma once
/// \file compare/results_comparison.hpp
/// `tcbench compare` on two results.csv files (docs/metrics.md): did a change alter the results, and
/// did it slow the sweep down?
///
/// Rows are paired by `scenario_id`, unless the two files ran on different OCP back ends (the sets of
/// values of their `backend` column differ; a file without the column ran on Ipopt): scenario ids hash
/// the back end, so rows are then paired by system, terminal, solver_profile, horizon and x0_index,
/// scenario_id is not compared, and `ipopt_iterations_median` (the solvers' work, which differs where a
/// failing solve takes another path to the same status) is only counted (statistics_differ). The
/// `backend` column itself decides the pairing and is never a difference (so a file of an older tcbench
/// compares with a new Ipopt run). Every other column whose name does not end in `_s` is a result and
/// must agree: two fields agree when they are equal as text, or both parse as numbers a, b with
/// |a - b| <= atol + rtol max(|a|, |b|) (two NaNs agree; infinities only with themselves). A row in
/// one file only, a result column in one file only, or a field that disagrees is a difference;
/// any difference fails the comparison.
///
/// Columns ending in `_s` are timings. Per timing column: the pairs where both fields are positive
/// numbers, the median of the per-pair ratios new/base, and the exact sign test of how many pairs
/// went up vs down. With the column's GateRule (CompareSettings::rule_for(column)) the verdict is
/// the same as for benchmarks (compare/benchmark_comparison.hpp), the sign test taking the place of
/// the U test; `scenario_wall_s` is the column a user gates on, the others are reported alike.

#include <cstddef>
#include <map>
#include <string>
#include <vector>

#include "compare/benchmark_comparison.hpp"
#include "compare/compare_settings.hpp"
#include "tcbench/io/csv.hpp"

namespace tcbench {

struct ResultDifference {
  std::string scenario_id;  ///< the row's pairing key (ResultsComparison::key_columns); empty for a column
  std::string column;       ///< empty for a missing row
  std::string base_value;
  std::string new_value;
  std::string where;  ///< "BASE:LINE vs NEW:LINE", or the file holding the lone row / column
};

struct TimingDelta {
  std::string column;
  std::size_t pairs = 0;      ///< pairs with both values positive
  double median_ratio = 0.0;  ///< NaN when there are no pairs
  double p_value = 1.0;       ///< sign test; NaN when not tested
  GateRule rule;
  Verdict verdict = Verdict::kSame;
  std::string note;
};

struct ResultsComparison {
  /// What pairs rows: {"scenario_id"}, or the scenario's columns apart from its back end.
  std::vector<std::string> key_columns{"scenario_id"};
  std::string base_backends, new_backends;  ///< the back ends of each file, comma-separated
  std::size_t rows_compared = 0;            ///< pairing keys present in both files
  std::size_t statistics_differ = 0;        ///< across back ends: rows whose iteration median differs
  std::size_t result_columns = 0;           ///< non-timing columns compared
  std::vector<ResultDifference> differences;
  /// Columns of today's results.csv that only the new file has: the base was written before they
  /// existed, so they hold nothing to compare against; named, not counted as differences.
  std::vector<std::string> added_columns;
  std::vector<TimingDelta> timings;
  std::size_t timing_failures = 0;  ///< timing columns with verdict slower
};

/// Throws Error when a file lacks a pairing column or repeats a pairing key.
ResultsComparison compare_results(const CsvTable& base, const CsvTable& candidate,
                                  const CompareSettings& settings);

/// Each row of `t` under its pairing key, the fields of `key_columns` joined by '/'. Throws Error
/// "SOURCE:LINE: a/b 'x/y' appears twice (also at SOURCE:LINE)" for a repeated key, and when a key
/// column is missing.
std::map<std::string, std::size_t> rows_by_key(const CsvTable& t,
                                               const std::vector<std::string>& key_columns);

/// Pairs the rows of two files by key: calls `matched(key, base_row, new_row)` for each key of both, in
/// key order, and counts it in `rows_compared`. A key of one file only is a "(row)" difference, the
/// base's among the matched keys in that order, the new file's after them.
template <class Matched>
void pair_rows(const CsvTable& base, const CsvTable& candidate,
               const std::map<std::string, std::size_t>& base_rows,
               const std::map<std::string, std::size_t>& new_rows, std::size_t& rows_compared,
               std::vector<ResultDifference>& differences, Matched matched) {
  for (const auto& [key, b] : base_rows) {
    const auto it = new_rows.find(key);
    if (it == new_rows.end()) {
      differences.push_back({key, "", "(row)", "", base.location(b)});
      continue;
    }
    ++rows_compared;
    matched(key, b, it->second);
  }
  for (const auto& [key, n] : new_rows) {
    if (!base_rows.contains(key)) differences.push_back({key, "", "", "(row)", candidate.location(n)});
  }
}

/// Whether two fields agree under the tolerances (see the file comment).
bool fields_agree(const std::string& a, const std::string& b, double rtol, double atol);

/// Markdown table of the differences, one row each (at most `max_differences`, the rest counted);
/// `key` heads the column of the pairing key.
std::string render_differences(const std::vector<ResultDifference>& differences, const std::string& key,
                               std::size_t max_differences);

/// Markdown: a summary line, the differences (at most `max_differences` listed, the rest counted)
/// and the timing table.
std::string render_results_comparison(const ResultsComparison& comparison, const CompareSettings& settings,
                                      std::size_t max_differences = 50);

}  // namespace tcbench
