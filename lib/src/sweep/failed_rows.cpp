#include "sweep/failed_rows.hpp"

#include <algorithm>

#include "sweep/results_file.hpp"

namespace tcbench::detail {

RunRows::RunRows(const std::vector<Scenario>& shard, const std::vector<const SearchGroup*>& searches) {
  for (const auto& s : shard) ids_.insert(s.id);
  for (const SearchGroup* g : searches) {
    for (const SearchTask& t : g->tasks) {
      const Scenario& b = *t.base;
      groups_.emplace(std::tuple(b.system_label, b.terminal_label, b.solver_profile, b.x0_index), &b);
      if (t.reference) ids_.insert(t.reference->id);
    }
  }
}

bool RunRows::contains(const ResultRecord& row) const {
  if (ids_.contains(row.scenario_id)) return true;
  const auto it = groups_.find(std::tuple(row.system, row.terminal, row.solver_profile, row.x0_index));
  // A closed loop of the group is its scenario at the row's horizon: the same id.
  return it != groups_.end() && row.horizon >= 1 &&
         scenario_at(*it->second, row.horizon).id == row.scenario_id;
}

std::size_t remove_failed_rows(const std::string& path, const RunRows& run, std::vector<StoredRow>& rows) {
  std::set<std::string> failed;
  for (const auto& row : rows) {
    const ResultRecord& r = row.record;
    if (!has_result(r.status) && run.contains(r)) failed.insert(r.scenario_id);
  }
  if (failed.empty()) return 0;
  remove_rows(path, failed);
  std::erase_if(rows, [&](const StoredRow& r) { return failed.contains(r.record.scenario_id); });
  return failed.size();
}

void count_result_rows(const std::vector<StoredRow>& kept, const RunRows& run, SweepSummary& summary) {
  summary.result_rows = summary.run;
  summary.error_rows = summary.errors;
  summary.crashed_rows = summary.crashed;
  for (const auto& row : kept) {
    const ResultRecord& r = row.record;
    if (!run.contains(r)) continue;
    ++summary.result_rows;
    if (r.status == ScenarioStatus::kError) ++summary.error_rows;
    if (r.status == ScenarioStatus::kCrashed) ++summary.crashed_rows;
  }
}

}  // namespace tcbench::detail
