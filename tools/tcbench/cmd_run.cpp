// tcbench run SUITE: the sweep. Validates the suite before any work, runs it with progress on stderr,
// stops cleanly on SIGINT/SIGTERM (finished rows are kept; --resume continues), writes the report, and
// exits 3 when rows without a result (error, crashed) remain, which --resume runs again.
#include <fmt/format.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <sstream>

#include "cli_common.hpp"
#include "disk_failure.hpp"
#include "plural.hpp"
#include "tcbench/io/file_text.hpp"
#include "tcbench/report/report.hpp"
#include "tcbench/sweep/sweeper.hpp"
#include "tcbench/sweep/worker.hpp"

namespace tcbench::cli {
namespace {

std::atomic<bool> g_stop{false};
// What the handler prints; filled before the handlers are installed, since a handler may only call
// async-signal-safe functions (write, _exit).
char g_stop_notice[256] = "";
char g_drop_notice[1024] = "";

void write_stderr(const char* text) { (void)!write(STDERR_FILENO, text, std::strlen(text)); }

// First SIGINT/SIGTERM: start no new scenario, let the in-flight ones finish. Second: drop them and
// exit at once. Nothing finished is lost either way: every finished row is already on disk.
extern "C" void on_stop_signal(int signo) {
  if (g_stop.exchange(true)) {
    write_stderr(g_drop_notice);
    _exit(128 + signo);
  }
  write_stderr(g_stop_notice);
}

struct RunArgs {
  std::string suite;
  std::string out;
  int jobs = 0;
  std::string shard;
  bool resume = false;
  bool keep_failed = false;
  bool timing = false;
  int timing_repeats = 3;
  bool quiet = false;
  bool force = false;
  bool no_trajectories = false;
  std::string backend;  ///< --backend: empty = each profile's own
};

// Progress on stderr: a bar on a terminal, one line per 10% otherwise; the grid first, then the
// minimal-horizon searches by group (how many closed loops a search needs is not known in advance).
// Called from worker threads.
class Progress final : public SweepObserver {
 public:
  explicit Progress(bool quiet) : quiet_(quiet), tty_(isatty(STDERR_FILENO) != 0) {}
  void on_training(const std::string& system, const std::string& terminal) override {
    if (!quiet_) fmt::print(stderr, "training {} on {}\n", terminal, system);
  }
  void on_start(std::size_t grid_to_run, std::size_t skipped, std::size_t search_groups) override {
    start_ = std::chrono::steady_clock::now();
    grid_ = grid_to_run;
    if (quiet_) return;
    fmt::print(stderr, "running {} ({} already done)", counted(grid_to_run, "scenario", "scenarios"),
               skipped);
    if (search_groups > 0)
      fmt::print(stderr, ", then {} minimal-horizon search group{}", search_groups,
                 search_groups == 1 ? "" : "s");
    fmt::print(stderr, "\n");
  }
  void on_scenario_done(std::size_t done, const std::string& status) override {
    if (quiet_) return;
    const std::lock_guard<std::mutex> lock(mutex_);
    if (status != "converged") ++not_converged_;
    loops_ = done;
    if (done <= grid_) show("scenarios", done, grid_);
  }
  void on_search_group_done(std::size_t done, std::size_t total) override {
    if (quiet_) return;
    const std::lock_guard<std::mutex> lock(mutex_);
    if (!in_searches_) {
      in_searches_ = true;
      last_decile_ = 0;
      start_ = std::chrono::steady_clock::now();
    }
    show("search groups", done, total);
  }

 private:
  void show(const char* what, std::size_t done, std::size_t total) {
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    const double rate = elapsed > 0 ? static_cast<double>(done) / elapsed : 0.0;
    const double eta = rate > 0 ? static_cast<double>(total - done) / rate : 0.0;
    if (tty_) {
      const int width = 30;
      const int filled = total ? static_cast<int>(width * done / total) : width;
      fmt::print(stderr, "\r[{:<{}}] {}/{} {}  ETA {:.0f}s  closed loops {}, not converged {}",
                 std::string(filled, '#'), width, done, total, what, eta, loops_, not_converged_);
      if (done == total) fmt::print(stderr, "\n");
    } else {
      const std::size_t decile = total ? 10 * done / total : 10;
      if (decile > last_decile_) {
        last_decile_ = decile;
        fmt::print(stderr, "{}% ({}/{} {}), ETA {:.0f}s\n", 10 * decile, done, total, what, eta);
      }
    }
  }

  bool quiet_, tty_;
  std::mutex mutex_;
  std::chrono::steady_clock::time_point start_;
  std::size_t grid_ = 0;
  std::size_t loops_ = 0;
  bool in_searches_ = false;
  std::size_t last_decile_ = 0;
  std::size_t not_converged_ = 0;
};

std::pair<int, int> parse_shard(const std::string& text) {
  int k = 0, n = 0;
  char slash = 0;
  std::istringstream in(text);
  if (!(in >> k >> slash >> n) || slash != '/' || !in.eof() || n < 1 || k < 1 || k > n) {
    throw UsageError(fmt::format("--shard: expected K/N with 1 <= K <= N, got '{}'", text));
  }
  return {k - 1, n};
}

// The closing lines on stderr and the exit status (docs/robustness.md, "Exit status"). The count of
// rows without a result is the last line, printed with --quiet too: what a CI log shows at its end.
int finish(const SweepSummary& s, const ReportResult& report, bool quiet, const std::string& out_dir,
           const std::string& resume_hint) {
  if (!s.stopped_because.empty()) {
    fmt::print(stderr,
               "{}: stopped: {}; {} finished scenarios are saved in {}/results.csv\n"
               "resume with: {}\n",
               program_name(), s.stopped_because, s.run, out_dir, resume_hint);
    return kExitFailure;
  }
  if (s.interrupted) {
    fmt::print(stderr,
               "interrupted: {} of {} scenarios of this run finished and are saved in {}/results.csv\n"
               "resume with: {}\n",
               s.run, s.in_shard - s.skipped, out_dir, resume_hint);
    return kExitInterrupted;
  }
  if (!quiet) {
    fmt::print(
        stderr,
        "{} scenarios run ({} skipped{}), {} converged, {} errors{}, {:.1f} s on {} {} ({}); {:.1f} s of "
        "solving, {:.2f} jobs busy on average\n",
        s.run, s.skipped, s.rerun > 0 ? fmt::format(", {} rerun after an error or a crash", s.rerun) : "",
        s.converged, s.errors, s.crashed > 0 ? fmt::format(", {} crashed", s.crashed) : "", s.wall_s,
        s.threads, s.worker_processes > 0 ? "worker processes" : "threads", s.timing_mode, s.solving_s,
        s.wall_s > 0 ? s.solving_s / s.wall_s : 0.0);
    fmt::print(stderr, "report: {}\n", report.report_path);
  }
  if (s.error_rows + s.crashed_rows == 0) return kExitOk;
  fmt::print(stderr, "{}\n",
             no_result_line(s.error_rows, s.crashed_rows, s.result_rows, out_dir,
                            "rerun them with: " + resume_hint));
  return kExitScenariosFailed;
}

int run_suite(const RunArgs& a) {
  if (a.jobs < 0) throw UsageError(fmt::format("--jobs must be >= 0, got {}", a.jobs));
  if (a.timing_repeats < 1)
    throw UsageError(fmt::format("--timing-repeats must be >= 1, got {}", a.timing_repeats));
  const auto [shard_index, shard_count] = a.shard.empty() ? std::pair<int, int>{0, 1} : parse_shard(a.shard);
  // Parse and validate everything before creating anything.
  SuiteSpec spec = parse_suite_file(a.suite);
  if (!a.backend.empty()) override_backend(spec, a.backend);
  const std::vector<Scenario> scenarios = expand(spec, a.force);
  SweepOptions o;
  // A run on another back end than the suite's must not replace the suite's report in reports/<name>/.
  const bool other_backend = !a.backend.empty() && parse_backend_flag(a.backend) != kDefaultOcpBackend;
  o.out_dir = !a.out.empty() ? a.out : "reports/" + spec.name + (other_backend ? "-" + a.backend : "");
  o.jobs = a.jobs;
  o.shard_index = shard_index;
  o.shard_count = shard_count;
  o.resume = a.resume;
  o.rerun_failed = !a.keep_failed;
  o.timing = a.timing;
  o.timing_repeats = a.timing_repeats;
  o.write_trajectories = !a.no_trajectories;
  o.stop = &g_stop;
  o.source_dir = TCBENCH_SOURCE_DIR;
  o.build_type = TCBENCH_BUILD_TYPE;
  o.suite_text = read_file_text(a.suite).value_or(std::string());  // parsed above, so readable
  o.worker_command = self_worker_command();
  if (!a.backend.empty()) o.backend = std::string(to_string(parse_backend_flag(a.backend)));
  // The copy stays verbatim (the report echoes it); what --backend changed is said in its first line.
  if (!a.backend.empty()) {
    o.suite_text = fmt::format("# run with {} run --backend {}: every solver profile on that back end\n{}",
                               program_name(), a.backend, o.suite_text);
  }

  const std::string resume_hint = fmt::format("{} run {} --out {} --resume{}{}", program_name(), a.suite,
                                              o.out_dir, a.backend.empty() ? "" : " --backend " + a.backend,
                                              a.shard.empty() ? "" : " --shard " + a.shard);
  fmt::format_to_n(
      g_stop_notice, sizeof g_stop_notice - 1,
      "\nstopping: no new scenarios; waiting for the running ones (signal again to drop them)\n");
  fmt::format_to_n(g_drop_notice, sizeof g_drop_notice - 1,
                   "stopped: running scenarios dropped; finished ones are saved in {}/results.csv\n"
                   "resume with: {}\n",
                   o.out_dir, resume_hint);
  std::signal(SIGINT, on_stop_signal);
  std::signal(SIGTERM, on_stop_signal);
  Progress progress(a.quiet);
  const SweepSummary s = saving_rows_on_failure(o.out_dir, resume_hint,
                                                [&] { return run_sweep(spec, scenarios, o, &progress); });
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
  if (s.dropped_partial_rows > 0) {
    fmt::print(stderr, "resume: dropped an unfinished last row of {}/results.csv (cut off by a crash)\n",
               o.out_dir);
  }

  const ReportResult report = saving_rows_on_failure(
      o.out_dir, resume_hint, [&] { return write_report(o.out_dir, s.report, ReportOptions{}); });
  return finish(s, report, a.quiet, o.out_dir, resume_hint);
}

}  // namespace

Runner add_run_command(CLI::App& app) {
  auto a = std::make_shared<RunArgs>();
  auto* cmd = app.add_subcommand("run", "Run a suite of scenarios and write CSV and Markdown reports");
  cmd->add_option("suite", a->suite, "Suite file (TOML, see docs/suite-format.md)")->required();
  cmd->add_option("--out", a->out, "Output directory (default reports/<suite name>/)");
  cmd->add_option(
      "--jobs,-j", a->jobs,
      "Scenarios solved at once (default: the CPUs this process may use: affinity mask, cgroup quota, "
      "SLURM_CPUS_PER_TASK); Ipopt's in worker processes, others in threads");
  cmd->add_option("--shard", a->shard, "Run only the deterministic slice K/N");
  cmd->add_flag("--resume", a->resume,
                "Skip scenarios already in DIR/results.csv; its error and crashed rows run again");
  cmd->add_flag("--keep-failed", a->keep_failed, "With --resume: keep error and crashed rows as they are")
      ->needs("--resume");
  cmd->add_flag("--timing", a->timing, "Timing mode: one solver thread, repeated runs");
  cmd->add_option("--timing-repeats", a->timing_repeats, "Repeats per scenario in timing mode")
      ->capture_default_str();
  cmd->add_flag("--quiet,-q", a->quiet, "No progress output");
  cmd->add_flag("--force", a->force, "Run a grid larger than the suite's max_scenarios");
  cmd->add_flag("--no-trajectories", a->no_trajectories, "Do not write trajectories/<id>.csv");
  cmd->add_option("--backend", a->backend, "Run every solver profile on this OCP back end: ipopt or riccati");
  cmd->footer(
      "Exit status: 0 every scenario ran to a result (not_converged, stopped, ... are results); 1 I/O "
      "failure, or stopped by crashed workers in a row; 2 usage or input error; 3 done, but error or "
      "crashed rows remain (the last line counts them; --resume runs them again); 130 interrupted.");
  return [a] { return run_suite(*a); };
}

}  // namespace tcbench::cli
