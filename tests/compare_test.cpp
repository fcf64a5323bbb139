// tcbench compare: the benchmark JSON reader, the verdict logic, the settings file, the results.csv
// comparison, the comparison of two output directories, and the CLI's exit codes on the committed
// fixtures (tests/fixtures/compare).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>

#include "compare/benchmark_comparison.hpp"
#include "compare/benchmark_file.hpp"
#include "compare/compare_settings.hpp"
#include "compare/directory_comparison.hpp"
#include "compare/results_comparison.hpp"
#include "stats/mann_whitney.hpp"
#include "stats/sign_test.hpp"
#include "tcbench/error.hpp"
#include "tcbench/io/csv.hpp"
#include "tcbench/suite/suite.hpp"
#include "test_support.hpp"

namespace tcbench {
namespace {

const std::string kFixtures = std::string(TCBENCH_SOURCE_DIR) + "/tests/fixtures/compare/";

// A benchmark file with one benchmark whose repetitions are `samples` (in ns).
BenchmarkFile file_with(const std::string& name, const std::vector<double>& samples) {
  BenchmarkFile f;
  f.path = "test";
  BenchmarkSamples s;
  s.name = name;
  for (double v : samples) s.seconds.push_back(v * 1e-9);
  f.benchmarks.push_back(s);
  return f;
}

std::vector<double> scaled(std::vector<double> v, double factor) {
  for (double& x : v) x *= factor;
  return v;
}

const std::vector<double> kTen = {100, 101, 102, 103, 104, 105, 106, 107, 108, 109};

// ---------------------------------------------------------------------------------------------
// Statistics

TEST(SignTest, KnownBinomialTails) {
  // 9 up, 1 down: 2 (C(10,0) + C(10,1)) / 2^10 = 22 / 1024.
  EXPECT_NEAR(stats::sign_test(9, 1).p_value, 22.0 / 1024.0, 1e-15);
  EXPECT_NEAR(stats::sign_test(1, 9).p_value, 22.0 / 1024.0, 1e-15);
  EXPECT_NEAR(stats::sign_test(0, 4).p_value, 2.0 / 16.0, 1e-15);
  EXPECT_DOUBLE_EQ(stats::sign_test(5, 5).p_value, 1.0);
  EXPECT_DOUBLE_EQ(stats::sign_test(0, 0).p_value, 1.0);
  // 30 of 30 up: 2 / 2^30.
  EXPECT_NEAR(stats::sign_test(30, 0).p_value / (2.0 / std::ldexp(1.0, 30)), 1.0, 1e-9);
}

// ---------------------------------------------------------------------------------------------
// Benchmark files

TEST(BenchmarkFile, ReadsIterationsSkipsAggregatesAndConvertsUnits) {
  const std::string json = R"({
    "context": {"git_commit": "abc"},
    "benchmarks": [
      {"name": "A", "run_name": "A", "run_type": "iteration", "real_time": 2.0, "cpu_time": 1.5, "time_unit": "us"},
      {"name": "B", "run_name": "B", "run_type": "iteration", "real_time": 3.0, "cpu_time": 3.0, "time_unit": "ms"},
      {"name": "A", "run_name": "A", "run_type": "iteration", "real_time": 4.0, "cpu_time": 2.5, "time_unit": "us"},
      {"name": "A_mean", "run_name": "A", "run_type": "aggregate", "aggregate_name": "mean", "real_time": 3.0,
       "cpu_time": 2.0, "time_unit": "us"},
      {"name": "C", "run_name": "C", "run_type": "iteration", "error_occurred": true, "error_message": "boom",
       "real_time": 0, "cpu_time": 0, "time_unit": "ns"}
    ]})";
  const BenchmarkFile cpu = parse_benchmark_json(json, "f.json", TimeMetric::kCpuTime);
  ASSERT_EQ(cpu.benchmarks.size(), 3u);
  EXPECT_EQ(cpu.benchmarks[0].name, "A");
  ASSERT_EQ(cpu.benchmarks[0].seconds.size(), 2u);
  EXPECT_DOUBLE_EQ(cpu.benchmarks[0].seconds[0], 1.5e-6);
  EXPECT_DOUBLE_EQ(cpu.benchmarks[0].seconds[1], 2.5e-6);
  EXPECT_DOUBLE_EQ(cpu.benchmarks[1].seconds[0], 3e-3);
  EXPECT_EQ(cpu.benchmarks[2].error, "boom");
  EXPECT_TRUE(cpu.benchmarks[2].seconds.empty());
  EXPECT_EQ(cpu.context.at("git_commit"), "abc");
  const BenchmarkFile real = parse_benchmark_json(json, "f.json", TimeMetric::kRealTime);
  EXPECT_DOUBLE_EQ(real.benchmarks[0].seconds[1], 4e-6);
}

TEST(BenchmarkFile, RandomInterleavingIsPutBackInRegistrationOrder) {
  const std::string json = R"({"benchmarks": [
      {"name": "B", "family_index": 1, "per_family_instance_index": 0, "cpu_time": 1, "time_unit": "ns"},
      {"name": "A/2", "family_index": 0, "per_family_instance_index": 1, "cpu_time": 1, "time_unit": "ns"},
      {"name": "A/1", "family_index": 0, "per_family_instance_index": 0, "cpu_time": 1, "time_unit": "ns"},
      {"name": "B", "family_index": 1, "per_family_instance_index": 0, "cpu_time": 2, "time_unit": "ns"}]})";
  const BenchmarkFile f = parse_benchmark_json(json, "f.json", TimeMetric::kCpuTime);
  ASSERT_EQ(f.benchmarks.size(), 3u);
  EXPECT_EQ(f.benchmarks[0].name, "A/1");
  EXPECT_EQ(f.benchmarks[1].name, "A/2");
  EXPECT_EQ(f.benchmarks[2].name, "B");
  EXPECT_EQ(f.benchmarks[2].seconds.size(), 2u);
}

TEST(BenchmarkFile, AggregatesOnlyIsMarked) {
  const std::string json = R"({"benchmarks": [
      {"name": "A_median", "run_name": "A", "run_type": "aggregate", "aggregate_name": "median",
       "real_time": 1, "cpu_time": 1, "time_unit": "ns"}]})";
  const BenchmarkFile f = parse_benchmark_json(json, "f.json", TimeMetric::kCpuTime);
  ASSERT_EQ(f.benchmarks.size(), 1u);
  EXPECT_TRUE(f.benchmarks[0].aggregates_only);
  EXPECT_TRUE(f.benchmarks[0].seconds.empty());
}

TEST(BenchmarkFile, MalformedFilesNameTheProblem) {
  auto message = [](const std::string& json) {
    try {
      parse_benchmark_json(json, "bad.json", TimeMetric::kCpuTime);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message("{"), message("{")) << "deterministic";
  EXPECT_EQ(message("{").rfind("bad.json: not valid JSON", 0), 0u) << message("{");
  EXPECT_EQ(message("[]"), "bad.json: not a Google Benchmark JSON file (no top-level object)");
  EXPECT_EQ(message("{\"context\": {}}"),
            "bad.json: not a Google Benchmark JSON file (no 'benchmarks' array)");
  EXPECT_EQ(message(R"({"benchmarks": [{"real_time": 1}]})"), "bad.json: benchmarks[0]: no 'name'");
  EXPECT_NE(
      message(R"({"benchmarks": [{"name": "A", "cpu_time": -1, "time_unit": "ns"}]})").find("non-negative"),
      std::string::npos);
  EXPECT_NE(message(R"({"benchmarks": [{"name": "A", "cpu_time": 1, "time_unit": "ps"}]})")
                .find("unknown time_unit"),
            std::string::npos);
  EXPECT_THROW(read_benchmark_file(kFixtures + "does-not-exist.json", TimeMetric::kCpuTime), Error);
}

TEST(BenchmarkFile, DirectoryOfRoundsIsMerged) {
  const auto dir = std::filesystem::temp_directory_path() / "tcbench-compare-rounds";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "round-002.json")
      << R"({"context": {"n": 2}, "benchmarks": [{"name": "A", "cpu_time": 3, "time_unit": "s"}]})";
  std::ofstream(dir / "round-001.json") << R"({"context": {"n": 1}, "benchmarks": [
      {"name": "A", "cpu_time": 1, "time_unit": "s"}, {"name": "A", "cpu_time": 2, "time_unit": "s"}]})";
  std::ofstream(dir / "notes.txt") << "not a benchmark file";
  const BenchmarkFile merged = read_benchmark_files(dir.string(), TimeMetric::kCpuTime);
  ASSERT_EQ(merged.benchmarks.size(), 1u);
  EXPECT_EQ(merged.benchmarks[0].seconds, (std::vector<double>{1, 2, 3})) << "files in name order";
  EXPECT_EQ(merged.context.at("n"), 1);
  std::filesystem::remove(dir / "round-001.json");
  std::filesystem::remove(dir / "round-002.json");
  EXPECT_THROW(read_benchmark_files(dir.string(), TimeMetric::kCpuTime), Error) << "no .json files";
  std::filesystem::remove_all(dir);
}

// ---------------------------------------------------------------------------------------------
// Verdicts

Verdict verdict_of(const std::vector<double>& base, const std::vector<double>& candidate,
                   const CompareSettings& settings = {}) {
  const BenchmarkComparison c = compare_benchmarks(file_with("B", base), file_with("B", candidate), settings);
  EXPECT_EQ(c.rows.size(), 1u);
  return c.rows.at(0).verdict;
}

TEST(Verdict, ClearSlowdownFailsAndClearSpeedupIsFaster) {
  const BenchmarkComparison slow =
      compare_benchmarks(file_with("B", kTen), file_with("B", scaled(kTen, 1.2)), {});
  ASSERT_EQ(slow.rows.size(), 1u);
  EXPECT_EQ(slow.rows[0].verdict, Verdict::kSlower);
  EXPECT_EQ(slow.failures, 1u);
  EXPECT_NEAR(slow.rows[0].ratio, 1.2, 1e-12);
  // The two samples do not overlap: the exact p is the smallest possible, 2 / C(20, 10).
  EXPECT_NEAR(slow.rows[0].p_value, 2.0 / 184756.0, 1e-15);
  EXPECT_EQ(verdict_of(kTen, scaled(kTen, 0.8)), Verdict::kFaster);
}

TEST(Verdict, SmallSignificantChangeIsSame) {
  // Shifted by 3%: significant (no overlap), but within the 5% threshold.
  EXPECT_EQ(verdict_of(kTen, scaled(kTen, 1.03)), Verdict::kSame);
  CompareSettings strict;
  strict.defaults.threshold = 0.01;
  EXPECT_EQ(verdict_of(kTen, scaled(kTen, 1.03), strict), Verdict::kSlower);
}

TEST(Verdict, LargeButInsignificantChangeIsNoisy) {
  // Median up by ~10%, but the candidate's repetitions scatter from -30% to +60%.
  const std::vector<double> noisy = {70, 80, 95, 100, 108, 112, 125, 135, 145, 160};
  const BenchmarkComparison c = compare_benchmarks(file_with("B", kTen), file_with("B", noisy), {});
  EXPECT_EQ(c.rows[0].verdict, Verdict::kNoisy);
  EXPECT_GE(c.rows[0].p_value, 0.05);
  EXPECT_GT(c.rows[0].ratio, 1.05);
  EXPECT_EQ(c.failures, 0u);
}

TEST(Verdict, TooFewRepetitionsCannotPassSilently) {
  EXPECT_EQ(stats::min_repetitions_for(0.05), 4u);
  EXPECT_EQ(stats::min_repetitions_for(0.01), 5u);
  EXPECT_NEAR(stats::smallest_p_value(3, 3), 0.1, 1e-15);
  EXPECT_NEAR(stats::smallest_p_value(4, 4), 2.0 / 70.0, 1e-15);
  // Even a 3x slowdown cannot be tested from 3 repetitions.
  const BenchmarkComparison c =
      compare_benchmarks(file_with("B", {100, 101, 102}), file_with("B", {300, 301, 302}), {});
  EXPECT_EQ(c.rows[0].verdict, Verdict::kTooFew);
  EXPECT_EQ(c.untestable, 1u);
  EXPECT_EQ(c.failures, 0u);
  EXPECT_NE(c.rows[0].note.find("at least 4"), std::string::npos) << c.rows[0].note;
  // With 4 each, the same slowdown fails.
  EXPECT_EQ(verdict_of({100, 101, 102, 103}, {300, 301, 302, 303}), Verdict::kSlower);
}

TEST(Verdict, ErrorsAndOneSidedBenchmarks) {
  BenchmarkFile base = file_with("A", kTen);
  base.benchmarks.push_back(file_with("Gone", kTen).benchmarks[0]);
  BenchmarkFile candidate = file_with("A", kTen);
  candidate.benchmarks[0].error = "initial solve failed";
  candidate.benchmarks[0].seconds.clear();
  candidate.benchmarks.push_back(file_with("Added", kTen).benchmarks[0]);
  const BenchmarkComparison c = compare_benchmarks(base, candidate, {});
  ASSERT_EQ(c.rows.size(), 3u);
  EXPECT_EQ(c.rows[0].verdict, Verdict::kError);
  EXPECT_EQ(c.rows[1].verdict, Verdict::kOnlyBase);
  EXPECT_EQ(c.rows[2].verdict, Verdict::kOnlyNew);
  EXPECT_EQ(c.untestable, 1u);
  EXPECT_EQ(c.failures, 0u);
}

TEST(Verdict, OverridesApplyPerBenchmark) {
  CompareSettings s;
  s.overrides.push_back({"BM_Sweep*", 0.5, std::nullopt});
  s.overrides.push_back({"BM_*", 0.01, 0.01});
  EXPECT_DOUBLE_EQ(s.rule_for("BM_SweepQuick/1").threshold, 0.5);
  EXPECT_DOUBLE_EQ(s.rule_for("BM_SweepQuick/1").alpha, 0.05)
      << "first match wins, unset fields keep defaults";
  EXPECT_DOUBLE_EQ(s.rule_for("BM_WarmSolve").threshold, 0.01);
  EXPECT_DOUBLE_EQ(s.rule_for("other").threshold, 0.05);
  BenchmarkFile base = file_with("BM_SweepQuick/1", kTen),
                candidate = file_with("BM_SweepQuick/1", scaled(kTen, 1.2));
  EXPECT_EQ(compare_benchmarks(base, candidate, s).rows[0].verdict, Verdict::kSame);
}

TEST(Glob, Matches) {
  EXPECT_TRUE(glob_match("*", ""));
  EXPECT_TRUE(glob_match("BM_*/10", "BM_WarmSolve/orbital/lqr/10"));
  EXPECT_FALSE(glob_match("BM_*/10", "BM_WarmSolve/orbital/lqr/100"));
  EXPECT_TRUE(glob_match("a?c", "abc"));
  EXPECT_FALSE(glob_match("a?c", "ac"));
  EXPECT_TRUE(glob_match("*a*b*", "xxaxxbxx"));
  EXPECT_FALSE(glob_match("abc", "abcd"));
}

TEST(DurationFormat, PicksUnits) {
  EXPECT_EQ(format_duration(812e-9), "812 ns");
  EXPECT_EQ(format_duration(1.74e-3), "1.74 ms");
  EXPECT_EQ(format_duration(12.34), "12.3 s");
  EXPECT_EQ(format_duration(std::nan("")), "n/a");
}

// ---------------------------------------------------------------------------------------------
// Settings file

TEST(CompareSettingsFile, ParsesEveryKey) {
  const CompareSettings s = parse_compare_settings(R"(
threshold = 0.1
alpha = 0.01
metric = "real_time"
[results]
rtol = 1e-3
atol = 0.0
gate_timings = false
[[override]]
pattern = "BM_Sweep*"
threshold = 0.2
)",
                                                   "gate.toml");
  EXPECT_DOUBLE_EQ(s.defaults.threshold, 0.1);
  EXPECT_DOUBLE_EQ(s.defaults.alpha, 0.01);
  EXPECT_EQ(s.metric, TimeMetric::kRealTime);
  EXPECT_DOUBLE_EQ(s.rtol, 1e-3);
  EXPECT_DOUBLE_EQ(s.atol, 0.0);
  EXPECT_FALSE(s.gate_timings);
  ASSERT_EQ(s.overrides.size(), 1u);
  EXPECT_DOUBLE_EQ(s.rule_for("BM_SweepQuick").threshold, 0.2);
  EXPECT_DOUBLE_EQ(s.rule_for("BM_SweepQuick").alpha, 0.01);
}

TEST(CompareSettingsFile, MistakesNameFileLineAndColumn) {
  auto message = [](const std::string& text) {
    try {
      parse_compare_settings(text, "gate.toml");
    } catch (const TomlError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message("treshold = 0.1"),
            "gate.toml:1:1: unknown key 'treshold' at the top level (did you mean 'threshold'?)");
  EXPECT_EQ(message("\nthreshold = -0.1"),
            "gate.toml:2:13: 'threshold' = -0.1 must lie in [0, 10) (a relative slowdown, 0.05 = 5%)");
  EXPECT_EQ(message("alpha = 1.5"), "gate.toml:1:9: 'alpha' = 1.5 must lie in (0, 1)");
  EXPECT_EQ(message("alpha = \"x\""), "gate.toml:1:9: 'alpha' must be a number, got string");
  EXPECT_EQ(message("threshold = nan"), "gate.toml:1:13: 'threshold' must be finite, got nan");
  EXPECT_EQ(message("metric = \"wall\""),
            "gate.toml:1:10: unknown time metric 'wall' (expected real_time or cpu_time)");
  EXPECT_EQ(message("[results]\nrtol = -1"), "gate.toml:2:8: 'results.rtol' = -1 must not be negative");
  EXPECT_EQ(message("[[override]]\nthreshold = 0.1"),
            "gate.toml:1:1: missing required key 'pattern' in [override[0]]");
  EXPECT_EQ(message("[results]\ngate_timings = 1"),
            "gate.toml:2:16: 'results.gate_timings' must be a boolean (true or false), got integer");
  EXPECT_EQ(message("[[override]]\npattern = \"A\""),
            "gate.toml:1:1: 'override[0]' sets neither 'threshold' nor 'alpha'");
  EXPECT_EQ(message("threshold = ").rfind("gate.toml:1:", 0), 0u) << message("threshold = ");
  EXPECT_THROW(read_compare_settings(kFixtures + "missing.toml"), TomlError);
}

// ---------------------------------------------------------------------------------------------
// results.csv

TEST(FieldsAgree, ToleranceTextAndSpecialValues) {
  EXPECT_TRUE(fields_agree("converged", "converged", 0, 0));
  EXPECT_FALSE(fields_agree("converged", "diverged", 1, 1));
  EXPECT_TRUE(fields_agree("1", "1.0000001", 1e-6, 0));
  EXPECT_FALSE(fields_agree("1", "1.00001", 1e-6, 0));
  EXPECT_TRUE(fields_agree("0", "1e-10", 0, 1e-9));
  EXPECT_TRUE(fields_agree("nan", "nan", 0, 0));
  EXPECT_FALSE(fields_agree("nan", "1", 1, 1));
  EXPECT_FALSE(fields_agree("inf", "1e308", 1, 1));
  EXPECT_FALSE(fields_agree("", "0", 1, 1)) << "not available is not zero";
}

TEST(ResultsComparison, IdenticalFilesAgree) {
  const CsvTable base = read_csv_file(kFixtures + "results_base.csv");
  const ResultsComparison c = compare_results(base, base, {});
  EXPECT_EQ(c.rows_compared, base.rows.size());
  EXPECT_TRUE(c.differences.empty());
  EXPECT_EQ(c.timing_failures, 0u);
  EXPECT_FALSE(c.timings.empty());
  for (const auto& t : c.timings) EXPECT_EQ(t.verdict, Verdict::kSame) << t.column;
}

TEST(ResultsComparison, ChangedResultIsReportedWithItsRow) {
  const CsvTable base = read_csv_file(kFixtures + "results_base.csv");
  const CsvTable changed = read_csv_file(kFixtures + "results_changed.csv");
  const ResultsComparison c = compare_results(base, changed, {});
  ASSERT_EQ(c.differences.size(), 1u);
  EXPECT_EQ(c.differences[0].column, "closed_loop_cost");
  EXPECT_EQ(c.differences[0].scenario_id, base.rows[2][base.require_column("scenario_id")]);
  EXPECT_EQ(c.differences[0].where,
            kFixtures + "results_base.csv:4 vs " + kFixtures + "results_changed.csv:4");
  EXPECT_EQ(c.timing_failures, 0u);
  // A loose enough tolerance accepts the 0.1% change.
  CompareSettings loose;
  loose.rtol = 1e-2;
  EXPECT_TRUE(compare_results(base, changed, loose).differences.empty());
}

TEST(ResultsComparison, SlowerTimingsAreCaughtByRatio) {
  const CsvTable base = read_csv_file(kFixtures + "results_base.csv");
  const CsvTable slower = read_csv_file(kFixtures + "results_slower.csv");
  const ResultsComparison c = compare_results(base, slower, {});
  EXPECT_TRUE(c.differences.empty()) << "timings are not results";
  ASSERT_FALSE(c.timings.empty());
  for (const auto& t : c.timings) {
    EXPECT_EQ(t.verdict, Verdict::kSlower) << t.column;
    EXPECT_NEAR(t.median_ratio, 1.3, 1e-9) << t.column;
    EXPECT_NEAR(t.p_value, 2.0 / std::ldexp(1.0, static_cast<int>(t.pairs)), 1e-12) << t.column;
  }
  EXPECT_EQ(c.timing_failures, c.timings.size());
}

TEST(ResultsComparison, MissingRowsAndColumnsAreDifferences) {
  const CsvTable base = read_csv_string("scenario_id,cost,time_s\na,1,0.1\nb,2,0.2\n", "base.csv");
  const CsvTable candidate = read_csv_string("scenario_id,cost,extra\na,1,x\nc,3,y\n", "new.csv");
  const ResultsComparison c = compare_results(base, candidate, {});
  // Column 'extra' only in new, row b only in base, row c only in new; time_s is a timing column
  // missing from new, which is not a result difference.
  ASSERT_EQ(c.differences.size(), 3u);
  EXPECT_EQ(c.differences[0].column, "extra");
  EXPECT_EQ(c.differences[1].scenario_id, "b");
  EXPECT_EQ(c.differences[1].where, "base.csv:3");
  EXPECT_EQ(c.differences[2].scenario_id, "c");
  EXPECT_EQ(c.differences[2].where, "new.csv:3");
  EXPECT_THROW(compare_results(read_csv_string("scenario_id\na\na\n", "dup.csv"), base, {}), Error);
  EXPECT_THROW(compare_results(read_csv_string("id\na\n", "noid.csv"), base, {}), Error);
}

// Runs of one suite on two back ends: the ids differ (they hash the back end), so rows pair by the
// scenario's other columns, and neither the id nor the back end is a difference.
TEST(ResultsComparison, FilesOfDifferentBackEndsPairByScenarioContent) {
  const std::string header =
      "scenario_id,system,terminal,solver_profile,backend,horizon,x0_index,cost,time_s\n";
  const CsvTable base = read_csv_string(header +
                                            "a1,orbital,lqr,default,ipopt,10,0,5,0.1\n"
                                            "a2,orbital,lqr,default,ipopt,10,1,6,0.1\n",
                                        "base.csv");
  const CsvTable candidate = read_csv_string(header +
                                                 "b2,orbital,lqr,default,riccati,10,1,6.000001,0.01\n"
                                                 "b1,orbital,lqr,default,riccati,10,0,5.1,0.01\n",
                                             "new.csv");
  const ResultsComparison c = compare_results(base, candidate, {});
  EXPECT_EQ(c.rows_compared, 2u);
  EXPECT_EQ(c.base_backends, "ipopt");
  EXPECT_EQ(c.new_backends, "riccati");
  ASSERT_EQ(c.differences.size(), 1u);
  EXPECT_EQ(c.differences[0].scenario_id, "orbital/lqr/default/10/0");
  EXPECT_EQ(c.differences[0].column, "cost");
  EXPECT_NE(
      render_results_comparison(c, {}).find("rows paired by system/terminal/solver_profile/horizon/x0_index"),
      std::string::npos);
  // A file without the column (an older tcbench) ran on Ipopt: against it, the same pairing.
  const CsvTable old = read_csv_string(
      "scenario_id,system,terminal,solver_profile,horizon,x0_index,cost\n"
      "a1,orbital,lqr,default,10,0,5.1\na2,orbital,lqr,default,10,1,6\n",
      "old.csv");
  const ResultsComparison o = compare_results(old, candidate, {});
  EXPECT_EQ(o.rows_compared, 2u);
  EXPECT_TRUE(o.differences.empty());
  // The same back ends: ids pair as before, and a changed back end of one row would be a difference.
  EXPECT_EQ(compare_results(base, base, {}).key_columns, std::vector<std::string>{"scenario_id"});
}

// ---------------------------------------------------------------------------------------------
// The CLI on the fixtures: the exit codes CI relies on.

int compare_exit(const std::string& base, const std::string& candidate, const std::string& flags = "") {
  return test::run_command(test::tcbench_binary() + " compare " + kFixtures + base + " " + kFixtures +
                           candidate + " " + flags)
      .exit_code;
}

// Two output directories of hand-written tables: `files` maps FILE to its text in both, `changed` FILE to
// its text in the candidate only (empty text: the file is absent there).
DirectoryComparison compare_dirs(const std::map<std::string, std::string>& files,
                                 const std::map<std::string, std::string>& changed) {
  const test::TempDir dir("tcbench-compare-dirs");
  std::filesystem::create_directories(dir / "a");
  std::filesystem::create_directories(dir / "b");
  for (const auto& [name, text] : files) {
    std::ofstream(dir / ("a/" + name)) << text;
    const auto c = changed.find(name);
    if (c == changed.end() || !c->second.empty())
      std::ofstream(dir / ("b/" + name)) << (c == changed.end() ? text : c->second);
  }
  CompareSettings exact;
  exact.rtol = exact.atol = 0.0;
  return compare_directories(dir / "a", dir / "b", exact);
}

const std::map<std::string, std::string> kOutput = {
    {"results.csv", "scenario_id,status,closed_loop_cost,scenario_wall_s\na1,converged,1.5,0.2\n"},
    {"horizons.csv",
     "system,terminal,solver_profile,x0_index,goal,method,min_horizon\norbital,lqr,default,0,converges,grid,"
     "5\n"},
    {"certificates.csv",
     "system,terminal,strategy,gamma,horizon_a,error,offline_time_s\norbital,lqr,lqr,2.5,,,0.01\n"},
};

TEST(DirectoryComparison, EqualDirectoriesAgreeWhateverTheirTimings) {
  EXPECT_EQ(compare_dirs(kOutput, {}).difference_count(), 0u);
  const auto c = compare_dirs(
      kOutput,
      {{"results.csv", "scenario_id,status,closed_loop_cost,scenario_wall_s\na1,converged,1.5,900\n"},
       {"certificates.csv",
        "system,terminal,strategy,gamma,horizon_a,error,offline_time_s\norbital,lqr,lqr,2.5,,,77\n"}});
  EXPECT_EQ(c.difference_count(), 0u);
  EXPECT_EQ(c.tables.size(), 2u);
}

TEST(DirectoryComparison, ACertificateColumnOneFileLacksIsEmptyThere) {
  // A shard that trained nothing with horizon_a has no such column.
  const std::string without =
      "system,terminal,strategy,gamma,error,offline_time_s\norbital,lqr,lqr,2.5,,0.01\n";
  EXPECT_EQ(compare_dirs(kOutput, {{"certificates.csv", without}}).difference_count(), 0u);
  // ... but a value where the other has none is a difference.
  const auto c = compare_dirs(
      kOutput,
      {{"certificates.csv",
        "system,terminal,strategy,gamma,horizon_a,error,offline_time_s\norbital,lqr,lqr,2.5,7,,0.01\n"}});
  ASSERT_EQ(c.difference_count(), 1u);
  EXPECT_EQ(c.tables[1].differences[0].column, "horizon_a");
  EXPECT_EQ(c.tables[1].differences[0].scenario_id, "orbital/lqr");
}

TEST(DirectoryComparison, ChangedValuesMissingRowsColumnsAndFilesAreDifferences) {
  const auto value = compare_dirs(kOutput, {{"horizons.csv",
                                             "system,terminal,solver_profile,x0_index,goal,method,min_"
                                             "horizon\norbital,lqr,default,0,converges,grid,6\n"}});
  ASSERT_EQ(value.difference_count(), 1u);
  EXPECT_EQ(value.tables[0].differences[0].column, "min_horizon");
  EXPECT_EQ(value.tables[0].differences[0].base_value, "5");
  EXPECT_EQ(value.tables[0].differences[0].new_value, "6");
  const auto column = compare_dirs(
      kOutput,
      {{"horizons.csv",
        "system,terminal,solver_profile,x0_index,goal,method\norbital,lqr,default,0,converges,grid\n"}});
  EXPECT_EQ(column.difference_count(), 1u);
  const auto row = compare_dirs(
      kOutput, {{"horizons.csv", "system,terminal,solver_profile,x0_index,goal,method,min_horizon\n"}});
  EXPECT_EQ(row.difference_count(), 1u);
  const auto file = compare_dirs(kOutput, {{"certificates.csv", ""}});
  ASSERT_EQ(file.difference_count(), 1u);
  EXPECT_EQ(file.tables[1].differences[0].base_value, "(file)");
  const auto result = compare_dirs(
      kOutput,
      {{"results.csv", "scenario_id,status,closed_loop_cost,scenario_wall_s\na1,converged,1.5000001,0.2\n"}});
  EXPECT_EQ(result.difference_count(), 1u) << "exact: the tolerance is the caller's";
}

// A column of today's schema that only the new directory has (the base was written before it existed,
// e.g. results.csv's `slow`) says nothing the base could contradict: named, not a difference. A column
// the base lacks that no schema declares, or one the new file lost, still is one.
TEST(DirectoryComparison, AColumnAddedAfterTheBaseWasWrittenIsNamedNotADifference) {
  const auto added = compare_dirs(
      kOutput,
      {{"results.csv",
        "scenario_id,status,closed_loop_cost,slow,more_steps,scenario_wall_s\na1,converged,1.5,true,4,"
        "0.2\n"},
       {"horizons.csv",
        "system,terminal,solver_profile,x0_index,goal,method,min_horizon,steps_limited\norbital,lqr,default,"
        "0,"
        "converges,grid,5,true\n"}});
  EXPECT_EQ(added.difference_count(), 0u);
  EXPECT_EQ(added.results.added_columns, (std::vector<std::string>{"slow", "more_steps"}));
  EXPECT_EQ(added.tables[0].added_columns, (std::vector<std::string>{"steps_limited"}));
  const std::string text = render_directory_comparison(added, CompareSettings{}, 10);
  EXPECT_NE(text.find("added to results.csv after the base was written (not compared): slow, more_steps"),
            std::string::npos)
      << text;
  // certificates.csv: its new fixed columns and the constants every certificate gets are declared; a
  // strategy's own constant that only the new file has is still compared (as empty in the base).
  const auto certificate = compare_dirs(
      kOutput, {{"certificates.csv",
                 "system,terminal,strategy,bound,horizon_audit,gamma,horizon_a,value_ratio_max,error,"
                 "offline_time_s\norbital,lqr,lqr,seed,failed,2.5,,28.6,,0.01\n"}});
  EXPECT_EQ(certificate.difference_count(), 0u);
  EXPECT_EQ(certificate.tables[1].added_columns,
            (std::vector<std::string>{"bound", "horizon_audit", "value_ratio_max"}));
  EXPECT_EQ(compare_dirs(kOutput, {{"certificates.csv",
                                    "system,terminal,strategy,gamma,horizon_a,c_own,error,offline_time_s\n"
                                    "orbital,lqr,lqr,2.5,,0.3,,0.01\n"}})
                .difference_count(),
            1u);
  const auto unknown = compare_dirs(
      kOutput, {{"results.csv",
                 "scenario_id,status,closed_loop_cost,sloww,scenario_wall_s\na1,converged,1.5,true,0.2\n"}});
  EXPECT_EQ(unknown.difference_count(), 1u);
  // The base has `slow`, the new file lost it.
  const std::map<std::string, std::string> with_slow = {
      {"results.csv", "scenario_id,status,slow\na1,not_converged,true\n"}};
  EXPECT_EQ(
      compare_dirs(with_slow, {{"results.csv", "scenario_id,status\na1,not_converged\n"}}).difference_count(),
      1u);
}

TEST(CompareCli, ExitCodesOnFixtures) {
  EXPECT_EQ(compare_exit("base.json", "base.json"), 0);
  EXPECT_EQ(compare_exit("base.json", "same.json"), 0) << "identical distributions pass";
  EXPECT_EQ(compare_exit("base.json", "slower.json"), 1) << "a 20% slowdown fails";
  EXPECT_EQ(compare_exit("base.json", "slower.json", "--threshold 0.25"), 0)
      << "unless the threshold allows it";
  EXPECT_EQ(compare_exit("base.json", "noisy.json"), 0) << "a noisy pair is not flagged";
  EXPECT_EQ(compare_exit("base.json", "few.json"), 2) << "too few repetitions is not a pass";
  EXPECT_EQ(compare_exit("results_base.csv", "results_base.csv"), 0);
  EXPECT_EQ(compare_exit("results_base.csv", "results_changed.csv"), 1);
  EXPECT_EQ(compare_exit("results_base.csv", "results_slower.csv"), 1);
  EXPECT_EQ(compare_exit("results_base.csv", "results_slower.csv", "--no-timing-gate"), 0);
  EXPECT_EQ(compare_exit("base.json", "results_base.csv"), 2) << "different kinds";
  EXPECT_EQ(compare_exit("base.json", "missing.json"), 2);
  EXPECT_EQ(compare_exit("base.json", "same.json", "--alpha 2"), 2);
  EXPECT_EQ(compare_exit("base.json", "same.json", "--metric wall"), 2);
}

TEST(CompareCli, PrintsAMarkdownTableAndNamesTheVerdicts) {
  const auto r = test::run_command(test::tcbench_binary() + " compare " + kFixtures + "base.json " +
                                   kFixtures + "slower.json");
  EXPECT_NE(r.out.find("**FAIL**"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("| `BM_WarmSolve/orbital/lqr/10` |"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("**slower**"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("| same"), std::string::npos) << r.out;
  const auto few = test::run_command(
      test::tcbench_binary() + " compare " + kFixtures + "base.json " + kFixtures + "few.json", true);
  EXPECT_NE(few.out.find("could not be tested"), std::string::npos) << few.out;
  EXPECT_NE(few.out.find("`--benchmark_repetitions=N`, N >= 4"), std::string::npos) << few.out;
}

TEST(CompareCli, SettingsFileOverridesThreshold) {
  const auto dir = std::filesystem::temp_directory_path() / "tcbench-compare-test";
  std::filesystem::create_directories(dir);
  const auto config = (dir / "gate.toml").string();
  std::ofstream(config) << "[[override]]\npattern = \"BM_WarmSolve/*\"\nthreshold = 0.3\n";
  EXPECT_EQ(compare_exit("base.json", "slower.json", "--config " + config), 0);
  std::ofstream(config) << "threshold = -1\n";
  const auto r = test::run_command(test::tcbench_binary() + " compare " + kFixtures + "base.json " +
                                       kFixtures + "slower.json --config " + config,
                                   true);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.out.find(config + ":1:13:"), std::string::npos) << r.out;
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace tcbench
