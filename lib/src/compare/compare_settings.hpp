#pragma once
/// \file compare/compare_settings.hpp
/// The knobs of `tcbench compare`: the slowdown threshold and significance level of the gate (with
/// per-benchmark overrides), the time metric read from benchmark files, and the tolerance for the
/// non-timing columns of results.csv. They come from defaults, an optional TOML file
/// (docs/benchmarking.md) and the command line, in that order of increasing precedence.
///
/// The file:
///   threshold = 0.05          # fail only for a median slowdown above 5% ...
///   alpha = 0.05              # ... that is significant at this level (Mann-Whitney U)
///   metric = "cpu_time"       # or "real_time"
///   [results]
///   rtol = 1e-6               # non-timing numbers agree when |a - b| <= atol + rtol max(|a|, |b|)
///   atol = 1e-9
///   gate_timings = true       # false: timing columns are reported, only changed results fail
///   [[override]]              # any number; the first whose pattern matches a name wins
///   pattern = "BM_Sweep*"     # glob: * any run of characters, ? one character
///   threshold = 0.15          # and/or alpha
/// Every mistake is a TomlError "FILE:LINE:COL: message" (unknown keys, wrong types, thresholds
/// outside [0, 10), alpha outside (0, 1), negative tolerances, an override without a pattern or
/// without a setting).

#include <optional>
#include <string>
#include <vector>

#include "compare/benchmark_file.hpp"
#include "tcbench/io/toml_error.hpp"

namespace tcbench {

/// The gate for one benchmark (or timing column).
struct GateRule {
  double threshold = 0.05;  ///< relative slowdown of the median that may fail the gate
  double alpha = 0.05;      ///< significance level of the test
};

struct GateOverride {
  std::string pattern;
  std::optional<double> threshold;
  std::optional<double> alpha;
};

struct CompareSettings {
  GateRule defaults;
  TimeMetric metric = TimeMetric::kCpuTime;
  double rtol = 1e-6;
  double atol = 1e-9;
  /// results.csv: whether a slower timing column fails the comparison (false: reported only, e.g. for
  /// files from different machines).
  bool gate_timings = true;
  std::vector<GateOverride> overrides;

  /// The rule for `name`: the defaults, with the fields set by the first matching override.
  [[nodiscard]] GateRule rule_for(const std::string& name) const;
};

/// Glob match of the whole name: `*` matches any run of characters (including none), `?` one.
bool glob_match(const std::string& pattern, const std::string& name);

/// Reads the TOML file on top of `base` (fields the file does not set keep base's values).
CompareSettings read_compare_settings(const std::string& path, CompareSettings base = {});
/// As read_compare_settings, from text; messages name it `source_name`.
CompareSettings parse_compare_settings(const std::string& text, const std::string& source_name,
                                       CompareSettings base = {});

}  // namespace tcbench
