#include "tcbench/sweep/shard_plan.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <bit>
#include <map>

#include "tcbench/error.hpp"

namespace tcbench {
namespace {

// Union-find over unit keys: groups a horizon match links become one unit.
class Units {
 public:
  const std::string& find(const std::string& key) {
    auto it = parent_.try_emplace(key, key).first;
    if (it->second == key) return it->first;
    const std::string root = find(it->second);
    it = parent_.find(key);
    it->second = root;
    return parent_.find(root)->first;
  }
  void unite(const std::string& a, const std::string& b) {
    const std::string ra = find(a), rb = find(b);
    if (ra != rb) parent_[std::max(ra, rb)] = std::min(ra, rb);  // the smaller key names the unit
  }

 private:
  std::map<std::string, std::string> parent_;
};

// Estimated work of a closed loop: steps times the horizon (the OCPs' size), in integers so that
// every machine sums to the same plan.
long long loop_work(const Scenario& s, int horizon) {
  return static_cast<long long>(s.closed_loop.steps) * std::max(1, horizon);
}

// A search: the doubling and the bisection over its range take about 2 log2(range) loops, plus the
// verification window, at about a quarter of the range's sum of ends.
long long search_work(const SearchTask& t) {
  const auto range = static_cast<unsigned>(std::max(2, t.range.n_max - t.range.n_min + 1));
  const int loops = 2 * std::bit_width(range) + t.range.verify;
  return loops * loop_work(*t.base, (t.range.n_min + t.range.n_max) / 4);
}

}  // namespace

ShardPlan::ShardPlan(const std::vector<Scenario>& all, const std::vector<SearchGroup>& searches, int count)
    : all_(&all), searches_(&searches), count_(count) {
  if (count < 1) throw Error(fmt::format("a suite cannot be cut into {} shards (need N >= 1)", count));
  Units units;
  for (const auto& g : searches) {
    for (const auto& t : g.tasks) {
      if (t.reference) units.unite(g.key, search_group_key(*t.reference));
    }
  }
  // Without searches every grid scenario is a unit of its own; with them, its group's unit.
  const auto unit_of = [&](const Scenario& s) {
    return searches.empty() ? s.id : units.find(search_group_key(s));
  };
  std::map<std::string, long long> work;
  for (const auto& s : all) work[unit_of(s)] += loop_work(s, s.horizon);
  for (const auto& g : searches) {
    for (const auto& t : g.tasks) work[units.find(g.key)] += search_work(t);
  }
  units_ = work.size();

  std::vector<std::pair<std::string, long long>> order(work.begin(), work.end());
  std::stable_sort(order.begin(), order.end(),
                   [](const auto& a, const auto& b) { return a.second > b.second; });
  std::vector<long long> load(static_cast<std::size_t>(count), 0);
  std::map<std::string, int> shard_of_unit;
  for (const auto& [unit, w] : order) {
    const auto least = std::min_element(load.begin(), load.end());  // the first of equal loads
    *least += w;
    shard_of_unit[unit] = static_cast<int>(least - load.begin());
  }
  for (const auto& s : all) scenario_shard_.push_back(shard_of_unit.at(unit_of(s)));
  for (const auto& g : searches) group_shard_.push_back(shard_of_unit.at(units.find(g.key)));
}

void ShardPlan::check(int index) const {
  if (index < 0 || index >= count_)
    throw Error(fmt::format("shard {}/{} is not valid (need 1 <= K <= N)", index + 1, count_));
}

std::vector<Scenario> ShardPlan::scenarios(int index) const {
  check(index);
  std::vector<Scenario> out;
  for (std::size_t i = 0; i < all_->size(); ++i) {
    if (scenario_shard_[i] == index) out.push_back((*all_)[i]);
  }
  return out;
}

std::vector<const SearchGroup*> ShardPlan::searches(int index) const {
  check(index);
  std::vector<const SearchGroup*> out;
  for (std::size_t i = 0; i < searches_->size(); ++i) {
    if (group_shard_[i] == index) out.push_back(&(*searches_)[i]);
  }
  return out;
}

}  // namespace tcbench
