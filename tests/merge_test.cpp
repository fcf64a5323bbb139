// `tcbench merge` of any shards of one suite and `tcbench compare` of two output directories, through
// the binary (docs/distributed.md, "What merge checks"): shards that trained different strategies (so
// their certificates.csv have other columns) merge to the unsharded run; every problem with the inputs
// (a shard missing, given twice, of another count or suite, incomplete, written by an older tcbench, in
// use) is one line and exit 2 and creates nothing; --allow-partial merges what is there and the report
// says what is missing; compare tells equal directories from different ones, timings aside.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>

#include "tcbench/io/csv.hpp"
#include "tcbench/io/directory_lock.hpp"
#include "tcbench/io/file_text.hpp"
#include "tcbench/suite/scenario.hpp"
#include "tcbench/suite/suite.hpp"
#include "tcbench/sweep/searches.hpp"
#include "tcbench/sweep/shard_plan.hpp"
#include "tcbench/sweep/shard_record.hpp"
#include "test_support.hpp"

namespace tcbench {
namespace {
namespace fs = std::filesystem;
using test::run_command;
using test::tcbench_binary;

// Three strategies with certificates of different constants on one system, few steps, two horizons and
// a short search: each of 4 shards trains only what its scenarios and searches need.
const std::string kSuite = R"([suite]
name = "merge-test"
steps = 40
convergence_tol = 0.2

[[system]]
name = "orbital"
initial_states = [[0.4, -0.4, 0, 0], [0.2, 0.3, 0, 0]]

[[terminal]]
name = "none"

[[terminal]]
name = "lqr"

[[terminal]]
name = "lqr-tail"
options = { tail = 14, samples = 200, check_samples = 200 }

[horizons]
list = [5, 10]

[studies]
min_horizon = { n_min = 1, n_max = 10, verify = 1 }
)";

std::string text_of(const fs::path& path) { return read_file_text(path).value_or("(unreadable)"); }

// A CSV file without its timing columns (names ending in _s), rows in file order.
std::string without_timings(const fs::path& path) {
  const CsvTable t = read_csv_file(path.string());
  std::vector<std::size_t> keep;
  for (std::size_t c = 0; c < t.header.size(); ++c) {
    if (!t.header[c].ends_with("_s")) keep.push_back(c);
  }
  std::string out;
  const auto line = [&](const std::vector<std::string>& row) {
    std::vector<std::string> fields;
    for (const auto c : keep) fields.push_back(row[c]);
    out += csv_line(fields);
  };
  line(t.header);
  for (const auto& row : t.rows) line(row);
  return out;
}

// Rewrites field `column` of the first row whose `key_column` is `key` in DIR/FILE.
void set_field(const fs::path& file, const std::string& key_column, const std::string& key,
               const std::string& column, const std::string& value) {
  CsvTable t = read_csv_file(file.string());
  const std::size_t k = t.require_column(key_column), c = t.require_column(column);
  std::string text = csv_line(t.header);
  bool done = false;
  for (auto& row : t.rows) {
    if (!done && row[k] == key) {
      row[c] = value;
      done = true;
    }
    text += csv_line(row);
  }
  ASSERT_TRUE(done) << file << " has no row " << key;
  write_file_text(file, text);
}

std::string counted(std::size_t n, const std::string& what) {
  return std::to_string(n) + " " + what + (n == 1 ? "" : "s");
}

class MergeTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ = fs::temp_directory_path() / ("tcbench-merge-test-" + std::to_string(::getpid()));
    fs::remove_all(root_);
    fs::create_directories(root_);
    std::ofstream(root_ / "suite.toml") << kSuite;
    std::ofstream(root_ / "other.toml") << std::regex_replace(kSuite, std::regex("steps = 40"), "steps = 41");
  }
  static void TearDownTestSuite() { fs::remove_all(root_); }

  // The outputs the tests read, each run once per process when a test first needs it (ctest runs each
  // test in a process of its own): "all" (unsharded), "s1".."s4" (shards of 4), "h1" (shard 1 of 2),
  // "other4" (shard 4 of 4 of a suite with one step more).
  static void need(const std::vector<std::string>& names) {
    static std::set<std::string> done;
    for (const auto& name : names) {
      if (done.contains(name)) continue;
      std::string args = " -q --jobs 2 --out " + dir(name);
      if (name.size() == 2 && name[0] == 's') args += std::string(" --shard ") + name[1] + "/4";
      if (name == "h1") args += " --shard 1/2";
      if (name == "other4") args += " --shard 4/4";
      const std::string suite = (root_ / (name == "other4" ? "other.toml" : "suite.toml")).string();
      const auto r = run_command(tcbench_binary() + " run " + suite + args, true);
      ASSERT_EQ(r.exit_code, 0) << name << "\n" << r.out;
      done.insert(name);
    }
  }
  static std::string dir(const std::string& name) { return (root_ / name).string(); }
  static std::string dirs(const std::vector<std::string>& names) {
    std::string out;
    for (const auto& n : names) out += " " + dir(n);
    return out;
  }
  // A copy of output `from` as `to` (replacing an earlier one).
  static void copy(const std::string& from, const std::string& to) {
    fs::remove_all(root_ / to);
    fs::copy(root_ / from, root_ / to, fs::copy_options::recursive);
  }
  static test::CommandResult merge(const std::string& args) {
    return run_command(tcbench_binary() + " merge " + args, /*merge_stderr=*/true);
  }
  static test::CommandResult compare(const std::string& a, const std::string& b,
                                     const std::string& flags = "") {
    return run_command(tcbench_binary() + " compare " + dir(a) + " " + dir(b) + flags, /*merge_stderr=*/true);
  }

  // What shard k (1-based) of n must hold, counted without the code under test's own function.
  static std::pair<std::size_t, std::size_t> shard_size(int k, int n) {
    const SuiteSpec spec = parse_suite_string(kSuite, "suite.toml");
    const std::vector<Scenario> all = expand(spec);
    const std::vector<SearchGroup> groups = plan_searches(spec, all);
    const ShardPlan plan(all, groups, n);
    return {plan.scenarios(k - 1).size(), plan.searches(k - 1).size()};
  }

  static fs::path root_;
};

fs::path MergeTest::root_;

TEST_F(MergeTest, ShardsThatTrainedOtherStrategiesMergeToTheUnshardedRun) {
  need({"all", "s1", "s2", "s3", "s4"});
  // What this test is about: the shards' certificates.csv do not all have the same columns.
  std::set<std::vector<std::string>> headers;
  for (int k = 1; k <= 4; ++k)
    headers.insert(read_csv_file(dir("s" + std::to_string(k)) + "/certificates.csv").header);
  ASSERT_GT(headers.size(), 1u) << "every shard trained the same strategies: change the suite";

  const auto m = merge(dirs({"s4", "s2", "s1", "s3"}) + " --out " + dir("merged"));
  ASSERT_EQ(m.exit_code, 0) << m.out;
  const auto c = compare("all", "merged");
  EXPECT_EQ(c.exit_code, 0) << c.out;
  EXPECT_NE(c.out.find("**PASS**: results.csv, horizons.csv and certificates.csv agree"), std::string::npos)
      << c.out;
  // The files themselves, timings aside, byte for byte and in the same order.
  for (const char* f : {"results.csv", "certificates.csv", "horizons.csv", "quadratic_parts.csv"}) {
    EXPECT_EQ(without_timings(root_ / "merged" / f), without_timings(root_ / "all" / f)) << f;
  }
  const ShardRecord r = read_shard_record(dir("merged"));
  EXPECT_EQ(r.state, "complete");
  EXPECT_EQ(r.shards, (std::vector<int>{1, 2, 3, 4}));
  EXPECT_EQ(r.progress.scenarios_finished, read_shard_record(dir("all")).progress.scenarios_expected);
  EXPECT_EQ(text_of(root_ / "merged/report.md").find("Partial merge"), std::string::npos);
}

TEST_F(MergeTest, EveryProblemWithTheInputsIsOneLineWithExitTwoAndCreatesNothing) {
  need({"s1", "s2", "s3", "s4", "h1", "other4"});
  copy("s2", "dup2");
  copy("s4", "old4");
  fs::remove(root_ / "old4/shard.json");
  copy("s3", "cut3");
  write_file_text(root_ / "cut3/results.csv", csv_line(read_csv_file(dir("s3") + "/results.csv").header));
  copy("s3", "killed3");
  const std::string record = text_of(root_ / "killed3/shard.json");
  write_file_text(
      root_ / "killed3/shard.json",
      std::regex_replace(record, std::regex("\"state\": \"complete\""), "\"state\": \"running\""));
  // A run killed during its training: no rows, no suite copy yet, the record of its start.
  copy("cut3", "early3");
  fs::remove(root_ / "early3/suite.toml");
  write_file_text(root_ / "early3/shard.json", text_of(root_ / "killed3/shard.json"));
  const auto [scenarios3, groups3] = shard_size(3, 4);
  ASSERT_GT(groups3, 0u) << "shard 3 has no search group: change the suite";
  const std::string digest = read_shard_record(dir("s1")).suite_digest;
  const std::string other = read_shard_record(dir("other4")).suite_digest;
  ASSERT_NE(digest, other);

  const std::vector<std::pair<std::string, std::string>> cases = {
      {dirs({"s1", "s2", "s4"}), "shard 3 of 4 missing (" + counted(scenarios3, "scenario") + ", " +
                                     counted(groups3, "search group") + ")"},
      {dirs({"s1", "s2", "dup2", "s3", "s4"}),
       "shard 2 of 4 given twice: " + dir("s2") + " and " + dir("dup2")},
      {dirs({"s1", "s2", "s3", "s4", "h1"}), dir("h1") + " is shard 1 of 2, the others of 4"},
      {dirs({"s1", "s2", "s3", "other4"}), dir("other4") + " holds another suite than " + dir("s1") +
                                               " (suite digest " + other + " vs " + digest +
                                               "); merge shards of one suite"},
      {dirs({"s1", "s2", "s3", "old4"}),
       dir("old4") +
           ": no shard.json: written by an older tcbench, which did not record the suite and shard of "
           "its output; rerun it with this tcbench"},
      {dirs({"s1", "s2", "cut3", "s4"}), "shard 3 of 4 is incomplete: 0 of " +
                                             counted(scenarios3, "scenario") + " and 0 of " +
                                             counted(groups3, "search group") + " in " + dir("cut3") +
                                             " (interrupted? rerun it with --resume)"},
      {dirs({"early3", "s1", "s2", "s4"}), "shard 3 of 4 is incomplete: 0 of " +
                                               counted(scenarios3, "scenario") + " and 0 of " +
                                               counted(groups3, "search group") + " in " + dir("early3") +
                                               " (interrupted? rerun it with --resume)"},
      {dirs({"s1", "s2", "killed3", "s4"}),
       "shard 3 of 4 is incomplete: its run in " + dir("killed3") +
           " did not end (shard.json says 'running'; interrupted? rerun it with --resume)"},
  };
  for (const auto& [inputs, line] : cases) {
    SCOPED_TRACE(inputs);
    const auto r = merge(inputs + " --out " + dir("never"));
    EXPECT_EQ(r.exit_code, 2) << r.out;
    EXPECT_EQ(r.out, "tcbench: " + line + "\n");
    EXPECT_FALSE(fs::exists(root_ / "never"));
  }
  const auto into_input = merge(dirs({"s1", "s2", "s3", "s4"}) + " --out " + dir("s1"));
  EXPECT_EQ(into_input.exit_code, 2);
  EXPECT_EQ(into_input.out,
            "tcbench: --out " + dir("s1") + " is also an input; merge into another directory\n");
}

TEST_F(MergeTest, AnInputInUseIsRefusedNamingItsHolder) {
  need({"s1", "s2"});  // merge reads the inputs in order and stops at the one in use
  copy("s2", "busy2");
  const DirectoryLock held(dir("busy2"));  // as a `tcbench run` writing it would
  const auto r = merge(dirs({"s1", "busy2", "s3", "s4"}) + " --out " + dir("never"));
  EXPECT_EQ(r.exit_code, 2) << r.out;
  const std::regex line(
      "tcbench: " + dir("busy2") + " is in use by pid " + std::to_string(::getpid()) +
      ", started [0-9-]+ [0-9:]+, `merge_test[^`]*` \\(a shard still running\\?\\); merge it "
      "once that has finished\n");
  EXPECT_TRUE(std::regex_match(r.out, line)) << r.out;
  EXPECT_FALSE(fs::exists(root_ / "never"));
}

TEST_F(MergeTest, AllowPartialMergesWhatIsThereAndSaysWhatIsMissingAndTheRestCompletesIt) {
  need({"all", "s1", "s2", "s3", "s4"});
  const auto [scenarios3, groups3] = shard_size(3, 4);
  const std::string gap = "shard 3 of 4 missing (" + counted(scenarios3, "scenario") + ", " +
                          counted(groups3, "search group") + ")";
  const auto m = merge(dirs({"s1", "s2", "s4"}) + " --allow-partial --out " + dir("partial"));
  ASSERT_EQ(m.exit_code, 0) << m.out;
  EXPECT_NE(m.out.find("tcbench: partial merge: " + gap + "\n"), std::string::npos) << m.out;
  const std::string report = text_of(root_ / "partial/report.md");
  EXPECT_NE(report.find("**Partial merge** (`tcbench merge --allow-partial`) of shards 1, 2 and 4 of 4"),
            std::string::npos)
      << report;
  EXPECT_NE(report.find("* " + gap + "\n"), std::string::npos) << report;
  // Exactly the rows of the three shards, each once.
  std::set<std::string> ids;
  for (const char* s : {"s1", "s2", "s4"}) {
    const CsvTable t = read_csv_file(dir(s) + "/results.csv");
    for (const auto& row : t.rows) ids.insert(row[t.require_column("scenario_id")]);
  }
  EXPECT_EQ(read_csv_file(dir("partial") + "/results.csv").rows.size(), ids.size());
  const ShardRecord r = read_shard_record(dir("partial"));
  EXPECT_EQ(r.state, "partial");
  EXPECT_EQ(r.shards, (std::vector<int>{1, 2, 4}));
  EXPECT_EQ(r.gaps, std::vector<std::string>{gap});
  // ... which is not the whole run; merged with the missing shard, it is.
  const auto c = compare("all", "partial");
  EXPECT_EQ(c.exit_code, 1) << c.out;
  EXPECT_NE(c.out.find("(row)"), std::string::npos) << c.out;
  const auto completed = merge(dirs({"partial", "s3"}) + " --out " + dir("completed"));
  ASSERT_EQ(completed.exit_code, 0) << completed.out;
  EXPECT_EQ(compare("all", "completed").exit_code, 0);

  // An incomplete shard (a run cut after its first row) is merged as it is and named; resumed, it
  // merges to the whole run.
  copy("s3", "resumed3");
  const CsvTable rows = read_csv_file(dir("s3") + "/results.csv");
  write_file_text(root_ / "resumed3/results.csv", csv_line(rows.header) + csv_line(rows.rows.front()));
  const auto cut = merge(dirs({"s1", "s2", "resumed3", "s4"}) + " --allow-partial --out " + dir("partial3"));
  ASSERT_EQ(cut.exit_code, 0) << cut.out;
  EXPECT_NE(cut.out.find("tcbench: partial merge: shard 3 of 4 is incomplete: "), std::string::npos)
      << cut.out;
  EXPECT_NE(text_of(root_ / "partial3/report.md").find("* shard 3 of 4 is incomplete: "), std::string::npos);
  EXPECT_EQ(read_shard_record(dir("partial3")).incomplete_shards, std::vector<int>{3});
  const auto resumed = run_command(tcbench_binary() + " run " + (root_ / "suite.toml").string() +
                                       " -q --shard 3/4 --resume --out " + dir("resumed3"),
                                   true);
  ASSERT_EQ(resumed.exit_code, 0) << resumed.out;
  const auto full = merge(dirs({"s1", "s2", "resumed3", "s4"}) + " --out " + dir("merged-resumed"));
  ASSERT_EQ(full.exit_code, 0) << full.out;
  const auto c3 = compare("all", "merged-resumed");
  EXPECT_EQ(c3.exit_code, 0) << c3.out;
}

TEST_F(MergeTest, ShardsRunOnAnotherBackEndMergeInTheSuitesOrder) {
  need({"h1"});
  // Their suite copies name the suite's back end; the records name the one they ran on.
  const std::string run =
      tcbench_binary() + " run " + (root_ / "suite.toml").string() + " -q --jobs 2 --backend riccati";
  for (const auto& [shard, out] : std::vector<std::pair<std::string, std::string>>{
           {"", "riccati"}, {" --shard 1/2", "r1"}, {" --shard 2/2", "r2"}}) {
    const auto r = run_command(run + shard + " --out " + dir(out), true);
    ASSERT_EQ(r.exit_code, 0) << r.out;
  }
  const auto m = merge(dirs({"r2", "r1"}) + " --out " + dir("merged-riccati"));
  ASSERT_EQ(m.exit_code, 0) << m.out;
  EXPECT_EQ(compare("riccati", "merged-riccati").exit_code, 0);
  EXPECT_EQ(without_timings(root_ / "merged-riccati/results.csv"),
            without_timings(root_ / "riccati/results.csv"));
  // Shards of runs on different back ends are not one run.
  const auto mixed = merge(dirs({"h1", "r2"}) + " --out " + dir("never"));
  EXPECT_EQ(mixed.exit_code, 2);
  EXPECT_EQ(mixed.out, "tcbench: " + dir("r2") + " ran with --backend riccati, " + dir("h1") +
                           " without --backend; merge shards of one run\n");
}

TEST_F(MergeTest, CompareOfTwoDirectoriesFailsOnResultsAndIgnoresTimings) {
  need({"all"});
  EXPECT_EQ(compare("all", "all").exit_code, 0);
  // Timings: not results, whatever they are.
  copy("all", "slower");
  const CsvTable results = read_csv_file(dir("all") + "/results.csv");
  const std::string id = results.rows.front()[0];
  set_field(root_ / "slower/results.csv", "scenario_id", id, "scenario_wall_s", "1000");
  set_field(root_ / "slower/certificates.csv", "terminal", "lqr", "offline_time_s", "1000");
  const auto same = compare("all", "slower");
  EXPECT_EQ(same.exit_code, 0) << same.out;

  const auto differs = [&](const std::string& file, const std::string& key_column, const std::string& key,
                           const std::string& column, const std::string& value) {
    SCOPED_TRACE(file + " " + column);
    copy("all", "changed");
    set_field(root_ / "changed" / file, key_column, key, column, value);
    const auto r = compare("all", "changed");
    EXPECT_EQ(r.exit_code, 1) << r.out;
    EXPECT_NE(r.out.find("**FAIL**"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("| `" + column + "` |"), std::string::npos) << r.out;
    return r;
  };
  differs("results.csv", "scenario_id", id, "closed_loop_cost", "12345");
  differs("horizons.csv", "terminal", "lqr", "min_horizon", "99");
  const CsvTable certificates = read_csv_file(dir("all") + "/certificates.csv");
  const auto lqr = std::find_if(certificates.rows.begin(), certificates.rows.end(), [&](const auto& row) {
    return row[certificates.require_column("terminal")] == "lqr";
  });
  ASSERT_NE(lqr, certificates.rows.end());
  const std::string gamma = (*lqr)[certificates.require_column("gamma")];
  ASSERT_FALSE(gamma.empty());
  // Exact by default: a change in the last digits is a difference, within --rtol it is not.
  const std::string nudged = format_number(std::stod(gamma) * (1 + 1e-12));
  ASSERT_NE(nudged, gamma);
  differs("certificates.csv", "terminal", "lqr", "gamma", nudged);
  EXPECT_EQ(compare("all", "changed", " --rtol 1e-9").exit_code, 0);

  copy("all", "fewer");
  fs::remove(root_ / "fewer/certificates.csv");
  const auto missing = compare("all", "fewer");
  EXPECT_EQ(missing.exit_code, 1) << missing.out;
  EXPECT_NE(missing.out.find("(file)"), std::string::npos) << missing.out;

  const auto mixed =
      run_command(tcbench_binary() + " compare " + dir("all") + " " + dir("all") + "/results.csv", true);
  EXPECT_EQ(mixed.exit_code, 2) << mixed.out;
  EXPECT_EQ(mixed.out, "tcbench: " + dir("all") + " and " + dir("all") +
                           "/results.csv are not of the same kind (" + dir("all") +
                           " is an output directory, the other not)\n");
}

}  // namespace
}  // namespace tcbench
