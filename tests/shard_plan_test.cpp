// Shards cut so that no closed loop runs twice: a search group stays with the grid loops it reuses,
// groups linked by a horizon match stay together, and the closed loops of N shards are exactly those
// of one unsharded run (N = 2, 3, 7), with the same results.
#include "tcbench/sweep/shard_plan.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <set>

#include "tcbench/suite/suite.hpp"
#include "test_support.hpp"

namespace tcbench {
namespace {
using test::run_command;
using test::tcbench_binary;

// Three initial states, two terminals, a search with a horizon match: lqr's groups are linked to
// none's (the reference none at N = 8 is a grid loop of none's group). On the Riccati back end
// (threads) so that the 13 runs of the end-to-end test stay short.
const char* kSuite = R"([suite]
name = "shard-plan-test"
steps = 40
convergence_tol = 0.01

[solver.default]
backend = "riccati"

[[system]]
name = "chen-allgower"
initial_states = [[-0.5, 0.5], [0.3, 0.2], [0.4, -0.3]]

[[terminal]]
name = "none"

[[terminal]]
name = "lqr"

[horizons]
list = [2, 8]

[studies]
min_horizon = { n_min = 1, n_max = 12, verify = 1 }

[[report.horizon_match]]
system = "chen-allgower"
terminal = "none"
horizon = 8
terminals = ["lqr"]
)";

struct Planned {
  SuiteSpec spec;
  std::vector<Scenario> all;
  std::vector<SearchGroup> searches;
};

Planned planned(const std::string& text) {
  Planned p{parse_suite_string(text, "shard-plan-test.toml"), {}, {}};
  p.all = expand(p.spec);
  p.searches = plan_searches(p.spec, p.all);
  return p;
}

TEST(ShardPlan, EveryScenarioOnceAndEachSearchWithItsGridLoopsAndItsReference) {
  const Planned p = planned(kSuite);
  ASSERT_EQ(p.searches.size(), 6U);
  for (const int n : {1, 2, 3, 7}) {
    const ShardPlan plan(p.all, p.searches, n);
    EXPECT_EQ(plan.units(), 3U) << "one unit per initial state: the horizon match links the terminals";
    std::multiset<std::string> ids;
    std::map<std::string, int> shard_of_group;
    for (int k = 0; k < n; ++k) {
      for (const auto& s : plan.scenarios(k)) ids.insert(s.id);
      for (const SearchGroup* g : plan.searches(k)) shard_of_group[g->key] = k;
    }
    EXPECT_EQ(ids.size(), p.all.size()) << n;
    for (const auto& s : p.all) EXPECT_EQ(ids.count(s.id), 1U) << n;
    ASSERT_EQ(shard_of_group.size(), p.searches.size());
    for (std::size_t i = 0; i < p.all.size(); ++i) {
      EXPECT_EQ(plan.shard_of_scenario(i), shard_of_group.at(search_group_key(p.all[i])))
          << "grid loop " << p.all[i].id << " away from its search group, N = " << n;
    }
    for (const auto& g : p.searches) {
      for (const auto& t : g.tasks) {
        if (t.reference) {
          EXPECT_EQ(shard_of_group.at(g.key), shard_of_group.at(search_group_key(*t.reference)));
        }
      }
    }
  }
}

TEST(ShardPlan, WithoutSearchesEveryScenarioIsAUnitAndTheWorkIsSpread) {
  std::string text = kSuite;
  text = text.substr(0, text.find("[studies]"));
  const Planned p = planned(text);
  ASSERT_TRUE(p.searches.empty());
  const ShardPlan plan(p.all, p.searches, 3);
  EXPECT_EQ(plan.units(), p.all.size());
  // 12 loops of 40 steps at N = 2 or 8, longest first: each shard gets two of each.
  for (int k = 0; k < 3; ++k) {
    const auto s = plan.scenarios(k);
    EXPECT_EQ(s.size(), 4U) << k;
    EXPECT_EQ(std::count_if(s.begin(), s.end(), [](const Scenario& x) { return x.horizon == 8; }), 2) << k;
  }
  // The same suite always gives the same plan.
  const ShardPlan again(p.all, p.searches, 3);
  for (std::size_t i = 0; i < p.all.size(); ++i)
    EXPECT_EQ(plan.shard_of_scenario(i), again.shard_of_scenario(i));
  EXPECT_THROW(ShardPlan(p.all, p.searches, 0), Error);
  EXPECT_THROW((void)plan.scenarios(3), Error);
}

// results.csv rows without the timing columns, each as one text.
std::vector<std::string> rows_of(const std::string& dir) {
  std::vector<std::string> out;
  for (const auto& r : test::results_without_timings(dir)) {
    std::string line;
    for (const auto& f : r) line += f + ",";
    out.push_back(line);
  }
  return out;
}

TEST(ShardPlanCli, TheClosedLoopsOfNShardsAreThoseOfOneRun) {
  const test::TempDir dir("tcbench-shard-plan");
  const std::string suite = dir.write("suite.toml", kSuite);
  const auto run = [&](const std::string& out, const std::string& flags) {
    const auto r =
        run_command(tcbench_binary() + " run " + suite + " -q --jobs 2 --out " + dir / out + flags, true);
    EXPECT_EQ(r.exit_code, 0) << r.out;
  };
  run("whole", "");
  const std::vector<std::string> whole = rows_of(dir / "whole");
  ASSERT_GT(whole.size(), 12U) << "the searches ran loops beyond the grid";
  for (const int n : {2, 3, 7}) {
    std::vector<std::string> sharded;
    for (int k = 1; k <= n; ++k) {
      const std::string out = "n" + std::to_string(n) + "-" + std::to_string(k);
      run(out, " --shard " + std::to_string(k) + "/" + std::to_string(n));
      const auto rows = rows_of(dir / out);
      sharded.insert(sharded.end(), rows.begin(), rows.end());
    }
    std::sort(sharded.begin(), sharded.end());
    EXPECT_EQ(sharded.size(), whole.size()) << "closed loops run over " << n << " shards";
    EXPECT_EQ(sharded, whole) << n << " shards";
  }
}

}  // namespace
}  // namespace tcbench
