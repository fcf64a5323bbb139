#pragma once
// Where the solves of a sweep run. A back end that is thread-safe (riccati) solves on the calling
// thread, with that thread's own solver. The Ipopt back end's MUMPS is not thread-safe, so with
// more than one job and a worker command each job goes to a worker process of its own
// (sweep/worker_process.hpp), one scenario at a time; the calling thread waits for the answer. A
// worker that dies or runs past its deadline turns its scenario into a `crashed` row and is
// replaced; after max_consecutive_crashes in a row the sweep stops (SweepContext::abort). Private.

#include <tbb/enumerable_thread_specific.h>

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "sweep/scenario_row.hpp"
#include "sweep/worker_process.hpp"
#include "tcbench/io/results_schema.hpp"
#include "tcbench/ocp/ocp_solver.hpp"
#include "tcbench/reference.hpp"
#include "tcbench/suite/scenario.hpp"
#include "tcbench/terminal/strategy.hpp"

namespace tcbench::detail {

struct SweepContext;

// One solver per thread and solver profile, of the profile's back end: solvers own mutable workspace
// and are never shared between threads (the Ipopt back end's MUMPS calls take their own lock).
class ThreadSolvers {
 public:
  OcpSolver& for_scenario(const Scenario& s);

 private:
  tbb::enumerable_thread_specific<ProfileSolvers> solvers_;
};

// V_inf of a scenario's initial state, or why there is none to use. A solver status is a result (a
// V_inf that no ratio can use: the rows say v_inf_status); a worker that crashed while it solved it,
// or a solve that raised, is not: then `lost` is that status (`crashed`, `error`) and `why` says how,
// and the rows that need it become rows of that status (no closed loop runs), which the exit status
// counts and --resume runs again.
struct ReferenceAnswer {
  ReferenceResult result;
  std::optional<ScenarioStatus> lost;
  std::string why;
};

class SolveDispatch {
 public:
  /// Worker processes when `use_workers` and the context's options give a worker command: then the
  /// first one starts here and must know every system and strategy this process registered
  /// (sweep/worker_handshake.hpp). Throws tcbench::Error with one line when it does not, or when it
  /// ends before it says what it knows: construct this before the sweep changes anything.
  SolveDispatch(SweepContext& c, bool use_workers);

  /// V_inf of the scenario's initial state.
  ReferenceAnswer reference(const Scenario& s);
  /// The scenario's row, its trajectory written to `trajectory_file` first unless that is empty.
  /// Throws IoError when a file cannot be written (the sweep stops; a failed loop is a row).
  ResultRecord row(const Scenario& s, const TrainedTerminal& trained, const ReferenceResult& reference,
                   const std::filesystem::path& trajectory_file);
  /// Wall time spent in reference() and row() so far, summed over the threads calling them: what the
  /// sweep spent solving (in a worker or in this process), against which its serial part shows.
  [[nodiscard]] double solving_s() const { return 1e-9 * static_cast<double>(solving_ns_.load()); }
  /// Whether worker processes are in use at all.
  [[nodiscard]] bool has_workers() const { return !command_.empty(); }

 private:
  [[nodiscard]] bool in_worker(const Scenario& s) const;
  [[nodiscard]] int repeats() const;
  ScenarioRow row_in_worker(const Scenario& s, const TrainedTerminal& trained,
                            const ReferenceResult& reference, bool with_trajectory);
  // The answer to `job` from an idle worker (a new one if none is idle); nothing when the worker
  // crashed, with `failure` saying how.
  // `trained`, when given, is sent along to a worker that does not hold it yet.
  std::optional<nlohmann::json> call(const Scenario& s, nlohmann::json job, double timeout_s,
                                     std::string& failure, const TrainedTerminal* trained);
  void count_crash(const Scenario& s, const std::string& failure);
  // A new worker that said what it knows and knows what this process does; throws tcbench::Error
  // saying why not.
  std::unique_ptr<WorkerProcess> start_worker() const;

  SweepContext& c_;
  std::vector<std::string> command_;
  nlohmann::json registrations_;  // this process's, which every worker must match
  ThreadSolvers solvers_;
  std::mutex idle_mutex_;
  std::vector<std::unique_ptr<WorkerProcess>> idle_;
  std::atomic<int> crashes_in_row_{0};
  std::atomic<std::int64_t> solving_ns_{0};
};

}  // namespace tcbench::detail
