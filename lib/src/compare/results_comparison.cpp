#include "compare/results_comparison.hpp"

#include <cmath>
#include <limits>
#include <map>

#include <fmt/format.h>

#include "stats/sign_test.hpp"
#include "tcbench/error.hpp"
#include "tcbench/report/markdown.hpp"

namespace tcbench {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

bool is_timing(const std::string& column) { return column.size() > 2 && column.ends_with("_s"); }

std::map<std::string, std::size_t> rows_by_id(const CsvTable& t) {
  const std::size_t id = t.require_column("scenario_id");
  std::map<std::string, std::size_t> out;
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    const auto [it, inserted] = out.emplace(t.rows[r][id], r);
    if (!inserted) {
      throw Error(fmt::format("{}: scenario_id '{}' appears twice (also at {})", t.location(r), t.rows[r][id],
                              t.location(it->second)));
    }
  }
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

bool fields_agree(const std::string& a, const std::string& b, double rtol, double atol) {
  if (a == b) return true;
  const auto x = parse_number(a), y = parse_number(b);
  if (!x || !y) return false;
  if (std::isnan(*x) || std::isnan(*y)) return std::isnan(*x) && std::isnan(*y);
  if (std::isinf(*x) || std::isinf(*y)) return *x == *y;
  return std::abs(*x - *y) <= atol + rtol * std::max(std::abs(*x), std::abs(*y));
}

ResultsComparison compare_results(const CsvTable& base, const CsvTable& candidate,
                                  const CompareSettings& settings) {
  const auto base_rows = rows_by_id(base), new_rows = rows_by_id(candidate);
  ResultsComparison out;
  // Columns: result columns of either file (a column in one file only is a difference), timing
  // columns present in both.
  std::vector<std::pair<std::size_t, std::size_t>> result_columns, timing_columns;
  for (std::size_t c = 0; c < base.header.size(); ++c) {
    const std::string& name = base.header[c];
    const auto other = candidate.column(name);
    if (!other) {
      if (!is_timing(name)) out.differences.push_back({"", name, "(column)", "", base.source});
      continue;
    }
    (is_timing(name) ? timing_columns : result_columns).emplace_back(c, *other);
  }
  for (const std::string& name : candidate.header) {
    if (!base.column(name) && !is_timing(name))
      out.differences.push_back({"", name, "", "(column)", candidate.source});
  }
  out.result_columns = result_columns.size();

  std::vector<std::vector<double>> timing_base(timing_columns.size()), timing_new(timing_columns.size());
  for (const auto& [id, b] : base_rows) {
    const auto it = new_rows.find(id);
    if (it == new_rows.end()) {
      out.differences.push_back({id, "", "(row)", "", base.location(b)});
      continue;
    }
    ++out.rows_compared;
    const std::size_t n = it->second;
    for (const auto& [cb, cn] : result_columns) {
      const std::string& x = base.rows[b][cb];
      const std::string& y = candidate.rows[n][cn];
      if (!fields_agree(x, y, settings.rtol, settings.atol)) {
        out.differences.push_back(
            {id, base.header[cb], x, y, base.location(b) + " vs " + candidate.location(n)});
      }
    }
    for (std::size_t k = 0; k < timing_columns.size(); ++k) {
      timing_base[k].push_back(parse_number(base.rows[b][timing_columns[k].first]).value_or(kNaN));
      timing_new[k].push_back(parse_number(candidate.rows[n][timing_columns[k].second]).value_or(kNaN));
    }
  }
  for (const auto& [id, n] : new_rows) {
    if (!base_rows.count(id)) out.differences.push_back({id, "", "", "(row)", candidate.location(n)});
  }
  for (std::size_t k = 0; k < timing_columns.size(); ++k) {
    out.timings.push_back(
        compare_timing(base.header[timing_columns[k].first], timing_base[k], timing_new[k], settings));
    if (out.timings.back().verdict == Verdict::kSlower) ++out.timing_failures;
  }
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
  if (differ) {
    MarkdownTable table({{"scenario_id"}, {"column"}, {"base"}, {"new"}, {"where"}});
    for (std::size_t i = 0; i < comparison.differences.size() && i < max_differences; ++i) {
      const auto& d = comparison.differences[i];
      table.add_row({d.scenario_id.empty() ? "" : markdown_code(d.scenario_id),
                     d.column.empty() ? "" : markdown_code(d.column), markdown_code(d.base_value),
                     markdown_code(d.new_value), markdown_escape(d.where)});
    }
    out += table.render();
    if (comparison.differences.size() > max_differences) {
      out += fmt::format("\n... and {} more differences\n", comparison.differences.size() - max_differences);
    }
    out += "\n";
  }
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
