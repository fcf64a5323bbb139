#include "sweep/executor.hpp"

#include <fmt/format.h>
#include <tbb/parallel_for.h>

#include "sweep/scenario_row.hpp"
#include "tcbench/error.hpp"

namespace tcbench::detail {
namespace {

// V_inf depends on the system, x0, the reference horizon and the solver settings only.
std::string reference_key(const Scenario& s) {
  return fmt::format("{}|{}|{}|{}", s.system_index, s.x0_index, s.reference.horizon, s.solver_profile);
}

}  // namespace

References::References(const std::vector<const Scenario*>& needing, const SweepContext& c,
                       tbb::task_arena& arena, SolveDispatch& solves) {
  std::vector<const Scenario*> jobs;
  for (const Scenario* s : needing) {
    if (index_.emplace(reference_key(*s), jobs.size()).second) jobs.push_back(s);
  }
  refs_.resize(jobs.size());
  arena.execute([&] {
    tbb::parallel_for(std::size_t{0}, jobs.size(), [&](std::size_t i) {
      if (c.stopping()) return;
      const Scenario& s = *jobs[i];
      refs_[i] = solves.reference(s);
    });
  });
}

const ReferenceAnswer& References::of(const Scenario& s) const { return refs_[index_.at(reference_key(s))]; }

std::optional<LoopOutcome> OutcomeStore::find_or_claim(const std::string& id) {
  std::unique_lock lock(mutex_);
  while (true) {
    if (const auto it = known_.find(id); it != known_.end()) return it->second;
    if (running_.insert(id).second) return std::nullopt;  // the caller runs it
    stored_.wait(lock);
  }
}

void OutcomeStore::store(const std::string& id, const LoopOutcome& outcome) {
  {
    const std::lock_guard lock(mutex_);
    known_[id] = outcome;
    running_.erase(id);
  }
  stored_.notify_all();
}

KnownOutcomes OutcomeStore::snapshot() const {
  const std::lock_guard lock(mutex_);
  return known_;
}

// One scenario, start to row (sweep/scenario_row.hpp), where its back end solves (SolveDispatch).
ResultRecord Executor::row(const Scenario& s) {
  const Training& t = trainings_.of(s);
  if (!t.trained) return error_record(s, "training failed: " + t.error, 0.0);
  const ReferenceAnswer& reference = refs_.of(s);
  if (reference.lost) {  // no V_inf to compare with: the row is the reference's failure
    ResultRecord r = error_record(s, "reference V_inf not computed: " + reference.why, 0.0);
    r.status = *reference.lost;
    return r;
  }
  const ReportSpec& report = c_.spec.report;
  const bool keeps_trajectory =
      c_.options.write_trajectories &&
      (report.all_trajectory_files || report.shows(s.system_label, s.terminal_label, s.horizon, s.x0_index));
  return solves_.row(s, *t.trained, reference.result,
                     keeps_trajectory ? c_.dir / "trajectories" / (s.id + ".csv") : std::filesystem::path());
}

void Executor::record(const Scenario& s, const ResultRecord& r) {
  if (r.status == ScenarioStatus::kError) ++counts_.errors;
  if (r.status == ScenarioStatus::kCrashed) ++counts_.crashed;
  if (r.converged) ++counts_.converged;
  c_.results->append(r, c_.max_nx);
  store_.store(s.id, outcome_of(r));
  const std::size_t n = ++counts_.finished;
  if (c_.observer) c_.observer->on_scenario_done(n, std::string(to_string(r.status)));
}

void Executor::run(const Scenario& s) {
  if (store_.find_or_claim(s.id)) return;  // a search of this run has it already
  record(s, row(s));
}

LoopOutcome Executor::evaluate(const Scenario& s) {
  if (const auto known = store_.find_or_claim(s.id)) return *known;
  // A closed loop of a grid point is a grid row whoever asks for it; only the others are search rows.
  Scenario tagged = s;
  tagged.from_search = !grid_ids_.contains(s.id);
  ResultRecord r = row(tagged);
  record(tagged, r);
  return outcome_of(r);
}

}  // namespace tcbench::detail
