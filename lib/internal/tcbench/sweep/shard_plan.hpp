#pragma once
/// \file sweep/shard_plan.hpp
/// How a suite's work is cut into shards (`tcbench run --shard K/N`, docs/distributed.md), so that
/// no closed loop runs in two shards: the closed loops of all N shards are those of one unsharded
/// run, each once.
///
/// The unit of work is what must stay together:
///   * without minimal-horizon searches, one grid scenario;
///   * with searches, one search group (system, terminal, solver profile, initial state) with every
///     grid scenario of that group, since the search reuses them; groups a horizon match links (the
///     reference loop of one terminal is a grid scenario of another terminal's group) form one unit.
/// Units are dealt out longest first, each to the shard with the least estimated work so far (the
/// closed-loop steps times the horizon; a search counts as the loops a bisection over its range
/// usually needs), ties to the lower shard and, among equal units, by key. The plan depends only on
/// the suite's content and N, so every machine computes the same slices; a suite with fewer units
/// than shards leaves some shards empty.

#include <cstddef>
#include <string>
#include <vector>

#include "tcbench/suite/scenario.hpp"
#include "tcbench/sweep/searches.hpp"

namespace tcbench {

class ShardPlan {
 public:
  /// The plan of `all` (the suite's grid, in expansion order) and `searches` (plan_searches of the
  /// same suite; they must outlive the plan) over `count` >= 1 shards. Throws tcbench::Error on a
  /// count below 1.
  ShardPlan(const std::vector<Scenario>& all, const std::vector<SearchGroup>& searches, int count);

  [[nodiscard]] int count() const { return count_; }
  /// Units of work in the suite (at most this many shards get work).
  [[nodiscard]] std::size_t units() const { return units_; }
  /// The grid scenarios of shard `index` (0-based), in expansion order.
  [[nodiscard]] std::vector<Scenario> scenarios(int index) const;
  /// The search groups of shard `index`, in the suite's order.
  [[nodiscard]] std::vector<const SearchGroup*> searches(int index) const;
  /// The 0-based shard of grid scenario `all[i]`.
  [[nodiscard]] int shard_of_scenario(std::size_t i) const { return scenario_shard_[i]; }

 private:
  void check(int index) const;

  const std::vector<Scenario>* all_;
  const std::vector<SearchGroup>* searches_;
  int count_;
  std::size_t units_ = 0;
  std::vector<int> scenario_shard_;  // by index into *all_
  std::vector<int> group_shard_;     // by index into *searches_
};

}  // namespace tcbench
