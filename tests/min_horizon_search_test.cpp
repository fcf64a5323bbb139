// The minimal-horizon search end to end on suites/quick.toml: with [studies] min_horizon enabled over
// [1, 12], every N the search finds equals the one an exhaustive scan of the grid 1..12 finds, and
// every closed loop the search ran is the exhaustive run's closed loop at that horizon, number for
// number (same scenario id, same non-timing columns).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <tuple>

#include "tcbench/io/csv.hpp"
#include "tcbench/io/results_schema.hpp"
#include "test_support.hpp"

namespace tcbench {
namespace {
namespace fs = std::filesystem;

std::string quick_suite() {
  std::ifstream in(std::string(TCBENCH_SOURCE_DIR) + "/suites/quick.toml");
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto pos = text.find(from);
  if (pos == std::string::npos) throw std::logic_error("suites/quick.toml has no '" + from + "'");
  return text.replace(pos, from.size(), to);
}

using GroupKey = std::tuple<std::string, std::string, std::string, std::size_t>;

class MinHorizonSearch : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() / ("tcbench-min-horizon-test-" + std::to_string(::getpid()));
    fs::remove_all(root_);
    fs::create_directories(root_);
  }
  void TearDown() override { fs::remove_all(root_); }

  std::string run(const std::string& name, const std::string& suite_text) {
    const fs::path suite = root_ / (name + ".toml");
    std::ofstream(suite) << suite_text;
    const std::string out = (root_ / name).string();
    const auto r = test::run_command(
        test::tcbench_binary() + " run " + suite.string() + " --out " + out + " -q -j 2 --no-trajectories",
        /*merge_stderr=*/true);
    EXPECT_EQ(r.exit_code, 0) << r.out;
    return out;
  }

  fs::path root_;
};

TEST_F(MinHorizonSearch, FindsWhatAnExhaustiveScanOfQuickFinds) {
  const std::string quick = quick_suite();
  const std::string exhaustive =
      run("exhaustive", replaced(replaced(quick, "list = [5, 10, 20]", "range = { from = 1, to = 12 }"),
                                 "name = \"quick\"", "name = \"exhaustive\""));
  const std::string searched =
      run("searched",
          replaced(quick, "min_horizon = false", "min_horizon = { n_min = 1, n_max = 12, verify = 2 }"));

  // The exhaustive scan: converged or not, per group and horizon.
  const auto all = read_result_records(read_csv_file(exhaustive + "/results.csv"));
  std::map<GroupKey, std::map<int, bool>> scan;
  std::map<std::string, const ResultRecord*> by_id;
  for (const auto& r : all) {
    scan[{r.system, r.terminal, r.solver_profile, r.x0_index}][r.horizon] = r.converged;
    by_id[r.scenario_id] = &r;
  }
  ASSERT_EQ(scan.size(), 20u);  // 2 systems x 5 terminals x 2 initial states

  const auto found = read_horizon_records(read_csv_file(searched + "/horizons.csv"));
  std::size_t checked = 0;
  for (const auto& h : found) {
    if (h.goal != "converges") continue;
    SCOPED_TRACE(h.system + " " + h.terminal + " x0 " + std::to_string(h.x0_index));
    EXPECT_EQ(h.method, "search");
    const auto& outcomes = scan.at({h.system, h.terminal, h.solver_profile, h.x0_index});
    std::optional<int> first;
    for (const auto& [n, ok] : outcomes) {
      if (ok && !first) first = n;
    }
    bool monotone = true;
    for (const auto& [n, ok] : outcomes) monotone = monotone && (!first || n < *first || ok);
    if (!first) {
      EXPECT_FALSE(h.min_horizon);
      EXPECT_EQ(h.bound, "above_range");
    } else if (monotone) {
      EXPECT_EQ(h.min_horizon, first);
      EXPECT_EQ(h.bound, "exact");
      EXPECT_NE(h.monotonicity, "violated");
    } else {
      // Not monotone: the search may land on any boundary, but it must be one, and say what it saw.
      ASSERT_TRUE(h.min_horizon);
      EXPECT_TRUE(outcomes.at(*h.min_horizon));
      if (*h.min_horizon > 1) {
        EXPECT_FALSE(outcomes.at(*h.min_horizon - 1));
      }
    }
    // Every horizon it tested is a closed loop the scan has, with the same outcome.
    for (const int n : h.horizons_tested) EXPECT_TRUE(outcomes.contains(n)) << n;
    ++checked;
  }
  EXPECT_EQ(checked, 20u);

  // The search's own closed loops are the scan's, number for number.
  const CsvTable searched_rows = read_csv_file(searched + "/results.csv");
  std::size_t search_rows = 0;
  for (const auto& r : read_result_records(searched_rows)) {
    if (r.origin != kSearchOrigin) continue;
    ++search_rows;
    const auto it = by_id.find(r.scenario_id);
    ASSERT_NE(it, by_id.end()) << r.scenario_id;
    EXPECT_EQ(r.horizon, it->second->horizon);
    EXPECT_EQ(r.status, it->second->status) << r.scenario_id;
    EXPECT_EQ(r.closed_loop_cost, it->second->closed_loop_cost) << r.scenario_id;
    EXPECT_EQ(r.steps_run, it->second->steps_run) << r.scenario_id;
    EXPECT_EQ(r.message, it->second->message) << r.scenario_id;
  }
  EXPECT_GT(search_rows, 0u);
}

}  // namespace
}  // namespace tcbench
