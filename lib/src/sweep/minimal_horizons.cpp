#include "tcbench/sweep/minimal_horizons.hpp"

#include <filesystem>
#include <map>
#include <tuple>

#include "tcbench/io/csv.hpp"
#include "tcbench/io/file_text.hpp"
#include "tcbench/sweep/searches.hpp"

namespace tcbench {
namespace {

using GroupKey =
    std::tuple<std::string, std::string, std::string, std::size_t>;  // system, terminal, profile, x0

std::optional<int> theoretical(const std::vector<CertificateRecord>& certificates, const std::string& system,
                               const std::string& terminal) {
  std::optional<int> out;
  for (const auto& c : certificates) {
    if (c.system == system && c.terminal == terminal) out = c.horizon;
  }
  return out;
}

void set_theoretical(HorizonRecord& h, const std::vector<CertificateRecord>& certificates) {
  if (h.goal != "converges") return;
  h.theoretical_horizon = theoretical(certificates, h.system, h.terminal);
  if (h.theoretical_horizon && h.min_horizon) {
    h.conservatism = static_cast<double>(*h.theoretical_horizon) / *h.min_horizon;
  }
}

// A slow loop below the answer (or anywhere, without one) leaves it open to more steps.
void mark_steps_limited(const std::vector<int>& slow, HorizonRecord& h) {
  h.steps_limited = slow_below(slow, h.min_horizon);
}

// The grid's answer for one initial state: verdicts by tested horizon (ascending). The smallest
// converged N from which no larger tested N fails; slow loops neither fail nor count as converged.
void read_off_grid(const std::map<int, GoalVerdict>& verdicts, HorizonRecord& h) {
  std::vector<int> slow;
  for (const auto& [n, v] : verdicts) {
    h.horizons_tested.push_back(n);
    if (v == GoalVerdict::kSlow) slow.push_back(n);
  }
  h.closed_loops = static_cast<int>(verdicts.size());
  for (auto it = verdicts.rbegin(); it != verdicts.rend() && it->second != GoalVerdict::kFailed; ++it) {
    if (it->second == GoalVerdict::kMet) h.min_horizon = it->first;
  }
  if (!h.min_horizon) {
    h.bound = "above_range";
    h.monotonicity = to_string(Monotonicity::kNotChecked);
    mark_steps_limited(slow, h);
    return;
  }
  const auto at = verdicts.find(*h.min_horizon);
  const bool below_tested = at != verdicts.begin() && std::prev(at)->first == *h.min_horizon - 1;
  h.bound = *h.min_horizon == 1 || below_tested ? "exact" : "at_most";
  // A converging horizon below the found one is a goal that is not monotone in N.
  h.monotonicity =
      to_string(std::next(at) == verdicts.end() ? Monotonicity::kNotChecked : Monotonicity::kVerified);
  for (auto it = verdicts.begin(); it != at; ++it) {
    if (it->second != GoalVerdict::kMet) continue;
    h.monotonicity = to_string(Monotonicity::kViolated);
    for (auto f = std::next(it); f != at; ++f) {
      if (f->second == GoalVerdict::kFailed) h.violated_at = f->first;  // the largest failing one below
    }
    break;
  }
  mark_steps_limited(slow, h);
}

// A row with its identifying columns set and every result column at its default.
HorizonRecord identified_row(std::string system, std::string terminal, std::string strategy,
                             std::string profile, std::size_t x0_index, std::string goal,
                             std::string method) {
  HorizonRecord h;
  h.system = std::move(system);
  h.terminal = std::move(terminal);
  h.strategy = std::move(strategy);
  h.solver_profile = std::move(profile);
  h.x0_index = x0_index;
  h.goal = std::move(goal);
  h.method = std::move(method);
  return h;
}

HorizonRecord search_row(const SearchRecord& rec) {
  const Scenario& b = *rec.task->base;
  HorizonRecord h = identified_row(b.system_label, b.terminal_label, b.terminal_name, b.solver_profile,
                                   b.x0_index, rec.task->goal.label(), "search");
  if (rec.reference_failed || !rec.result) {
    h.bound = rec.reference_failed ? "reference_failed" : "incomplete";
    h.monotonicity = to_string(Monotonicity::kNotChecked);
    return h;
  }
  const SearchResult& r = *rec.result;
  h.horizons_tested = r.visited;
  h.closed_loops = static_cast<int>(r.visited.size());
  h.min_horizon = r.found;
  const bool at_n_min = r.found && *r.found == rec.task->range.n_min;
  h.bound = !r.found ? "above_range" : at_n_min && *r.found > 1 ? "at_most" : "exact";
  h.monotonicity = to_string(r.monotonicity);
  h.violated_at = r.violated_at;
  mark_steps_limited(r.slow, h);
  // Nothing found, and loops failed on the model: say so rather than only "above the range".
  if (!r.found && r.non_finite_at) h.bound = std::string(kModelNotFiniteBound);
  return h;
}

}  // namespace

std::vector<HorizonRecord> grid_minimal_horizons(const std::vector<ResultRecord>& results,
                                                 const std::vector<CertificateRecord>& certificates) {
  std::map<GroupKey, std::map<int, GoalVerdict>> groups;  // -> horizon -> its loops' verdict on "converges"
  std::map<GroupKey, std::string> strategy;
  for (const auto& r : results) {
    const GroupKey key{r.system, r.terminal, r.solver_profile, r.x0_index};
    auto& cell = groups[key];
    const GoalVerdict v = verdict(SearchGoal{}, outcome_of(r));
    const auto [it, inserted] = cell.emplace(r.horizon, v);
    // Two loops of one horizon: the worse verdict (a failure over a slow loop over a converged one).
    if (!inserted && v != GoalVerdict::kMet && it->second != GoalVerdict::kFailed) it->second = v;
    strategy[key] = r.strategy;
  }
  std::vector<HorizonRecord> out;
  for (const auto& [key, converged] : groups) {
    HorizonRecord h = identified_row(std::get<0>(key), std::get<1>(key), strategy[key], std::get<2>(key),
                                     std::get<3>(key), "converges", "grid");
    read_off_grid(converged, h);
    set_theoretical(h, certificates);
    out.push_back(std::move(h));
  }
  return out;
}

std::vector<HorizonRecord> minimal_horizons(const SuiteSpec& spec, const std::vector<Scenario>& all,
                                            const std::vector<ResultRecord>& results,
                                            const std::vector<CertificateRecord>& certificates) {
  const std::vector<SearchGroup> groups = plan_searches(spec, all);
  if (groups.empty()) return grid_minimal_horizons(results, certificates);
  KnownOutcomes known;
  for (const auto& r : results) known[r.scenario_id] = outcome_of(r);
  std::vector<HorizonRecord> out;
  for (const SearchRecord& rec : replay_searches(groups, known)) {
    if (!rec.result && !rec.reference_failed) continue;  // this shard did not run that search
    HorizonRecord h = search_row(rec);
    set_theoretical(h, certificates);
    out.push_back(std::move(h));
  }
  return out;
}

void write_horizons_csv(const std::string& dir_name, const SuiteSpec* spec,
                        const std::vector<Scenario>& all) {
  const std::filesystem::path dir(dir_name);
  const auto results = read_result_records(read_csv_file((dir / "results.csv").string()));
  std::vector<CertificateRecord> certificates;
  if (std::filesystem::exists(dir / "certificates.csv")) {
    certificates = read_certificate_records(read_csv_file((dir / "certificates.csv").string()));
  }
  (void)write_horizons_file(dir_name, spec != nullptr ? minimal_horizons(*spec, all, results, certificates)
                                                      : grid_minimal_horizons(results, certificates));
}

std::vector<HorizonRecord> write_horizons_file(const std::string& dir,
                                               const std::vector<HorizonRecord>& rows) {
  const std::filesystem::path path = std::filesystem::path(dir) / "horizons.csv";
  const CsvTable table = horizons_table(rows, path.string());
  write_file_text(path, csv_text(table));
  return read_horizon_records(table);
}

}  // namespace tcbench
