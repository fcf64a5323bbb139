#pragma once
// The rows results.csv holds for a suite, and their order: the grid scenarios in expansion order,
// then the closed loops only a search ran, by search group (in expansion order) and horizon. The sweep
// writes this order and `tcbench merge` restores it, so merged shards equal an unsharded run. Private.

#include <map>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include "tcbench/io/results_schema.hpp"
#include "tcbench/suite/scenario.hpp"

namespace tcbench::detail {

class RowOrder {
 public:
  /// `all`: the suite's whole expansion; `searching`: whether the suite has minimal-horizon searches.
  RowOrder(const std::vector<Scenario>& all, bool searching);

  /// Whether the row belongs to the suite: a grid scenario, or (when searching) the closed loop of a
  /// search group at the row's horizon.
  [[nodiscard]] bool knows(const ResultRecord& row) const;
  /// Sort key of a row: grid rank, then search group and horizon; unknown rows last.
  [[nodiscard]] std::tuple<int, std::size_t, int> rank(const ResultRecord& row) const;
  [[nodiscard]] const std::set<std::string>& grid_ids() const { return grid_ids_; }

 private:
  [[nodiscard]] const Scenario* group_base(const ResultRecord& row) const;

  std::map<std::string, std::size_t> grid_rank_;
  std::set<std::string> grid_ids_;
  std::map<std::string, std::pair<std::size_t, const Scenario*>> groups_;  // key -> (rank, base)
  bool searching_;
};

}  // namespace tcbench::detail
