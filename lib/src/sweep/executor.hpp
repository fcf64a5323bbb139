#pragma once
// How a sweep runs scenarios: the reference costs, and the executor that runs a
// scenario once, appends its row and remembers its outcome for the searches. Private.

#include <tbb/task_arena.h>

#include <atomic>
#include <condition_variable>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <vector>

#include "sweep/results_file.hpp"
#include "sweep/solve_dispatch.hpp"
#include "sweep/training.hpp"
#include "tcbench/ocp/ocp_solver.hpp"
#include "tcbench/reference.hpp"
#include "tcbench/suite/scenario.hpp"
#include "tcbench/sweep/searches.hpp"
#include "tcbench/sweep/sweeper.hpp"

namespace tcbench::detail {

// What a sweep works with once the output directory is ready.
struct SweepContext {
  const SuiteSpec& spec;
  const SweepOptions& options;
  SweepObserver* observer;
  std::filesystem::path dir;
  int max_nx = 0;
  std::vector<Problem> problems;  // one immutable Problem per system, shared by every thread
  std::unique_ptr<ResultsFile> results;
  std::atomic<bool> aborted{false};  // the sweep cannot go on (abort_reason says why)
  std::string abort_reason;
  std::mutex abort_mutex;

  [[nodiscard]] bool stopping() const {
    return aborted.load() || (options.stop != nullptr && options.stop->load());
  }
  // Stops the sweep like a stop request (running scenarios finish), for `reason`; the first one counts.
  void abort(const std::string& reason) {
    const std::lock_guard lock(abort_mutex);
    if (aborted.exchange(true)) return;
    abort_reason = reason;
  }
};

// Reference costs V_inf, one solve per (system, x0, reference horizon, solver profile), in parallel.
class References {
 public:
  References(const std::vector<const Scenario*>& needing, const SweepContext& c, tbb::task_arena& arena,
             SolveDispatch& solves);
  [[nodiscard]] const ReferenceAnswer& of(const Scenario& s) const;

 private:
  std::map<std::string, std::size_t> index_;
  std::vector<ReferenceAnswer> refs_;
};

struct LoopCounts {
  std::atomic<std::size_t> finished{0}, converged{0}, errors{0}, crashed{0};
  std::atomic<bool> interrupted{false};
};

// The outcomes of every closed loop known to the sweep (from results.csv on resume, and as they
// finish), with the ones being run: a scenario asked for twice at once is run once, the second
// caller waits for its outcome.
class OutcomeStore {
 public:
  explicit OutcomeStore(KnownOutcomes known) : known_(std::move(known)) {}
  // The outcome if known; else, when nobody runs it, nothing and the caller must run it (claimed);
  // else waits until whoever runs it has stored it.
  std::optional<LoopOutcome> find_or_claim(const std::string& id);
  void store(const std::string& id, const LoopOutcome& outcome);
  [[nodiscard]] KnownOutcomes snapshot() const;

 private:
  mutable std::mutex mutex_;
  std::condition_variable stored_;
  KnownOutcomes known_;
  std::set<std::string> running_;
};

// Runs scenarios: the closed loop, its results.csv row, its trajectory file, its outcome.
class Executor {
 public:
  Executor(SweepContext& c, const Trainings& trainings, const References& refs, SolveDispatch& solves,
           OutcomeStore& store, const std::set<std::string>& grid_ids, LoopCounts& counts)
      : c_(c),
        trainings_(trainings),
        refs_(refs),
        solves_(solves),
        store_(store),
        grid_ids_(grid_ids),
        counts_(counts) {}

  // A grid scenario not yet in results.csv: runs it.
  void run(const Scenario& s);
  // The outcome of `s`, running it when it is not known yet.
  LoopOutcome evaluate(const Scenario& s);

 private:
  ResultRecord row(const Scenario& s);
  void record(const Scenario& s, const ResultRecord& r);

  SweepContext& c_;
  const Trainings& trainings_;
  const References& refs_;
  SolveDispatch& solves_;
  OutcomeStore& store_;
  const std::set<std::string>& grid_ids_;
  LoopCounts& counts_;
};

}  // namespace tcbench::detail
