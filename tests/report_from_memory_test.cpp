// A sweep hands its results over in memory: each table it hands to the report is the table its file
// holds, and the report made from them is the report made from the directory (write_report(DIR)),
// for a fresh run and for a resumed one, whose kept rows come from results.csv.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <string>
#include <vector>

#include "tcbench/io/file_text.hpp"
#include "tcbench/report/report.hpp"
#include "tcbench/report/report_inputs.hpp"
#include "tcbench/suite/scenario.hpp"
#include "tcbench/suite/suite.hpp"
#include "tcbench/sweep/sweeper.hpp"
#include "test_support.hpp"

namespace tcbench {
namespace {
namespace fs = std::filesystem;

// A grid and minimal-horizon searches (so that horizons.csv has rows of both kinds), certificates with
// different constants, and notes.
const char* kSuite = R"([suite]
name = "in-memory"
steps = 60
convergence_tol = 0.05

[[system]]
name = "orbital"
initial_states = [[0.4, -0.4, 0, 0], [0.2, 0.3, 0, 0]]

[[terminal]]
name = "none"

[[terminal]]
name = "lqr"

[horizons]
list = [5, 10]

[studies]
min_horizon = { n_min = 1, n_max = 12, verify = 1 }

[report]
notes = "notes.md"
)";

constexpr int kMaxNx = 4;

class ReportFromMemory : public ::testing::Test {
 protected:
  ReportFromMemory() {
    (void)dir_.write("notes.md", "Notes of the in-memory test.\n");
    spec_ = parse_suite_file(dir_.write("suite.toml", kSuite));
    all_ = expand(spec_);
  }

  [[nodiscard]] SweepSummary sweep(bool resume) const {
    SweepOptions o;
    o.out_dir = out();
    o.jobs = 2;
    o.resume = resume;
    o.suite_text = kSuite;
    return run_sweep(spec_, all_, o);
  }
  [[nodiscard]] std::string out() const { return dir_ / "out"; }

  // The report of `inputs`, then the one of the directory: the same text.
  void expect_same_report(const ReportInputs& inputs) const {
    ReportOptions o;
    o.plots = false;
    (void)write_report(out(), inputs, o);
    const std::string from_memory = read_file_text(fs::path(out()) / "report.md").value_or("");
    (void)write_report(out(), o);
    const std::string from_files = read_file_text(fs::path(out()) / "report.md").value_or("");
    EXPECT_FALSE(from_memory.empty());
    EXPECT_EQ(from_memory, from_files);
  }

  test::TempDir dir_{"tcbench-report-from-memory"};
  SuiteSpec spec_;
  std::vector<Scenario> all_;
};

std::vector<std::vector<std::string>> result_rows(const std::vector<ResultRecord>& rows) {
  std::vector<std::vector<std::string>> out;
  for (const auto& r : rows) out.push_back(result_fields(r, kMaxNx));
  return out;
}

std::vector<std::vector<std::string>> horizon_rows(const std::vector<HorizonRecord>& rows) {
  std::vector<std::vector<std::string>> out;
  for (const auto& h : rows) out.push_back(horizon_fields(h));
  return out;
}

// Field by field, through each table's own writer: what the files would hold.
void expect_same_inputs(const ReportInputs& memory, const ReportInputs& files) {
  EXPECT_EQ(result_rows(memory.results), result_rows(files.results));
  ASSERT_TRUE(memory.horizon_records && files.horizon_records);
  EXPECT_FALSE(memory.horizon_records->empty());
  EXPECT_EQ(horizon_rows(*memory.horizon_records), horizon_rows(*files.horizon_records));
  ASSERT_TRUE(memory.certificates && files.certificates);
  EXPECT_EQ(certificates_text(*memory.certificates), certificates_text(*files.certificates));
  // Read back, every record has every constant column, as the file has them.
  for (std::size_t i = 0; i < memory.certificates->size() && i < files.certificates->size(); ++i)
    EXPECT_EQ((*memory.certificates)[i].constants.size(), (*files.certificates)[i].constants.size());
  ASSERT_TRUE(memory.quadratic_parts && files.quadratic_parts);
  EXPECT_EQ(memory.quadratic_parts->header, files.quadratic_parts->header);
  EXPECT_EQ(memory.quadratic_parts->rows, files.quadratic_parts->rows);
  EXPECT_EQ(memory.suite_text, files.suite_text);
  ASSERT_TRUE(memory.suite && files.suite);
  EXPECT_EQ(memory.terminal_labels(), files.terminal_labels());
  EXPECT_EQ(memory.notes_text, files.notes_text);
  ASSERT_TRUE(memory.environment && files.environment);
  EXPECT_EQ(nlohmann::json(*memory.environment), nlohmann::json(*files.environment));
  ASSERT_TRUE(memory.shard && files.shard);
  EXPECT_EQ(memory.shard->state, files.shard->state);
  EXPECT_EQ(memory.shard->suite_digest, files.shard->suite_digest);
  EXPECT_EQ(memory.shard->progress.scenarios_finished, files.shard->progress.scenarios_finished);
  EXPECT_EQ(memory.shard->progress.search_groups_finished, files.shard->progress.search_groups_finished);
}

TEST_F(ReportFromMemory, TheSweepsTablesAreItsFilesAndGiveTheirReport) {
  const SweepSummary s = sweep(false);
  ASSERT_FALSE(s.interrupted);
  EXPECT_FALSE(s.report.results.empty());
  expect_same_inputs(s.report, read_report_inputs(out()));
  expect_same_report(s.report);
}

std::vector<std::string> ids(const std::vector<ResultRecord>& rows) {
  std::vector<std::string> out;
  for (const auto& r : rows) out.push_back(r.scenario_id);
  return out;
}

TEST_F(ReportFromMemory, AResumedRunHandsOverTheRowsItKeptInTheFilesOrder) {
  const std::vector<std::string> first = ids(sweep(false).report.results);
  // Keep the header and every other row: the resumed run reads those, runs the rest, and sorts.
  const fs::path results = fs::path(out()) / "results.csv";
  const std::string text = read_file_text(results).value_or("");
  std::string kept;
  std::size_t line = 0;
  for (std::size_t start = 0; start < text.size(); ++line) {
    const std::size_t end = text.find('\n', start) + 1;
    if (line % 2 == 0) kept += text.substr(start, end - start);
    start = end;
  }
  write_file_text(results, kept);
  const SweepSummary s = sweep(true);
  ASSERT_FALSE(s.interrupted);
  EXPECT_GT(s.skipped, 0u);
  EXPECT_GT(s.run, 0u);
  EXPECT_EQ(ids(s.report.results), first);  // sorted as the first run left them
  expect_same_inputs(s.report, read_report_inputs(out()));
  expect_same_report(s.report);
}

}  // namespace
}  // namespace tcbench
