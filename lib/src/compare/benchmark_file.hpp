#pragma once
/// \file compare/benchmark_file.hpp
/// A Google Benchmark JSON file (`--benchmark_out=F --benchmark_out_format=json`) read as samples:
/// for every benchmark, the per-iteration time of each repetition, in seconds.
///
/// What is read: `context` (kept as JSON, for the report) and every entry of `benchmarks` whose
/// `run_type` is "iteration" (entries without `run_type`, written by old versions, count as
/// iterations), grouped by `run_name` (else `name`) in order of first appearance. Aggregates
/// (`_mean`, `_median`, `_stddev`, `_cv`, big-O) are skipped: the test needs the repetitions
/// themselves, so a file written with `--benchmark_report_aggregates_only=true` has benchmarks
/// without samples (aggregates_only says so). An entry with `error_occurred` keeps its message and
/// contributes no sample. Times are `real_time` or `cpu_time` (TimeMetric) times `time_unit`
/// ("ns", "us", "ms", "s").
///
/// Errors: tcbench::Error "PATH: what is wrong" for an unreadable file, invalid JSON (with the
/// byte offset nlohmann reports), no `benchmarks` array, an entry without a name, a time that is
/// not a finite non-negative number, or an unknown time unit.

#include <cstddef>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace tcbench {

enum class TimeMetric { kRealTime, kCpuTime };

/// "real_time" / "cpu_time".
std::string to_string(TimeMetric metric);
/// Inverse of to_string; throws Error for anything else.
TimeMetric parse_time_metric(const std::string& text);

struct BenchmarkSamples {
  std::string name;
  std::vector<double> seconds;   ///< one per repetition, per iteration
  std::string error;             ///< error_message of a failed entry, else empty
  bool aggregates_only = false;  ///< the file holds aggregates of this benchmark but no repetitions
  /// Registration order (`family_index`, `per_family_instance_index`); -1 when the file has none.
  long family_index = -1;
  long instance_index = -1;
};

struct BenchmarkFile {
  std::string path;
  nlohmann::json context;  ///< the file's `context` object (empty object if absent)
  /// In registration order when every entry carries `family_index` (random interleaving shuffles
  /// the entries), else in order of first appearance.
  std::vector<BenchmarkSamples> benchmarks;
};

/// Parses JSON text; messages name it `source_name`.
BenchmarkFile parse_benchmark_json(const std::string& text, const std::string& source_name,
                                   TimeMetric metric);

/// Reads and parses a file.
BenchmarkFile read_benchmark_file(const std::string& path, TimeMetric metric);

/// One file from several runs of the same benchmarks (e.g. the rounds of an interleaved A/B run):
/// samples concatenated per benchmark in file order, the first file's context, path `name`.
BenchmarkFile merge_benchmark_files(const std::vector<BenchmarkFile>& files, const std::string& name);

/// read_benchmark_file for a file; for a directory, every `*.json` in it (sorted by name) merged.
BenchmarkFile read_benchmark_files(const std::string& path, TimeMetric metric);

}  // namespace tcbench
