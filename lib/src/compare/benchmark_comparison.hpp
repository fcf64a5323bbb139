#pragma once
/// \file compare/benchmark_comparison.hpp
/// The performance gate of `tcbench compare` on two Google Benchmark files (docs/benchmarking.md).
///
/// Per benchmark present in both files: the medians of the repetitions, ratio = median_new /
/// median_base, and the two-sided Mann-Whitney U p-value of the two sets of repetitions. With the
/// benchmark's GateRule (threshold t, level alpha) the verdict is
///   * slower — p < alpha and ratio > 1 + t: the only verdict that fails the gate;
///   * faster — p < alpha and ratio < 1 - t;
///   * noisy  — p >= alpha but the medians differ by more than t: a change too uncertain to act on;
///   * same   — the medians are within t of each other (significant or not);
///   * too_few — a side has fewer repetitions than the test needs to reach p < alpha at all
///     (stats::min_repetitions_for; 4 per side for alpha = 0.05), or only aggregates;
///   * error  — a side recorded error_occurred;
///   * only_base / only_new — the benchmark is in one file only (added or removed; never fails).
/// A gate whose benchmarks could not be tested (too_few, error) must not pass silently: `untestable`
/// counts them and the CLI exits 2 for them when nothing failed.

#include <cstddef>
#include <string>
#include <vector>

#include "compare/benchmark_file.hpp"
#include "compare/compare_settings.hpp"

namespace tcbench {

enum class Verdict { kFaster, kSlower, kSame, kNoisy, kTooFew, kError, kOnlyBase, kOnlyNew };

/// "faster", "slower", "same", "noisy", "too_few", "error", "only_base", "only_new".
std::string to_string(Verdict verdict);

struct BenchmarkDelta {
  std::string name;
  std::size_t base_repetitions = 0;
  std::size_t new_repetitions = 0;
  double base_median_s = 0.0;  ///< NaN when the side has no samples
  double new_median_s = 0.0;
  double ratio = 0.0;    ///< new / base median; NaN when not available
  double p_value = 1.0;  ///< NaN when not tested
  GateRule rule;
  Verdict verdict = Verdict::kSame;
  std::string note;  ///< why a benchmark was not tested, or the error message
};

struct BenchmarkComparison {
  std::vector<BenchmarkDelta> rows;  ///< base order, then benchmarks only in the new file
  std::size_t failures = 0;          ///< rows with verdict slower
  std::size_t untestable = 0;        ///< rows with verdict too_few or error
};

/// The verdict for a finite ratio that was tested with p-value `p_value`: same within the
/// threshold, noisy beyond it without significance, else slower or faster (see the file comment).
Verdict gate_verdict(double ratio, double p_value, const GateRule& rule);

/// The median of a non-empty sample (mean of the middle two for an even count).
double median_of(std::vector<double> values);

BenchmarkComparison compare_benchmarks(const BenchmarkFile& base, const BenchmarkFile& candidate,
                                       const CompareSettings& settings);

/// The comparison as Markdown: a summary line, then the table (benchmark, base, new, ratio, p,
/// repetitions, threshold, verdict) with times in adaptive units, then notes for untested rows.
std::string render_benchmark_comparison(const BenchmarkComparison& comparison,
                                        const CompareSettings& settings);

/// A time in seconds with 3 significant digits and a unit chosen so the number lies in [1, 1000):
/// "812 ns", "1.74 ms", "12.3 s"; "n/a" for NaN.
std::string format_duration(double seconds);

/// A ratio with 3 decimals and a p-value with 3 significant digits for the verdict tables; n/a
/// when not finite.
std::string format_ratio(double ratio);
std::string format_p_value(double p);

}  // namespace tcbench
