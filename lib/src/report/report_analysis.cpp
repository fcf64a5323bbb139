#include "report/report_analysis.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>

#include "tcbench/horizon.hpp"

namespace tcbench::detail {

double median(std::vector<double> v) {
  v.erase(std::remove_if(v.begin(), v.end(), [](double x) { return std::isnan(x); }), v.end());
  if (v.empty()) return kMissingNumber;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

std::optional<double> as_optional(double v) {
  if (std::isnan(v)) return std::nullopt;
  return v;
}

std::optional<double> as_optional(std::optional<int> v) {
  if (!v) return std::nullopt;
  return static_cast<double>(*v);
}

std::vector<std::string> report_systems(const ReportData& in) {
  std::set<std::string> set;
  for (const auto& r : in.results) set.insert(r.system);
  for (const auto& [key, h] : in.horizons) set.insert(std::get<0>(key));
  if (in.certificates) {
    for (const auto& c : *in.certificates) set.insert(c.system);
  }
  std::vector<std::string> systems(set.begin(), set.end());
  Order(in.system_labels()).sort(systems);
  return systems;
}

namespace {

std::vector<std::string> terminals_of(const ReportData& in, const Order& order, const std::string& system) {
  std::set<std::string> set;
  for (const auto& r : in.results) {
    if (r.system == system) set.insert(r.terminal);
  }
  for (const auto& [key, h] : in.horizons) {
    if (std::get<0>(key) == system) set.insert(std::get<1>(key));
  }
  if (in.certificates) {
    for (const auto& c : *in.certificates) {
      if (c.system == system) set.insert(c.terminal);
    }
  }
  std::vector<std::string> terminals(set.begin(), set.end());
  order.sort(terminals);
  return terminals;
}

}  // namespace

std::vector<Group> groups_of(const ReportData& in, const Order& terminal_order, const std::string& system) {
  std::vector<Group> groups;
  for (const auto& terminal : terminals_of(in, terminal_order, system)) {
    std::map<std::string, Group> by_profile;
    for (const auto& r : in.results) {
      if (r.system != system || r.terminal != terminal) continue;
      Group& g = by_profile[r.solver_profile];
      g.terminal = terminal;
      g.profile = r.solver_profile;
      if (g.strategy.empty()) g.strategy = r.strategy;
      (r.origin == kSearchOrigin ? g.search_rows : g.rows).push_back(&r);
    }
    if (by_profile.empty()) {
      Group g;
      g.terminal = terminal;
      for (const auto& [key, h] : in.horizons) {
        if (std::get<0>(key) == system && std::get<1>(key) == terminal) g.strategy = h.strategy;
      }
      groups.push_back(std::move(g));
      continue;
    }
    std::vector<std::string> profiles;
    for (const auto& [p, g] : by_profile) profiles.push_back(p);
    profile_order().sort(profiles);
    for (const auto& p : profiles) groups.push_back(std::move(by_profile[p]));
  }
  return groups;
}

std::string group_label(const Group& g, bool with_profile) {
  return with_profile && !g.profile.empty() ? fmt::format("{} ({})", g.terminal, g.profile) : g.terminal;
}

std::string first_profile(const std::vector<Group>& groups) {
  std::vector<std::string> profiles;
  for (const auto& g : groups) {
    if (!g.rows.empty()) profiles.push_back(g.profile);
  }
  if (profiles.empty()) return {};
  profile_order().sort(profiles);
  return profiles.front();
}

namespace {

// The initial states of `g` tested at n, and those that converged there.
std::pair<std::set<std::size_t>, std::set<std::size_t>> states_at(const Group& g, int n) {
  std::set<std::size_t> tested, converged;
  for (const ResultRecord* r : g.rows) {
    if (r->horizon != n) continue;
    tested.insert(r->x0_index);
    if (r->status == ScenarioStatus::kConverged) converged.insert(r->x0_index);
  }
  return {tested, converged};
}

// The common converged set at n over the groups with rows that converged from anything there; empty
// when some such group was not tested at n.
std::set<std::size_t> common_at(const std::vector<Group>& groups, int n) {
  std::optional<std::set<std::size_t>> common;
  for (const auto& g : groups) {
    if (g.rows.empty()) continue;
    const auto [tested, converged] = states_at(g, n);
    if (tested.empty()) return {};
    if (converged.empty()) continue;  // marked "none of n", does not blank the others
    if (!common) {
      common = converged;
      continue;
    }
    std::set<std::size_t> both;
    std::set_intersection(common->begin(), common->end(), converged.begin(), converged.end(),
                          std::inserter(both, both.begin()));
    common = std::move(both);
  }
  return common.value_or(std::set<std::size_t>{});
}

bool all_converged_at(const std::vector<Group>& groups, int n) {
  return std::all_of(groups.begin(), groups.end(), [&](const Group& g) {
    if (g.rows.empty()) return true;
    const auto [tested, converged] = states_at(g, n);
    return !tested.empty() && tested == converged;
  });
}

}  // namespace

std::optional<Comparison> comparison_horizon(const std::vector<Group>& groups,
                                             const std::set<int>& horizons) {
  if (std::all_of(groups.begin(), groups.end(), [](const Group& g) { return g.rows.empty(); })) return {};
  // The largest horizon where everything converged; failing that, the largest where the strategies
  // that converged share the most initial states.
  for (auto it = horizons.rbegin(); it != horizons.rend(); ++it) {
    if (all_converged_at(groups, *it)) return Comparison{*it, common_at(groups, *it), true};
  }
  std::optional<Comparison> best;
  for (auto it = horizons.rbegin(); it != horizons.rend(); ++it) {
    std::set<std::size_t> common = common_at(groups, *it);
    if (!common.empty() && (!best || common.size() > best->initial_states.size()))
      best = Comparison{*it, std::move(common), false};
  }
  return best;
}

namespace {

HorizonMatchRow match_row(const std::string& label, const std::vector<Group>& groups,
                          const std::string& profile, const std::map<std::size_t, double>& reference) {
  HorizonMatchRow row{label, {}, {}, {}, {}};
  for (const auto& g : groups) {
    if (g.terminal != label || g.profile != profile) continue;
    std::map<int, std::map<std::size_t, const ResultRecord*>> by_n;
    for (const ResultRecord* r : g.rows) by_n[r->horizon][r->x0_index] = r;
    for (const auto& [n, rows] : by_n) {
      bool all = true;
      double w = 0.0;
      for (const auto& [x0, ratio] : reference) {
        const auto it = rows.find(x0);
        all = all && it != rows.end() && it->second->status == ScenarioStatus::kConverged &&
              it->second->cost_ratio <= ratio;
        if (it != rows.end()) w = std::max(w, it->second->cost_ratio);
      }
      row.matches[n] = all;
      row.worst[n] = w;
    }
  }
  for (const auto& [n, good] : row.matches) {
    if (good && !row.first) row.first = n;
  }
  for (auto it = row.matches.rbegin(); it != row.matches.rend() && it->second; ++it) row.from_on = it->first;
  return row;
}

}  // namespace

HorizonMatch match_horizons(const HorizonMatchSpec& spec, const std::vector<Group>& groups) {
  HorizonMatch m;
  const std::string profile = first_profile(groups);
  std::size_t reference_rows = 0;
  for (const auto& g : groups) {
    if (g.terminal != spec.terminal || g.profile != profile) continue;
    for (const ResultRecord* r : g.rows) {
      if (r->horizon != spec.horizon) continue;
      ++reference_rows;
      if (r->status == ScenarioStatus::kConverged) m.ratio[r->x0_index] = r->cost_ratio;
    }
  }
  m.reference_converged = !m.ratio.empty() && m.ratio.size() == reference_rows;
  if (!m.reference_converged) return m;
  for (const auto& [x0, ratio] : m.ratio) m.worst = std::max(m.worst, ratio);
  for (const auto& label : spec.terminals) m.rows.push_back(match_row(label, groups, profile, m.ratio));
  return m;
}

namespace {

BoundRow bound_row(const Group& g, int n, double alpha, double vbar) {
  BoundRow row;
  row.horizon = n;
  row.alpha = alpha;
  row.worst_ratio = -std::numeric_limits<double>::infinity();
  for (const ResultRecord* r : g.rows) {
    if (r->horizon != n) continue;
    ++row.total;
    if (r->v_inf <= vbar) ++row.inside_vbar;
    if (r->status != ScenarioStatus::kConverged) continue;
    ++row.converged;
    row.worst_ratio = std::max(row.worst_ratio, r->cost_ratio);
  }
  return row;
}

}  // namespace

std::optional<PerformanceBound> performance_bound(const CertificateRecord& cert, const Group& g) {
  const auto c_e = cert.constant("c_e"), c_delta = cert.constant("c_delta"), gamma = cert.constant("gamma"),
             epsilon = cert.constant("epsilon"), vbar = cert.constant("vbar"),
             n_a = cert.constant("horizon_a"), n_b = cert.constant("horizon_b");
  if (!c_e || !c_delta || !gamma || !epsilon || !vbar) return std::nullopt;
  std::set<int> tested;
  for (const ResultRecord* r : g.rows) tested.insert(r->horizon);
  PerformanceBound bound;
  bound.tested = tested.size();
  for (const int n : tested) {
    double alpha = kMissingNumber;
    try {
      alpha = horizon::seed_performance_alpha(*gamma, *epsilon, *vbar, *c_e, *c_delta, n);
    } catch (const Error&) {
      continue;
    }
    BoundRow row = bound_row(g, n, alpha, *vbar);
    row.applies_b = n_b && n > *n_b;
    row.applies_a = n_a && n > *n_a;
    if (!(alpha > 0.0) && !row.applies_b && !row.applies_a) {
      ++bound.skipped;
      continue;
    }
    bound.rows.push_back(row);
  }
  return bound;
}

}  // namespace tcbench::detail
