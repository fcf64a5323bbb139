#include "sweep/row_order.hpp"

#include <fmt/format.h>

namespace tcbench::detail {
namespace {

std::string group_of(const std::string& system, const std::string& terminal, const std::string& profile,
                     std::size_t x0) {
  return fmt::format("{}\x1f{}\x1f{}\x1f{}", system, terminal, profile, x0);
}

}  // namespace

RowOrder::RowOrder(const std::vector<Scenario>& all, bool searching) : searching_(searching) {
  for (std::size_t i = 0; i < all.size(); ++i) {
    const Scenario& s = all[i];
    grid_rank_.emplace(s.id, i);
    grid_ids_.insert(s.id);
    groups_.try_emplace(group_of(s.system_label, s.terminal_label, s.solver_profile, s.x0_index),
                        groups_.size(), &s);
  }
}

const Scenario* RowOrder::group_base(const ResultRecord& row) const {
  const auto it = groups_.find(group_of(row.system, row.terminal, row.solver_profile, row.x0_index));
  return it == groups_.end() ? nullptr : it->second.second;
}

bool RowOrder::knows(const ResultRecord& row) const {
  if (grid_ids_.contains(row.scenario_id)) return true;
  if (!searching_ || row.horizon < 1) return false;
  const Scenario* base = group_base(row);
  return base != nullptr && scenario_at(*base, row.horizon).id == row.scenario_id;
}

std::tuple<int, std::size_t, int> RowOrder::rank(const ResultRecord& row) const {
  if (const auto it = grid_rank_.find(row.scenario_id); it != grid_rank_.end()) return {0, it->second, 0};
  if (knows(row)) {
    const auto g = groups_.at(group_of(row.system, row.terminal, row.solver_profile, row.x0_index));
    return {1, g.first, row.horizon};
  }
  return {2, 0, 0};
}

}  // namespace tcbench::detail
