#include "tcbench/sweep/sweeper.hpp"

#include <fmt/format.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <memory>
#include <set>
#include <thread>

#include "sweep/results_file.hpp"
#include "sweep/side_files.hpp"
#include "sweep/training.hpp"
#include "tcbench/io/file_text.hpp"
#include "tcbench/io/results_schema.hpp"
#include "tcbench/io/trajectory_csv.hpp"
#include "tcbench/ocp/ipopt_solver.hpp"
#include "tcbench/reference.hpp"
#include "tcbench/report/environment.hpp"
#include "tcbench/stopwatch.hpp"
#include "tcbench/sweep/minimal_horizons.hpp"
#include "tcbench/sweep/scenario_runner.hpp"
#include "tcbench/systems/catalog.hpp"

namespace tcbench {
namespace fs = std::filesystem;
namespace {

int max_state_dim(const SuiteSpec& spec) {
  int n = 0;
  for (const auto& s : spec.systems) n = std::max(n, s.nx);
  return n;
}

// What a sweep works with once the output directory is ready.
struct SweepContext {
  const SuiteSpec& spec;
  const SweepOptions& options;
  SweepObserver* observer;
  fs::path dir;
  int max_nx = 0;
  std::vector<Problem> problems;  // one immutable Problem per system, shared by every thread
  std::unique_ptr<detail::ResultsFile> results;
};

// Creates DIR and opens results.csv before the (possibly long) training, so that an unwritable
// DIR fails at once; a directory created here is removed again then.
std::unique_ptr<detail::ResultsFile> open_results(const fs::path& dir, const std::string& path, int max_nx) {
  std::error_code ec;
  const bool dir_existed = fs::exists(dir, ec);
  fs::create_directories(dir, ec);
  if (ec) throw Error(fmt::format("cannot create output directory {}: {}", dir.string(), ec.message()));
  try {
    return std::make_unique<detail::ResultsFile>(path, results_header(max_nx));
  } catch (const Error&) {
    if (!dir_existed) fs::remove_all(dir, ec);
    throw;
  }
}

// V_inf depends on the system, x0, the reference horizon and the solver settings only.
std::string reference_key(const Scenario& s) {
  return fmt::format("{}|{}|{}|{}", s.system_index, s.x0_index, s.reference.horizon, s.solver_profile);
}

// One Ipopt solver per thread and solver profile: Ipopt objects are never shared between threads.
class ThreadSolvers {
 public:
  IpoptOcpSolver& for_scenario(const Scenario& s) {
    auto& slot = solvers_.local()[s.solver_profile];
    if (!slot) slot = std::make_unique<IpoptOcpSolver>(s.solver);
    return *slot;
  }

 private:
  tbb::enumerable_thread_specific<std::map<std::string, std::unique_ptr<IpoptOcpSolver>>> solvers_;
};

// Reference costs V_inf of the scenarios to run, one solve per reference_key, in parallel.
class References {
 public:
  References(const std::vector<const Scenario*>& todo, const SweepContext& c, tbb::task_arena& arena,
             ThreadSolvers& solvers) {
    std::vector<const Scenario*> jobs;
    for (const Scenario* s : todo) {
      if (index_.emplace(reference_key(*s), jobs.size()).second) jobs.push_back(s);
    }
    refs_.resize(jobs.size());
    arena.execute([&] {
      tbb::parallel_for(std::size_t{0}, jobs.size(), [&](std::size_t i) {
        if (c.options.stop && c.options.stop->load()) return;
        const Scenario& s = *jobs[i];
        refs_[i] =
            infinite_horizon_cost(c.problems[s.system_index], solvers.for_scenario(s), s.x0, s.reference);
      });
    });
  }
  [[nodiscard]] const ReferenceResult& of(const Scenario& s) const {
    return refs_[index_.at(reference_key(s))];
  }

 private:
  std::map<std::string, std::size_t> index_;
  std::vector<ReferenceResult> refs_;
};

ResultRecord error_record(const Scenario& s, std::string message, double wall_s) {
  ResultRecord r = scenario_record(s);
  r.message = std::move(message);
  r.scenario_wall_s = wall_s;
  return r;
}

// One scenario, start to row; an exception becomes an error row (a task boundary), the sweep goes on.
ResultRecord run_one(const Scenario& s, const SweepContext& c, const detail::Trainings& trainings,
                     const References& refs, ThreadSolvers& solvers) {
  const detail::Training& t = trainings.of(s);
  if (!t.trained) return error_record(s, "training failed: " + t.error, 0.0);
  const Stopwatch watch;
  try {
    const Problem& p = c.problems[s.system_index];
    const ScenarioRunOptions run{c.options.timing ? std::max(1, c.options.timing_repeats) : 1};
    ScenarioOutcome out = run_scenario(s, p, *t.trained->cost, solvers.for_scenario(s), refs.of(s), run);
    const ReportSpec& report = c.spec.report;
    if (c.options.write_trajectories &&
        (report.all_trajectory_files ||
         report.shows(s.system_label, s.terminal_label, s.horizon, s.x0_index))) {
      write_file_text(c.dir / "trajectories" / (s.id + ".csv"),
                      trajectory_csv(out.loop, TrajectoryColumns::kStatesAndInputs));
    }
    return std::move(out.record);
  } catch (const std::exception& e) {
    return error_record(s, e.what(), watch.wall_s());
  }
}

struct LoopCounts {
  std::atomic<std::size_t> finished{0}, converged{0}, errors{0};
  std::atomic<bool> interrupted{false};
};

void run_closed_loops(const std::vector<const Scenario*>& todo, const SweepContext& c,
                      const detail::Trainings& trainings, tbb::task_arena& arena, LoopCounts& counts) {
  ThreadSolvers solvers;
  const References refs(todo, c, arena, solvers);
  arena.execute([&] {
    tbb::parallel_for(
        tbb::blocked_range<std::size_t>(0, todo.size(), 1),
        [&](const tbb::blocked_range<std::size_t>& range) {
          for (std::size_t i = range.begin(); i != range.end(); ++i) {
            if (c.options.stop && c.options.stop->load()) {
              counts.interrupted = true;
              return;
            }
            const ResultRecord r = run_one(*todo[i], c, trainings, refs, solvers);
            if (r.status == ScenarioStatus::kError) ++counts.errors;
            if (r.converged) ++counts.converged;
            c.results->append(result_fields(r, c.max_nx));
            const std::size_t n = ++counts.finished;
            if (c.observer) c.observer->on_scenario_done(n, todo.size(), std::string(to_string(r.status)));
          }
        },
        tbb::simple_partitioner());
  });
}

// Side files: always rewritten from the full state, so that a resumed run ends up complete.
void write_side_files(const SweepContext& c, const detail::Trainings& trainings,
                      const SweepSummary& summary) {
  detail::write_certificates_csv(c.dir / "certificates.csv", trainings);
  detail::write_curves(c.dir, c.spec, trainings);
  detail::write_quadratic_parts(c.dir / "quadratic_parts.csv", trainings, c.max_nx, c.problems, c.spec);
  if (!c.options.suite_text.empty()) write_file_text(c.dir / "suite.toml", c.options.suite_text);
  if (!c.spec.report.notes_text.empty()) write_file_text(c.dir / "notes.md", c.spec.report.notes_text);
  detail::write_terminal_files(c.dir, c.spec);
  const Environment env = collect_environment(summary.threads, summary.timing_mode,
                                              EnvironmentOptions{c.options.source_dir, c.options.build_type});
  write_environment_file((c.dir / "environment.json").string(), env);
}

}  // namespace

std::vector<Scenario> select_shard(const std::vector<Scenario>& scenarios, int index, int count) {
  if (count < 1 || index < 0 || index >= count) {
    throw Error(fmt::format("shard {}/{} is not valid (need 1 <= K <= N)", index + 1, count));
  }
  std::vector<Scenario> out;
  for (const auto& s : scenarios) {
    if (fnv1a64(s.id) % static_cast<std::uint64_t>(count) == static_cast<std::uint64_t>(index))
      out.push_back(s);
  }
  return out;
}

SweepSummary run_sweep(const SuiteSpec& spec, const std::vector<Scenario>& all, const SweepOptions& options,
                       SweepObserver* observer) {
  const Stopwatch watch;
  SweepSummary summary;
  SweepContext c{spec, options, observer, fs::path(options.out_dir), max_state_dim(spec), {}, nullptr};
  const std::string results_path = (c.dir / "results.csv").string();
  if (!options.resume && fs::exists(results_path) && fs::file_size(results_path) > 0) {
    throw Error(fmt::format("{} already holds results; pass --resume to continue it or choose another --out",
                            results_path));
  }
  const std::vector<Scenario> shard = select_shard(all, options.shard_index, options.shard_count);
  summary.in_shard = shard.size();
  const std::set<std::string> done =
      options.resume
          ? detail::resumable_ids(results_path, results_header(c.max_nx), all, summary.dropped_partial_rows)
          : std::set<std::string>{};
  c.results = open_results(c.dir, results_path, c.max_nx);
  std::error_code ec;
  if (options.write_trajectories) fs::create_directories(c.dir / "trajectories", ec);
  std::vector<const Scenario*> todo;
  for (const auto& s : shard) {
    if (!done.contains(s.id)) todo.push_back(&s);
  }
  summary.skipped = shard.size() - todo.size();

  for (const auto& sys : spec.systems) c.problems.push_back(make_problem(sys.name, sys.resolved_params));
  const detail::Trainings trainings = detail::train_all(shard, c.problems, options.stop, observer);

  const int hw = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  summary.threads = options.timing ? 1 : (options.jobs > 0 ? options.jobs : hw);
  summary.timing_mode = options.timing ? "serial-timing" : "parallel-throughput";
  if (observer) observer->on_start(todo.size(), summary.skipped);
  tbb::task_arena arena(summary.threads);
  LoopCounts counts;
  run_closed_loops(todo, c, trainings, arena, counts);
  summary.run = counts.finished.load();
  summary.converged = counts.converged.load();
  summary.errors = counts.errors.load();
  summary.interrupted =
      counts.interrupted.load() || (options.stop && options.stop->load() && summary.run < todo.size());

  write_side_files(c, trainings, summary);
  if (!summary.interrupted) detail::sort_results(results_path, shard);
  write_horizons_csv(c.dir.string());
  summary.wall_s = watch.wall_s();
  return summary;
}

}  // namespace tcbench
