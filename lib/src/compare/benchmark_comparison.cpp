#include "compare/benchmark_comparison.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include <fmt/format.h>

#include "stats/mann_whitney.hpp"
#include "tcbench/enum_names.hpp"
#include "tcbench/error.hpp"
#include "tcbench/report/markdown.hpp"

namespace tcbench {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

BenchmarkDelta one_sided(const BenchmarkSamples& s, bool in_base, const CompareSettings& settings) {
  BenchmarkDelta d;
  d.name = s.name;
  d.rule = settings.rule_for(s.name);
  (in_base ? d.base_repetitions : d.new_repetitions) = s.seconds.size();
  const double m = s.seconds.empty() ? kNaN : median_of(s.seconds);
  d.base_median_s = in_base ? m : kNaN;
  d.new_median_s = in_base ? kNaN : m;
  d.ratio = kNaN;
  d.p_value = kNaN;
  d.verdict = in_base ? Verdict::kOnlyBase : Verdict::kOnlyNew;
  d.note = in_base ? "not in the new file" : "not in the base file";
  return d;
}

BenchmarkDelta two_sided(const BenchmarkSamples& b, const BenchmarkSamples& n,
                         const CompareSettings& settings) {
  BenchmarkDelta d;
  d.name = b.name;
  d.rule = settings.rule_for(b.name);
  d.base_repetitions = b.seconds.size();
  d.new_repetitions = n.seconds.size();
  d.base_median_s = b.seconds.empty() ? kNaN : median_of(b.seconds);
  d.new_median_s = n.seconds.empty() ? kNaN : median_of(n.seconds);
  d.ratio = d.base_median_s > 0.0 ? d.new_median_s / d.base_median_s : kNaN;
  d.p_value = kNaN;
  if (!b.error.empty() || !n.error.empty()) {
    d.verdict = Verdict::kError;
    d.note = !n.error.empty() ? fmt::format("new: {}", n.error) : fmt::format("base: {}", b.error);
    return d;
  }
  const std::size_t needed = stats::min_repetitions_for(d.rule.alpha);
  if (b.seconds.size() < needed || n.seconds.size() < needed) {
    d.verdict = Verdict::kTooFew;
    if (b.aggregates_only || n.aggregates_only) {
      d.note = fmt::format("{} file holds only aggregates; rerun without --benchmark_report_aggregates_only",
                           b.aggregates_only ? "base" : "new");
    } else {
      d.note = fmt::format("{} and {} repetitions; the U test needs at least {} per side to reach p < {}",
                           b.seconds.size(), n.seconds.size(), needed, d.rule.alpha);
    }
    return d;
  }
  d.p_value = stats::mann_whitney_u(b.seconds, n.seconds).p_value;
  if (!std::isfinite(d.ratio)) {
    // A zero base median (a benchmark too fast for the clock): the ratio says nothing.
    d.verdict = Verdict::kSame;
    d.note = "base median is zero";
    return d;
  }
  d.verdict = gate_verdict(d.ratio, d.p_value, d.rule);
  return d;
}

}  // namespace

Verdict gate_verdict(double ratio, double p_value, const GateRule& rule) {
  if (std::abs(ratio - 1.0) <= rule.threshold) return Verdict::kSame;
  if (!(p_value < rule.alpha)) return Verdict::kNoisy;
  return ratio > 1.0 ? Verdict::kSlower : Verdict::kFaster;
}

std::string to_string(Verdict verdict) {
  // In the order of Verdict.
  static constexpr EnumNames<Verdict, 8> kNames{
      {"faster", "slower", "same", "noisy", "too_few", "error", "only_base", "only_new"}};
  return std::string(kNames(verdict));
}

double median_of(std::vector<double> values) {
  if (values.empty()) throw Error("median of an empty sample");
  const std::size_t mid = values.size() / 2;
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(mid), values.end());
  const double upper = values[mid];
  if (values.size() % 2 == 1) return upper;
  const double lower = *std::max_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(mid));
  return 0.5 * (lower + upper);
}

BenchmarkComparison compare_benchmarks(const BenchmarkFile& base, const BenchmarkFile& candidate,
                                       const CompareSettings& settings) {
  std::map<std::string, const BenchmarkSamples*> in_new;
  for (const auto& s : candidate.benchmarks) in_new.emplace(s.name, &s);
  std::map<std::string, bool> seen;
  BenchmarkComparison out;
  for (const auto& b : base.benchmarks) {
    seen[b.name] = true;
    const auto it = in_new.find(b.name);
    out.rows.push_back(it == in_new.end() ? one_sided(b, true, settings)
                                          : two_sided(b, *it->second, settings));
  }
  for (const auto& n : candidate.benchmarks) {
    if (!seen.count(n.name)) out.rows.push_back(one_sided(n, false, settings));
  }
  for (const auto& r : out.rows) {
    if (r.verdict == Verdict::kSlower) ++out.failures;
    if (r.verdict == Verdict::kTooFew || r.verdict == Verdict::kError) ++out.untestable;
  }
  return out;
}

std::string format_ratio(double ratio) {
  return std::isfinite(ratio) ? fmt::format("{:.3f}", ratio) : std::string(kNotAvailable);
}

std::string format_p_value(double p) {
  return std::isfinite(p) ? fmt::format("{:.3g}", p) : std::string(kNotAvailable);
}

std::string format_duration(double seconds) {
  if (!std::isfinite(seconds)) return std::string(kNotAvailable);
  const double a = std::abs(seconds);
  if (a == 0.0) return "0 s";
  if (a < 1e-6) return fmt::format("{:.3g} ns", seconds * 1e9);
  if (a < 1e-3) return fmt::format("{:.3g} us", seconds * 1e6);
  if (a < 1.0) return fmt::format("{:.3g} ms", seconds * 1e3);
  return fmt::format("{:.3g} s", seconds);
}

std::string render_benchmark_comparison(const BenchmarkComparison& comparison,
                                        const CompareSettings& settings) {
  std::map<Verdict, std::size_t> counts;
  for (const auto& r : comparison.rows) ++counts[r.verdict];
  std::string summary;
  for (const Verdict v : {Verdict::kSlower, Verdict::kFaster, Verdict::kNoisy, Verdict::kSame,
                          Verdict::kTooFew, Verdict::kError, Verdict::kOnlyBase, Verdict::kOnlyNew}) {
    if (counts[v] == 0) continue;
    summary += fmt::format("{}{} {}", summary.empty() ? "" : ", ", counts[v], to_string(v));
  }
  std::string out = fmt::format(
      "**{}**: {} benchmarks ({}); metric {}, default gate: slower by more than {:g}% "
      "at p < {:g}\n\n",
      comparison.failures > 0     ? "FAIL"
      : comparison.untestable > 0 ? "UNTESTED"
                                  : "PASS",
      comparison.rows.size(), summary.empty() ? "none" : summary, to_string(settings.metric),
      100.0 * settings.defaults.threshold, settings.defaults.alpha);
  MarkdownTable table(numeric_columns(
      {"benchmark", "base", "new", "ratio", "p", "reps", "threshold", "verdict"}, {"benchmark", "verdict"}));
  for (const auto& r : comparison.rows) {
    table.add_row({markdown_code(r.name), format_duration(r.base_median_s), format_duration(r.new_median_s),
                   format_ratio(r.ratio), format_p_value(r.p_value),
                   fmt::format("{}/{}", r.base_repetitions, r.new_repetitions),
                   fmt::format("{:g}%", 100.0 * r.rule.threshold),
                   r.verdict == Verdict::kSlower ? "**slower**" : to_string(r.verdict)});
  }
  out += table.render();
  std::string notes;
  for (const auto& r : comparison.rows) {
    if (r.note.empty() || r.verdict == Verdict::kOnlyBase || r.verdict == Verdict::kOnlyNew) continue;
    notes += fmt::format("* {}: {}\n", markdown_code(r.name), markdown_escape(r.note));
  }
  if (!notes.empty()) out += "\n" + notes;
  std::size_t needed = 0;
  for (const auto& r : comparison.rows) {
    if (r.verdict == Verdict::kTooFew) needed = std::max(needed, stats::min_repetitions_for(r.rule.alpha));
  }
  if (needed > 0) {
    out += fmt::format(
        "\nRerun both sides with `--benchmark_repetitions=N`, N >= {} (10 or more gives the test the power "
        "to "
        "see a 5% change on a noisy machine).\n",
        needed);
  }
  return out;
}

}  // namespace tcbench
