#pragma once
/// \file sweep/sweeper.hpp
/// Runs the scenarios of a suite in parallel (oneTBB) and streams one results.csv row per finished
/// scenario (docs/metrics.md), then writes certificates.csv, horizons.csv, environment.json, the
/// suite echo and the curve tables. Library code: progress goes to a SweepObserver, never to a terminal.
///
/// Guarantees: every finished scenario's row is flushed to results.csv before the next one starts
/// on that thread; a stop request (e.g. SIGINT) lets in-flight scenarios finish and starts no new
/// ones; `resume` skips every scenario whose id is already in results.csv, except the run's rows
/// without a result (`error`, `crashed`), which it removes first and runs again (`rerun_failed`;
/// sweep/failed_rows.hpp says which rows a run answers for and how the removal is safe from a kill at
/// any moment: every other row stays byte for byte). Results do not depend on
/// the number of threads (timing columns aside): each scenario owns its solver history, and the
/// final results.csv is rewritten in expansion order once the sweep completes.

#include <atomic>
#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "tcbench/io/directory_lock.hpp"
#include "tcbench/report/report_inputs.hpp"
#include "tcbench/suite/scenario.hpp"
#include "tcbench/suite/suite.hpp"
#include "tcbench/sweep/minimal_horizons.hpp"
#include "tcbench/usable_cpus.hpp"

namespace tcbench {

struct SweepOptions {
  std::string out_dir;
  /// Scenarios solved at once (threads, or worker processes); 0 = the CPUs this process may use
  /// (usable_cpus.hpp: affinity mask, cgroup quota, SLURM_CPUS_PER_TASK, the smallest of them).
  int jobs = 0;
  /// Deterministic slice K/N (0-based index here) of the suite's work, cut by sweep/shard_plan.hpp.
  int shard_index = 0;
  int shard_count = 1;
  bool resume = false;
  /// With `resume`: the `error` and `crashed` rows of this run are removed from results.csv before
  /// anything runs and run again (a search replays without them, as if never run). False: they stay
  /// as finished rows (`tcbench run --keep-failed`).
  bool rerun_failed = true;
  /// Timing mode: one worker thread, every closed loop repeated `timing_repeats` times and the
  /// per-scenario median solve times taken over the repeats (results are identical across repeats).
  bool timing = false;
  int timing_repeats = 3;
  bool write_trajectories = true;
  /// Checked before each scenario starts; set it (from a signal handler) to stop cleanly.
  const std::atomic<bool>* stop = nullptr;
  /// Source tree for the environment manifest's git commit, and the build type (may be empty).
  std::string source_dir;
  std::string build_type;
  /// Text of the suite file, copied to DIR/suite.toml.
  std::string suite_text;
  /// The back end `tcbench run --backend` moved every solver profile of `spec` to (empty: none), for
  /// DIR/shard.json (tcbench/sweep/shard_record.hpp): the suite copy expands to the run's scenarios
  /// only with it.
  std::string backend;
  /// How to start a worker process (sweep/worker.hpp: self_worker_command() for a program whose main
  /// answers kSweepWorkerFlag). Given, the scenarios of the Ipopt back end (whose MUMPS is not
  /// thread-safe) are solved in `jobs` worker processes, one scenario at a time each (except in timing
  /// mode, which solves in this process); empty, every solve runs in this process's threads (Ipopt's
  /// behind one lock).
  std::vector<std::string> worker_command;
  /// A worker that dies or hangs turns its scenario into a `crashed` row; this many in a row stop
  /// the sweep (SweepSummary::stopped_because).
  int max_consecutive_crashes = 3;
};

/// Progress events, called from worker threads (implementations must be thread-safe).
class SweepObserver {
 public:
  virtual ~SweepObserver() = default;
  virtual void on_training(const std::string& /*system*/, const std::string& /*terminal*/) {}
  /// The grid scenarios to run now and the minimal-horizon search groups of this run.
  virtual void on_start(std::size_t /*grid_to_run*/, std::size_t /*skipped*/, std::size_t /*search_groups*/) {
  }
  /// After every closed loop run now (grid or search), with the count so far.
  virtual void on_scenario_done(std::size_t /*done*/, const std::string& /*status*/) {}
  /// After every search group.
  virtual void on_search_group_done(std::size_t /*done*/, std::size_t /*total*/) {}
};

struct SweepSummary {
  std::size_t in_shard = 0;       ///< scenarios of this shard
  std::size_t skipped = 0;        ///< already in results.csv (resume)
  std::size_t run = 0;            ///< run now (grid and search closed loops)
  std::size_t converged = 0;      ///< among those run now
  std::size_t errors = 0;         ///< rows with status "error" among those run now
  std::size_t crashed = 0;        ///< rows with status "crashed" (a worker process died) among those
  std::size_t search_groups = 0;  ///< minimal-horizon search groups of this shard
  /// `error` and `crashed` rows of an earlier run that `resume` removed from results.csv to run again.
  std::size_t rerun = 0;
  /// The rows this run answers for in results.csv once it ends (its shard's grid scenarios and its
  /// searches' closed loops, run now or kept by `resume`), and those of them without a result:
  /// `tcbench run` exits 3 when error_rows + crashed_rows > 0.
  std::size_t result_rows = 0;
  std::size_t error_rows = 0;
  std::size_t crashed_rows = 0;
  /// 1 when --resume found a last row cut off by a crash (no final line feed) and dropped it.
  std::size_t dropped_partial_rows = 0;
  bool interrupted = false;
  /// Why the sweep stopped on its own before it was done (too many crashed workers); empty otherwise.
  /// Every row finished until then is in results.csv, and --resume goes on from there.
  std::string stopped_because;
  double wall_s = 0.0;
  /// Wall time the jobs spent solving (V_inf and closed loops, in workers or threads), summed over
  /// the jobs: solving_s / (threads wall_s) is how busy they were; at one job, 1 - solving_s / wall_s
  /// is the sweep's serial fraction (training, set-up, files), the part more jobs cannot shorten.
  double solving_s = 0.0;
  int threads = 1;
  /// "requested" (SweepOptions::jobs), "timing mode", or the CPU limit that set the default.
  std::string jobs_chosen_by;
  std::vector<CpuLimit> cpu_limits;  ///< what usable_cpus() found
  int worker_processes = 0;          ///< at most this many worker processes solved Ipopt scenarios (0: none)
  std::string timing_mode;           ///< "parallel-throughput" or "serial-timing"
  /// DIR stays locked against other tcbench processes while this summary (or a copy) lives, so that
  /// the caller writes the report under the same lock.
  std::shared_ptr<const DirectoryLock> lock;
  /// What the report is made from, handed over in memory as DIR's files hold it (results.csv in its
  /// final order, horizons.csv, certificates.csv, ...): write_report(DIR, report) writes the report
  /// write_report(DIR) would, without reading the tables back.
  ReportInputs report;
};

/// Throws DirectoryInUse when another process holds DIR (tcbench/io/directory_lock.hpp), IoError when
/// a file cannot be written (the rows written before it stay), and tcbench::Error when DIR cannot be
/// created, when it already holds results and `resume` is false, or, with `resume`, when
/// DIR/results.csv is malformed, has other columns or holds scenarios that are not in `scenarios`
/// (nothing is touched then).
SweepSummary run_sweep(const SuiteSpec& spec, const std::vector<Scenario>& scenarios,
                       const SweepOptions& options, SweepObserver* observer = nullptr);

}  // namespace tcbench
