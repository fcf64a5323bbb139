#include "compare/results_comparison.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "stats/sign_test.hpp"
#include "tcbench/error.hpp"
#include "tcbench/io/results_schema.hpp"
#include "tcbench/ocp/ocp_backend.hpp"
#include "tcbench/report/markdown.hpp"

namespace tcbench {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

bool is_timing(const std::string& column) { return column.size() > 2 && column.ends_with("_s"); }

// The back ends a file's rows ran on; a file without the column (an older tcbench) ran on Ipopt.
std::set<std::string> backends_of(const CsvTable& t) {
  const auto c = t.column(kBackendColumn);
  if (!c) return {std::string(to_string(OcpBackend::kIpopt))};
  std::set<std::string> out;
  for (const auto& row : t.rows)
    out.insert(row[*c].empty() ? std::string(to_string(OcpBackend::kIpopt)) : row[*c]);
  return out;
}

TimingDelta compare_timing(const std::string& column, const std::vector<double>& base_values,
                           const std::vector<double>& new_values, const CompareSettings& settings) {
  TimingDelta d;
  d.column = column;
  d.rule = settings.rule_for(column);
  std::vector<double> ratios;
  std::size_t up = 0, down = 0;
  for (std::size_t i = 0; i < base_values.size(); ++i) {
    if (!(base_values[i] > 0.0) || !(new_values[i] > 0.0)) continue;
    ratios.push_back(new_values[i] / base_values[i]);
    if (new_values[i] > base_values[i]) ++up;
    if (new_values[i] < base_values[i]) ++down;
  }
  d.pairs = ratios.size();
  d.median_ratio = ratios.empty() ? kNaN : median_of(ratios);
  d.p_value = kNaN;
  // The sign test reaches p < alpha only from n pairs with 2^(1-n) < alpha.
  std::size_t needed = 1;
  while (std::ldexp(1.0, 1 - static_cast<int>(needed)) >= d.rule.alpha) ++needed;
  if (d.pairs < needed) {
    d.verdict = Verdict::kTooFew;
    d.note = fmt::format("{} pairs of positive timings; the sign test needs at least {} to reach p below {}",
                         d.pairs, needed, d.rule.alpha);
    return d;
  }
  d.p_value = stats::sign_test(up, down).p_value;
  d.verdict = gate_verdict(d.median_ratio, d.p_value, d.rule);
  return d;
}

}  // namespace

std::map<std::string, std::size_t> rows_by_key(const CsvTable& t,
                                               const std::vector<std::string>& key_columns) {
  std::vector<std::size_t> at;
  for (const auto& name : key_columns) at.push_back(t.require_column(name));
  std::map<std::string, std::size_t> out;
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    std::string key;
    for (std::size_t i = 0; i < at.size(); ++i) key += (i > 0 ? "/" : "") + t.rows[r][at[i]];
    const auto [it, inserted] = out.emplace(key, r);
    if (!inserted) {
      throw Error(fmt::format("{}: {} '{}' appears twice (also at {})", t.location(r),
                              fmt::join(key_columns, "/"), key, t.location(it->second)));
    }
  }
  return out;
}

bool fields_agree(const std::string& a, const std::string& b, double rtol, double atol) {
  if (a == b) return true;
  const auto x = parse_number(a), y = parse_number(b);
  if (!x || !y) return false;
  if (std::isnan(*x) || std::isnan(*y)) return std::isnan(*x) && std::isnan(*y);
  if (std::isinf(*x) || std::isinf(*y)) return *x == *y;
  return std::abs(*x - *y) <= atol + rtol * std::max(std::abs(*x), std::abs(*y));
}

namespace {

using ColumnPairs = std::vector<std::pair<std::size_t, std::size_t>>;

// The columns of both files by role: results (a result column in one file only is a difference, noted in
// `out`), timings present in both, and across back ends the solver's own statistics.
struct ComparedColumns {
  ColumnPairs results, timings, statistics;
};

ComparedColumns compared_columns(const CsvTable& base, const CsvTable& candidate, bool across_backends,
                                 ResultsComparison& out) {
  // The back end's column decides the pairing (a file without it holds Ipopt rows, backends_of), so it
  // is no difference; across back ends the ids differ by design, and iteration counts are the solvers'
  // work, which differs where a failing solve takes another path to its (equal) status; the message of a
  // failed loop names the first failed solve's status in the back end's own words (Ipopt may say
  // infeasible where the Riccati back end hits its iteration limit at the same step).
  const auto role = [&](const std::string& name) {
    if (name == kBackendColumn || (across_backends && name == kScenarioIdColumn)) return 0;
    if (across_backends && (name == kIterationsColumn || name == "message")) return 3;
    return is_timing(name) ? 2 : 1;
  };
  ComparedColumns columns;
  for (std::size_t c = 0; c < base.header.size(); ++c) {
    const std::string& name = base.header[c];
    const int r = role(name);
    const auto other = candidate.column(name);
    if (r == 0) continue;
    if (!other) {
      if (r == 1) out.differences.push_back({"", name, "(column)", "", base.source});
      continue;
    }
    (r == 1 ? columns.results : r == 2 ? columns.timings : columns.statistics).emplace_back(c, *other);
  }
  // A column the base lacks but today's schema declares was added after the base was written: the
  // base says nothing about it. Any other column of one file only is a difference.
  const std::vector<std::string> schema = results_header(0);
  for (const std::string& name : candidate.header) {
    if (base.column(name) || role(name) != 1) continue;
    if (std::find(schema.begin(), schema.end(), name) != schema.end()) {
      out.added_columns.push_back(name);
    } else {
      out.differences.push_back({"", name, "", "(column)", candidate.source});
    }
  }
  return columns;
}

}  // namespace

ResultsComparison compare_results(const CsvTable& base, const CsvTable& candidate,
                                  const CompareSettings& settings) {
  ResultsComparison out;
  out.base_backends = fmt::format("{}", fmt::join(backends_of(base), ", "));
  out.new_backends = fmt::format("{}", fmt::join(backends_of(candidate), ", "));
  const bool across_backends = out.base_backends != out.new_backends;
  if (across_backends) out.key_columns = {"system", "terminal", "solver_profile", "horizon", "x0_index"};
  const auto base_rows = rows_by_key(base, out.key_columns),
             new_rows = rows_by_key(candidate, out.key_columns);
  const ComparedColumns columns = compared_columns(base, candidate, across_backends, out);
  out.result_columns = columns.results.size();

  const auto disagree = [&](std::size_t b, std::size_t n, std::size_t cb, std::size_t cn) {
    return !fields_agree(base.rows[b][cb], candidate.rows[n][cn], settings.rtol, settings.atol);
  };
  std::vector<std::vector<double>> timing_base(columns.timings.size()), timing_new(columns.timings.size());
  pair_rows(
      base, candidate, base_rows, new_rows, out.rows_compared, out.differences,
      [&](const std::string& id, std::size_t b, std::size_t n) {
        for (const auto& [cb, cn] : columns.results) {
          if (disagree(b, n, cb, cn)) {
            out.differences.push_back({id, base.header[cb], base.rows[b][cb], candidate.rows[n][cn],
                                       base.location(b) + " vs " + candidate.location(n)});
          }
        }
        for (const auto& [cb, cn] : columns.statistics)
          out.statistics_differ += disagree(b, n, cb, cn) ? 1 : 0;
        for (std::size_t k = 0; k < columns.timings.size(); ++k) {
          timing_base[k].push_back(parse_number(base.rows[b][columns.timings[k].first]).value_or(kNaN));
          timing_new[k].push_back(parse_number(candidate.rows[n][columns.timings[k].second]).value_or(kNaN));
        }
      });
  for (std::size_t k = 0; k < columns.timings.size(); ++k) {
    out.timings.push_back(
        compare_timing(base.header[columns.timings[k].first], timing_base[k], timing_new[k], settings));
    if (out.timings.back().verdict == Verdict::kSlower) ++out.timing_failures;
  }
  return out;
}

std::string render_differences(const std::vector<ResultDifference>& differences, const std::string& key,
                               std::size_t max_differences) {
  MarkdownTable table({{key}, {"column"}, {"base"}, {"new"}, {"where"}});
  for (std::size_t i = 0; i < differences.size() && i < max_differences; ++i) {
    const auto& d = differences[i];
    table.add_row({d.scenario_id.empty() ? "" : markdown_code(d.scenario_id),
                   d.column.empty() ? "" : markdown_code(d.column), markdown_code(d.base_value),
                   markdown_code(d.new_value), markdown_escape(d.where)});
  }
  std::string out = table.render();
  if (differences.size() > max_differences)
    out += fmt::format("\n... and {} more differences\n", differences.size() - max_differences);
  return out;
}

std::string render_results_comparison(const ResultsComparison& comparison, const CompareSettings& settings,
                                      std::size_t max_differences) {
  const bool differ = !comparison.differences.empty();
  std::string out = fmt::format(
      "**{}**: {} scenarios in both files, {} result columns compared (rtol {:g}, atol {:g}): {} "
      "difference{}; "
      "{} timing column{} slower\n\n",
      differ || (comparison.timing_failures > 0 && settings.gate_timings) ? "FAIL" : "PASS",
      comparison.rows_compared, comparison.result_columns, settings.rtol, settings.atol,
      comparison.differences.size(), comparison.differences.size() == 1 ? "" : "s",
      comparison.timing_failures, comparison.timing_failures == 1 ? "" : "s");
  const std::string key = fmt::format("{}", fmt::join(comparison.key_columns, "/"));
  if (!comparison.added_columns.empty()) {
    out += fmt::format(
        "Columns only the new file has, added to results.csv after the base was written (not "
        "compared): {}.\n\n",
        fmt::join(comparison.added_columns, ", "));
  }
  if (comparison.base_backends != comparison.new_backends) {
    out += fmt::format(
        "Back ends {} (base) and {} (new): rows paired by {}; scenario ids not compared, and `{}` and "
        "`message` (the solvers' work, and a failed loop's solver status in the back end's own words) only "
        "counted: they differ in {} of the {} rows.\n\n",
        comparison.base_backends, comparison.new_backends, key, kIterationsColumn,
        comparison.statistics_differ, comparison.rows_compared);
  }
  if (differ) out += render_differences(comparison.differences, key, max_differences) + "\n";
  MarkdownTable timing(
      numeric_columns({"timing column", "pairs", "median ratio", "p (sign test)", "threshold", "verdict"},
                      {"timing column", "verdict"}));
  for (const auto& t : comparison.timings) {
    timing.add_row({markdown_code(t.column), fmt::format("{}", t.pairs), format_ratio(t.median_ratio),
                    format_p_value(t.p_value), fmt::format("{:g}%", 100.0 * t.rule.threshold),
                    t.verdict == Verdict::kSlower ? "**slower**" : to_string(t.verdict)});
  }
  out += timing.render();
  return out;
}

}  // namespace tcbench
