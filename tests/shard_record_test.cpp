// The provenance record of an output directory (tcbench/sweep/shard_record.hpp): the suite digest
// agrees for the same suite written otherwise and differs for a suite whose results differ, the
// shards partition a suite, progress counts what is there, and the record reads back or is refused
// with one line naming the file.
#include "tcbench/sweep/shard_record.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <set>

#include "tcbench/error.hpp"
#include "tcbench/sweep/shard_plan.hpp"
#include "test_support.hpp"

namespace tcbench {
namespace {

const std::string kSuite = R"([suite]
name = "digest"
steps = 40

[[system]]
name = "orbital"
initial_states = [[0.4, -0.4, 0, 0], [0.2, 0.3, 0, 0]]

[[system]]
name = "chen-allgower"
initial_states = [[-0.5, 0.5]]

[[terminal]]
name = "none"

[[terminal]]
name = "lqr"

[horizons]
list = [5, 10]

[studies]
min_horizon = { n_min = 1, n_max = 12, verify = 1 }
)";

// The same suite: comments, blank lines, other spacing and key order, the systems in another order.
const std::string kSameSuite = R"(# the same suite, written by someone else
[suite]
steps   = 40      # a comment
name = "digest"

[[system]]
name = "chen-allgower"
initial_states = [ [-0.5, 0.5] ]


[[system]]
initial_states = [[0.4, -0.4, 0, 0], [0.2, 0.3, 0, 0]]
name = "orbital"

[[terminal]]
name = "none"
[[terminal]]
name = "lqr"

[horizons]
list = [ 5, 10 ]

[studies]
min_horizon = { verify = 1, n_max = 12, n_min = 1 }
)";

std::string digest_of(const std::string& text, const std::string& source = "a/suite.toml") {
  const SuiteSpec spec = parse_suite_string(text, source);
  return suite_digest(spec, expand(spec));
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto pos = text.find(from);
  if (pos == std::string::npos) throw std::logic_error("no '" + from + "' in the suite");
  return text.replace(pos, from.size(), to);
}

TEST(SuiteDigest, IsTheSameForTheSameSuiteWrittenOtherwiseOrElsewhere) {
  const std::string digest = digest_of(kSuite);
  EXPECT_EQ(digest.size(), 16u);
  EXPECT_EQ(digest_of(kSameSuite), digest);
  EXPECT_EQ(digest_of(kSuite, "/elsewhere/on/another/machine/quick.toml"), digest);
  EXPECT_EQ(digest_of(replaced(kSuite, "name = \"digest\"", "name = \"renamed\"\ndescription = \"words\"")),
            digest);
}

TEST(SuiteDigest, ChangesWithEverythingThatChangesTheResults) {
  const std::string digest = digest_of(kSuite);
  const std::vector<std::pair<std::string, std::string>> changes = {
      {"steps = 40", "steps = 41"},
      {"[-0.5, 0.5]", "[-0.5, 0.25]"},
      {"list = [5, 10]", "list = [5, 10, 15]"},
      {"name = \"lqr\"", "name = \"lqr\"\nlabel = \"LQR\""},
      {"n_max = 12", "n_max = 13"},
      {"verify = 1", "verify = 2"},
      {"n_max = 12, verify = 1", "n_max = 12, verify = 1, cost_ratio_within = 0.01"},
      // The order of the initial states numbers them (x0_index is a column of results.csv).
      {"[[0.4, -0.4, 0, 0], [0.2, 0.3, 0, 0]]", "[[0.2, 0.3, 0, 0], [0.4, -0.4, 0, 0]]"},
  };
  std::set<std::string> seen{digest};
  for (const auto& [from, to] : changes) {
    SCOPED_TRACE(to);
    EXPECT_TRUE(seen.insert(digest_of(replaced(kSuite, from, to))).second);
  }
}

TEST(ShardContents, TheShardsOfASuitePartitionItsScenariosAndSearchGroups) {
  const SuiteSpec spec = parse_suite_string(kSuite, "suite.toml");
  const std::vector<Scenario> all = expand(spec);
  const std::vector<SearchGroup> groups = plan_searches(spec, all);
  ASSERT_FALSE(groups.empty());
  for (const int n : {1, 3, 4, 8}) {
    SCOPED_TRACE(n);
    std::multiset<std::string> ids, keys;
    for (int k = 0; k < n; ++k) {
      const ShardContents c = expected_in_shard(all, groups, k, n);
      EXPECT_EQ(c.scenario_ids.size(), ShardPlan(all, groups, n).scenarios(k).size());
      ids.insert(c.scenario_ids.begin(), c.scenario_ids.end());
      for (const auto& g : c.search_groups) keys.insert(g.key);
    }
    std::multiset<std::string> all_ids, all_keys;
    for (const auto& s : all) all_ids.insert(s.id);
    for (const auto& g : groups) all_keys.insert(g.key);
    EXPECT_EQ(ids, all_ids);
    EXPECT_EQ(keys, all_keys);
  }
}

TEST(ShardProgress, CountsTheScenariosWithARowAndTheSearchesThatReplayToTheirEnd) {
  const SuiteSpec spec = parse_suite_string(kSuite, "suite.toml");
  const std::vector<Scenario> all = expand(spec);
  const std::vector<SearchGroup> groups = plan_searches(spec, all);
  const ShardContents whole = expected_in_shard(all, groups, 0, 1);
  const ShardProgress none = shard_progress(whole, {});
  EXPECT_EQ(none.scenarios_expected, all.size());
  EXPECT_EQ(none.scenarios_finished, 0u);
  EXPECT_EQ(none.search_groups_expected, groups.size());
  EXPECT_EQ(none.search_groups_finished, 0u);
  EXPECT_FALSE(none.all_there());

  // Every closed loop at every horizon of the range converges: each search ends at N = 1.
  KnownOutcomes known;
  for (const auto& s : all) known[s.id] = {true, 1.0};
  const ShardProgress grid_only = shard_progress(whole, known);
  EXPECT_EQ(grid_only.scenarios_finished, all.size());
  for (const auto& g : groups) {
    for (int n = 1; n <= 12; ++n) known[scenario_at(*g.tasks.front().base, n).id] = {true, 1.0};
  }
  EXPECT_TRUE(shard_progress(whole, known).all_there());
}

TEST(ShardRecord, ReadsBackWhatWasWritten) {
  const test::TempDir dir("tcbench-shard-record");
  ShardRecord r;
  r.tcbench_version = "9.8.7";
  r.suite_digest = "0123456789abcdef";
  r.backend = "riccati";
  r.shard_count = 8;
  r.shards = {2, 5};
  r.state = "partial";
  r.incomplete_shards = {5};
  r.gaps = {"shard 1 of 8 missing (3 scenarios)"};
  r.progress = {3, 2, 1, 0};
  r.suite_scenarios = 24;
  r.suite_search_groups = 4;
  write_shard_record(dir / "", r);
  const ShardRecord back = read_shard_record(dir / "");
  EXPECT_EQ(back.format, ShardRecord::kFormat);
  EXPECT_EQ(back.tcbench_version, r.tcbench_version);
  EXPECT_EQ(back.suite_digest, r.suite_digest);
  EXPECT_EQ(back.backend, r.backend);
  EXPECT_EQ(back.shard_count, 8);
  EXPECT_EQ(back.shards, r.shards);
  EXPECT_EQ(back.state, r.state);
  EXPECT_EQ(back.incomplete_shards, r.incomplete_shards);
  EXPECT_EQ(back.gaps, r.gaps);
  EXPECT_EQ(back.progress.scenarios_finished, 2u);
  EXPECT_EQ(back.progress.search_groups_expected, 1u);
  EXPECT_EQ(back.suite_scenarios, 24u);
  EXPECT_EQ(back.suite_search_groups, 4u);
}

// The message of the Error that reading DIR's record throws.
std::string refusal(const std::string& dir) {
  try {
    (void)read_shard_record(dir);
  } catch (const Error& e) {
    return e.what();
  }
  return "(read)";
}

TEST(ShardRecord, AMissingNewerOrMalformedRecordIsOneLineNamingTheFile) {
  const test::TempDir dir("tcbench-shard-record");
  const std::string d = dir / "";
  EXPECT_EQ(refusal(d),
            d + ": no shard.json: written by an older tcbench, which did not record the suite and "
                "shard of its output; rerun it with this tcbench");
  ShardRecord r;
  r.format = ShardRecord::kFormat + 1;
  write_shard_record(d, r);
  EXPECT_EQ(refusal(d), dir / "shard.json" + ": format " + std::to_string(ShardRecord::kFormat + 1) +
                            " is newer than this tcbench reads (" + std::to_string(ShardRecord::kFormat) +
                            "); merge with the tcbench that wrote it");
  std::ofstream(dir / "shard.json") << "{\"format\": 1,";
  const std::string malformed = refusal(d);
  EXPECT_EQ(malformed.rfind(dir / "shard.json" + ": not a shard record (", 0), 0u) << malformed;
  EXPECT_EQ(malformed.find('\n'), std::string::npos);
}

TEST(ShardsText, NamesOneOrSeveralShards) {
  EXPECT_EQ(shards_text({3}, 8), "shard 3 of 8");
  EXPECT_EQ(shards_text({3, 5}, 8), "shards 3 and 5 of 8");
  EXPECT_EQ(shards_text({1, 2, 4}, 8), "shards 1, 2 and 4 of 8");
}

}  // namespace
}  // namespace tcbench
