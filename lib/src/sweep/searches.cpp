#include "tcbench/sweep/searches.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "tcbench/error.hpp"
#include "tcbench/non_finite.hpp"

namespace tcbench {

LoopOutcome outcome_of(const ResultRecord& row) {
  LoopOutcome o{row.converged, row.cost_ratio};
  o.slow = row.slow;
  // From the row's own columns, so that a search replayed from results.csv sees the same number.
  if (o.slow && row.v_inf > 0.0) o.partial_cost_ratio = row.closed_loop_cost / row.v_inf;
  o.non_finite_model = names_non_finite_model(row.message);
  return o;
}

std::string search_group_key(const Scenario& s) {
  return fmt::format("search|{}|{}|{}|{}", s.system_label, s.terminal_label, s.solver_profile, s.x0_index);
}

namespace {

// The first scenario of each group (system, terminal, profile, x0), in expansion order.
std::vector<const Scenario*> group_bases(const std::vector<Scenario>& all) {
  std::vector<const Scenario*> bases;
  std::map<std::string, bool> seen;
  for (const auto& s : all) {
    if (seen.emplace(search_group_key(s), true).second) bases.push_back(&s);
  }
  return bases;
}

// The scenario of the reference closed loop of `match` for the group of `base`, if the group is one
// the match compares.
std::optional<Scenario> reference_for(const HorizonMatchSpec& match, const Scenario& base,
                                      const std::vector<Scenario>& all) {
  if (match.system != base.system_label ||
      std::find(match.terminals.begin(), match.terminals.end(), base.terminal_label) == match.terminals.end())
    return std::nullopt;
  for (const auto& s : all) {
    if (s.system_label == base.system_label && s.terminal_label == match.terminal &&
        s.horizon == match.horizon && s.x0_index == base.x0_index && s.solver_profile == base.solver_profile)
      return s;
  }
  throw Error(fmt::format("horizon match: terminal '{}' has no closed loop of system '{}' at N = {}",
                          match.terminal, match.system, match.horizon));
}

}  // namespace

std::vector<SearchGroup> plan_searches(const SuiteSpec& spec, const std::vector<Scenario>& all) {
  const MinHorizonStudy& study = spec.studies.min_horizon;
  if (!study.enabled) return {};
  const SearchRange range{study.n_min, study.n_max, study.verify};
  std::vector<SearchGroup> groups;
  for (const Scenario* base : group_bases(all)) {
    SearchGroup g{search_group_key(*base), {}};
    g.tasks.push_back({base, SearchGoal{}, range, std::nullopt});
    if (study.cost_ratio_within) {
      g.tasks.push_back({base,
                         SearchGoal{SearchGoal::Kind::kCostRatioWithin, *study.cost_ratio_within, {}, {}},
                         range, std::nullopt});
    }
    for (const auto& match : spec.report.horizon_matches) {
      if (auto ref = reference_for(match, *base, all)) {
        SearchGoal goal{SearchGoal::Kind::kMatchesReference,
                        0.0,
                        {},
                        fmt::format("{} at N = {}", match.terminal, match.horizon)};
        g.tasks.push_back({base, std::move(goal), range, std::move(ref)});
      }
    }
    groups.push_back(std::move(g));
  }
  return groups;
}

std::optional<SearchGoal> resolved_goal(const SearchTask& task, const KnownOutcomes& known) {
  if (!task.reference) return task.goal;
  const auto it = known.find(task.reference->id);
  if (it == known.end() || !it->second.converged) return std::nullopt;
  SearchGoal goal = task.goal;
  goal.reference_ratio = it->second.cost_ratio;
  return goal;
}

std::vector<SearchRecord> replay_searches(const std::vector<SearchGroup>& groups,
                                          const KnownOutcomes& known) {
  std::vector<SearchRecord> out;
  for (const auto& g : groups) {
    for (const auto& task : g.tasks) {
      SearchRecord rec{&task, std::nullopt, false};
      if (task.reference && !known.contains(task.reference->id)) {
        out.push_back(rec);  // the reference ran in another shard
        continue;
      }
      const auto goal = resolved_goal(task, known);
      if (!goal) {
        rec.reference_failed = true;
        out.push_back(rec);
        continue;
      }
      HorizonSearch search(task.range, *goal);
      bool complete = true;
      while (const auto n = search.next()) {
        const auto it = known.find(scenario_at(*task.base, *n).id);
        if (it == known.end()) {
          complete = false;
          break;
        }
        search.record(*n, it->second);
      }
      if (complete) rec.result = search.result();
      out.push_back(rec);
    }
  }
  return out;
}

}  // namespace tcbench
