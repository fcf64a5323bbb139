#pragma once
/// \file sweep/searches.hpp
/// The minimal-horizon searches of a suite ([studies] min_horizon, docs/suite-format.md): which
/// searches there are, and their results rebuilt from the closed loops they ran. Per system,
/// terminal, solver profile and initial state (a search group) there is the search for the smallest
/// converging N, with `cost_ratio_within` the one for the smallest N within 1 + delta of V_inf, and
/// per [[report.horizon_match]] comparing this terminal the one for the smallest N at least as good
/// as the reference closed loop from the same initial state.
///
/// Every closed loop a search needs is a scenario (scenario_at the group's horizon): the sweep runs
/// it once and writes it to results.csv like a grid scenario, so that the searches' results follow
/// from results.csv alone (replay_searches), for a resumed run and for merged shards as for one run.

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "tcbench/io/results_schema.hpp"
#include "tcbench/suite/scenario.hpp"
#include "tcbench/suite/suite.hpp"
#include "tcbench/sweep/horizon_search.hpp"

namespace tcbench {

/// The closed loops known so far, by scenario id.
using KnownOutcomes = std::map<std::string, LoopOutcome>;
/// What a search needs of a results.csv row: converged and cost_ratio, whether it is slow (its `slow` column)
/// (with its cost so far over v_inf), and whether its message names a non-finite model value.
LoopOutcome outcome_of(const ResultRecord& row);

/// One search: its group's scenario at any horizon, its goal and the range.
struct SearchTask {
  const Scenario* base = nullptr;  ///< a scenario of the group (system, terminal, profile, x0)
  SearchGoal goal;
  SearchRange range;
  /// Horizon matches: the reference loop (its scenario) whose ratio the goal compares with.
  std::optional<Scenario> reference;
};

/// The searches of one group, run in this order by one task (they share the group's closed loops).
struct SearchGroup {
  std::string key;  ///< search_group_key of its scenarios: what a shard selects by (sweep/shard_plan.hpp)
  std::vector<SearchTask> tasks;
};

/// Every search group of the suite, in expansion order (empty when the study is off). Throws
/// tcbench::Error when a horizon match names a reference scenario the expansion lacks.
std::vector<SearchGroup> plan_searches(const SuiteSpec& spec, const std::vector<Scenario>& all);

/// The key of the search group `s` belongs to: (system, terminal, solver profile, initial state).
std::string search_group_key(const Scenario& s);

/// The goal of a task once its reference's outcome is known (kMatchesReference takes the reference's
/// cost ratio); nothing when the reference did not converge: there is nothing to match.
std::optional<SearchGoal> resolved_goal(const SearchTask& task, const KnownOutcomes& known);

/// A finished search of one task, replayed from known outcomes.
struct SearchRecord {
  const SearchTask* task = nullptr;
  std::optional<SearchResult> result;  ///< empty: a closed loop it needs is not known (another shard)
  bool reference_failed = false;       ///< a horizon match whose reference did not converge
};
std::vector<SearchRecord> replay_searches(const std::vector<SearchGroup>& groups, const KnownOutcomes& known);

}  // namespace tcbench
