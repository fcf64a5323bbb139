#include "sweep/executor.hpp"

#include <fmt/format.h>
#include <tbb/parallel_for.h>

#include "tcbench/error.hpp"
#include "tcbench/io/file_text.hpp"
#include "tcbench/io/io_error.hpp"
#include "tcbench/io/trajectory_csv.hpp"
#include "tcbench/ocp/ocp_solver.hpp"
#include "tcbench/stopwatch.hpp"
#include "tcbench/sweep/scenario_runner.hpp"

namespace tcbench::detail {
namespace {

// V_inf depends on the system, x0, the reference horizon and the solver settings only.
std::string reference_key(const Scenario& s) {
  return fmt::format("{}|{}|{}|{}", s.system_index, s.x0_index, s.reference.horizon, s.solver_profile);
}

ResultRecord error_record(const Scenario& s, std::string message, double wall_s) {
  ResultRecord r = scenario_record(s);
  r.message = std::move(message);
  r.scenario_wall_s = wall_s;
  return r;
}

}  // namespace

OcpSolver& ThreadSolvers::for_scenario(const Scenario& s) {
  auto& slot = solvers_.local()[s.solver_profile];
  if (!slot) slot = make_ocp_solver(s.solver);
  return *slot;
}

References::References(const std::vector<const Scenario*>& needing, const SweepContext& c,
                       tbb::task_arena& arena, ThreadSolvers& solvers) {
  std::vector<const Scenario*> jobs;
  for (const Scenario* s : needing) {
    if (index_.emplace(reference_key(*s), jobs.size()).second) jobs.push_back(s);
  }
  refs_.resize(jobs.size());
  arena.execute([&] {
    tbb::parallel_for(std::size_t{0}, jobs.size(), [&](std::size_t i) {
      if (c.stopping()) return;
      const Scenario& s = *jobs[i];
      refs_[i] =
          infinite_horizon_cost(c.problems[s.system_index], solvers.for_scenario(s), s.x0, s.reference);
    });
  });
}

const ReferenceResult& References::of(const Scenario& s) const { return refs_[index_.at(reference_key(s))]; }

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

// One scenario, start to row; an exception becomes an error row (a task boundary), the sweep goes on.
ResultRecord Executor::row(const Scenario& s) {
  const Training& t = trainings_.of(s);
  if (!t.trained) return error_record(s, "training failed: " + t.error, 0.0);
  const Stopwatch watch;
  try {
    const Problem& p = c_.problems[s.system_index];
    const ScenarioRunOptions run{c_.options.timing ? std::max(1, c_.options.timing_repeats) : 1};
    ScenarioOutcome out = run_scenario(s, p, *t.trained->cost, solvers_.for_scenario(s), refs_.of(s), run);
    const ReportSpec& report = c_.spec.report;
    if (c_.options.write_trajectories &&
        (report.all_trajectory_files ||
         report.shows(s.system_label, s.terminal_label, s.horizon, s.x0_index))) {
      write_file_text(c_.dir / "trajectories" / (s.id + ".csv"),
                      trajectory_csv(out.loop, TrajectoryColumns::kStatesAndInputs));
    }
    return std::move(out.record);
  } catch (const IoError&) {
    throw;  // the disk failed, not the scenario: the sweep stops (the CLI says what is safe)
  } catch (const std::exception& e) {
    return error_record(s, e.what(), watch.wall_s());
  }
}

void Executor::record(const Scenario& s, const ResultRecord& r) {
  if (r.status == ScenarioStatus::kError) ++counts_.errors;
  if (r.converged) ++counts_.converged;
  c_.results->append(result_fields(r, c_.max_nx));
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
