// tcbench compare BASE NEW: the CI gate. Two Google Benchmark JSON files -> per-benchmark median ratio,
// Mann-Whitney p and verdict; two results.csv files -> result columns to tolerance, timing columns by
// ratio; two output directories -> results.csv, horizons.csv and certificates.csv, timings aside (exact
// by default). Prints Markdown; exit 1 on a significant slowdown over the threshold or on changed
// results, 2 when benchmarks could not be tested (too few repetitions) or on bad input.
#include <fmt/format.h>

#include <cctype>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>

#include "cli_common.hpp"
#include "compare/benchmark_comparison.hpp"
#include "compare/compare_settings.hpp"
#include "compare/directory_comparison.hpp"
#include "compare/results_comparison.hpp"
#include "tcbench/error.hpp"
#include "tcbench/io/csv.hpp"
#include "tcbench/io/file_text.hpp"

namespace tcbench::cli {
namespace {

enum class FileKind { kBenchmarkJson, kResultsCsv };

struct CompareArgs {
  std::string base, candidate, config, metric, out;
  std::optional<double> threshold, alpha, rtol, atol;
  std::size_t max_differences = 50;
  bool no_timing_gate = false;
};

// An output directory of `tcbench run` or `merge` (a directory of benchmark JSON files has none).
bool is_output_directory(const std::string& path) {
  return std::filesystem::is_directory(path) &&
         std::filesystem::exists(std::filesystem::path(path) / "results.csv");
}

// Defaults (for output directories: exact, since merged shards must equal one run bit for bit), then
// --config, then the flags.
CompareSettings settings_of(const CompareArgs& a, bool directories) {
  CompareSettings settings;
  if (directories) settings.rtol = settings.atol = 0.0;
  if (!a.config.empty()) settings = read_compare_settings(a.config, settings);
  if (a.threshold) {
    if (!(*a.threshold >= 0.0 && *a.threshold < 10.0)) throw UsageError("--threshold must lie in [0, 10)");
    settings.defaults.threshold = *a.threshold;
  }
  if (a.alpha) {
    if (!(*a.alpha > 0.0 && *a.alpha < 1.0)) throw UsageError("--alpha must lie in (0, 1)");
    settings.defaults.alpha = *a.alpha;
  }
  if (!a.metric.empty()) {
    try {
      settings.metric = parse_time_metric(a.metric);
    } catch (const Error& e) {
      throw UsageError(fmt::format("--metric: {}", e.what()));
    }
  }
  if (a.rtol) {
    if (!(*a.rtol >= 0.0)) throw UsageError("--rtol must not be negative");
    settings.rtol = *a.rtol;
  }
  if (a.atol) {
    if (!(*a.atol >= 0.0)) throw UsageError("--atol must not be negative");
    settings.atol = *a.atol;
  }
  if (a.no_timing_gate) settings.gate_timings = false;
  return settings;
}

std::string read_text(const std::string& path) {
  auto text = read_file_text(path);
  if (!text) throw UsageError(fmt::format("{}: cannot read file", path));
  return std::move(*text);
}

// JSON when the first non-blank byte opens an object; a results.csv starts with its header.
FileKind kind_of(const std::string& text) {
  for (const char c : text) {
    if (std::isspace(static_cast<unsigned char>(c)) != 0) continue;
    return c == '{' ? FileKind::kBenchmarkJson : FileKind::kResultsCsv;
  }
  return FileKind::kResultsCsv;  // empty: the CSV reader names the problem
}

std::string context_line(const char* side, const BenchmarkFile& f) {
  auto field = [&](const char* key) {
    const auto it = f.context.find(key);
    return it != f.context.end() && it->is_string() ? it->get<std::string>() : std::string("?");
  };
  std::string commit = field("git_commit");
  if (commit.size() > 12) commit.resize(12);
  return fmt::format("* {}: `{}` (commit {}, {} build, {}, {})\n", side, f.path, commit, field("build_type"),
                     field("cpu_model"), field("date"));
}

// What a comparison prints and returns.
struct Outcome {
  std::string markdown;
  int status = kExitOk;
  std::string untested_message;  ///< benchmarks that could not be tested (exit 2)
};

Outcome compare_output_directories(const CompareArgs& a, const CompareSettings& settings) {
  const DirectoryComparison c = compare_directories(a.base, a.candidate, settings);
  return {fmt::format("## tcbench compare: output directories\n\n* base: `{}`\n* new: `{}`\n\n", a.base,
                      a.candidate) +
              render_directory_comparison(c, settings, a.max_differences),
          c.difference_count() > 0 ? kExitFailure : kExitOk,
          {}};
}

Outcome compare_files(const CompareArgs& a, const CompareSettings& settings) {
  // A directory stands for the JSON files of several runs (tools/bench-compare.sh --against).
  const bool base_dir = std::filesystem::is_directory(a.base);
  const bool new_dir = std::filesystem::is_directory(a.candidate);
  const std::string base_text = base_dir ? "{" : read_text(a.base);
  const std::string new_text = new_dir ? "{" : read_text(a.candidate);
  const FileKind kind = kind_of(base_text);
  if (kind != kind_of(new_text)) {
    throw UsageError(fmt::format("{} and {} are not of the same kind (benchmark JSON vs results.csv)", a.base,
                                 a.candidate));
  }
  Outcome o;
  if (kind == FileKind::kBenchmarkJson) {
    const BenchmarkFile base = base_dir ? read_benchmark_files(a.base, settings.metric)
                                        : parse_benchmark_json(base_text, a.base, settings.metric);
    const BenchmarkFile candidate = new_dir ? read_benchmark_files(a.candidate, settings.metric)
                                            : parse_benchmark_json(new_text, a.candidate, settings.metric);
    const BenchmarkComparison c = compare_benchmarks(base, candidate, settings);
    o.markdown = "## tcbench compare: benchmarks\n\n" + context_line("base", base) +
                 context_line("new", candidate) + "\n" + render_benchmark_comparison(c, settings);
    if (c.failures > 0) {
      o.status = kExitFailure;
    } else if (c.untestable > 0) {
      o.status = kExitUsage;
      o.untested_message = fmt::format(
          "{} of {} benchmarks could not be tested (too few repetitions or errors; see the notes above): the "
          "gate neither passes nor fails",
          c.untestable, c.rows.size());
    }
    return o;
  }
  const CsvTable base = read_csv_string(base_text, a.base);
  const CsvTable candidate = read_csv_string(new_text, a.candidate);
  const ResultsComparison c = compare_results(base, candidate, settings);
  o.markdown =
      fmt::format("## tcbench compare: results\n\n* base: `{}`\n* new: `{}`\n\n", a.base, a.candidate) +
      render_results_comparison(c, settings, a.max_differences);
  if (!c.differences.empty() || (c.timing_failures > 0 && settings.gate_timings)) o.status = kExitFailure;
  return o;
}

}  // namespace

Runner add_compare_command(CLI::App& app) {
  auto a = std::make_shared<CompareArgs>();
  auto* cmd =
      app.add_subcommand("compare",
                         "Compare two Google Benchmark JSON files (the performance gate), two results.csv "
                         "files or two output directories");
  cmd->add_option("base", a->base,
                  "Baseline: benchmark JSON (or a directory of them), results.csv, or an output directory")
      ->required();
  cmd->add_option("new", a->candidate, "Candidate of the same kind")->required();
  cmd->add_option("--config", a->config,
                  "TOML file with threshold, alpha, metric, [results] and [[override]]");
  cmd->add_option("--threshold", a->threshold,
                  "Relative median slowdown that may fail the gate (default 0.05)");
  cmd->add_option("--alpha", a->alpha, "Significance level of the test (default 0.05)");
  cmd->add_option("--metric", a->metric, "Benchmark time: cpu_time (default) or real_time");
  cmd->add_option("--rtol", a->rtol,
                  "Relative tolerance for result columns (default 1e-6 for results.csv, 0 for directories)");
  cmd->add_option("--atol", a->atol,
                  "Absolute tolerance for result columns (default 1e-9 for results.csv, 0 for directories)");
  cmd->add_option("--max-differences", a->max_differences, "Differing fields listed at most (default 50)");
  cmd->add_option("--out", a->out, "Also write the Markdown to this file");
  cmd->add_flag(
      "--no-timing-gate", a->no_timing_gate,
      "results.csv: report the timing columns but fail only on changed results (e.g. across machines)");
  return [a] {
    const bool base_out = is_output_directory(a->base), new_out = is_output_directory(a->candidate);
    if (base_out != new_out) {
      const std::string& other = base_out ? a->candidate : a->base;
      if (!std::filesystem::exists(other))
        throw UsageError(fmt::format("{}: no such file or directory", other));
      throw UsageError(
          fmt::format("{} and {} are not of the same kind ({} is an output directory, the other not)",
                      a->base, a->candidate, base_out ? a->base : a->candidate));
    }
    const CompareSettings settings = settings_of(*a, base_out);
    const Outcome o = base_out ? compare_output_directories(*a, settings) : compare_files(*a, settings);
    fmt::print("{}", o.markdown);
    std::fflush(stdout);
    if (!a->out.empty()) {
      std::ofstream out(a->out, std::ios::binary);
      out << o.markdown;
      if (!out) throw UsageError(fmt::format("{}: cannot write file", a->out));
    }
    if (!o.untested_message.empty()) fmt::print(stderr, "{}: {}\n", program_name(), o.untested_message);
    return o.status;
  };
}

}  // namespace tcbench::cli
