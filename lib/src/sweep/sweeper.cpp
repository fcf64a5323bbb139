#include "tcbench/sweep/sweeper.hpp"

#include <fmt/format.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>
#include <tbb/task_group.h>

#include <algorithm>
#include <filesystem>
#include <set>

#include "sweep/executor.hpp"
#include "sweep/failed_rows.hpp"
#include "sweep/output_directory.hpp"
#include "sweep/results_file.hpp"
#include "sweep/row_order.hpp"
#include "sweep/run_record.hpp"
#include "sweep/side_files.hpp"
#include "sweep/training.hpp"
#include "tcbench/io/file_text.hpp"
#include "tcbench/report/environment.hpp"
#include "tcbench/stopwatch.hpp"
#include "tcbench/sweep/minimal_horizons.hpp"
#include "tcbench/sweep/searches.hpp"
#include "tcbench/sweep/shard_plan.hpp"
#include "tcbench/systems/catalog.hpp"

namespace tcbench {
namespace fs = std::filesystem;
namespace {

using detail::Executor;
using detail::SweepContext;

int max_state_dim(const SuiteSpec& spec) {
  int n = 0;
  for (const auto& s : spec.systems) n = std::max(n, s.nx);
  return n;
}

// Most expensive first (steps x N: the solves and their size), so that the last scenarios to finish
// are short ones and no core idles at the end behind one long loop; each thread takes the next.
std::vector<const Scenario*> longest_first(std::vector<const Scenario*> todo) {
  std::stable_sort(todo.begin(), todo.end(), [](const Scenario* a, const Scenario* b) {
    return static_cast<long long>(a->closed_loop.steps) * a->horizon >
           static_cast<long long>(b->closed_loop.steps) * b->horizon;
  });
  return todo;
}

void run_grid(const std::vector<const Scenario*>& todo, const SweepContext& c, Executor& ex,
              tbb::task_arena& arena, detail::LoopCounts& counts) {
  const std::vector<const Scenario*> order = longest_first(todo);
  std::atomic<std::size_t> next{0};
  arena.execute([&] {
    tbb::task_group group;
    for (int t = 0; t < arena.max_concurrency(); ++t) {
      group.run([&] {
        for (std::size_t i = next++; i < order.size(); i = next++) {
          if (c.stopping()) {
            counts.interrupted = true;
            return;
          }
          ex.run(*order[i]);
        }
      });
    }
    group.wait();
  });
}

// One search group: its searches in order, each asking the executor for the closed loops it needs.
void run_group(const SearchGroup& g, const SweepContext& c, Executor& ex, const detail::OutcomeStore& store,
               detail::LoopCounts& counts) {
  for (const SearchTask& task : g.tasks) {
    if (task.reference) (void)ex.evaluate(*task.reference);
    const auto goal = resolved_goal(task, store.snapshot());
    if (!goal) continue;  // the reference did not converge: nothing to match
    HorizonSearch search(task.range, *goal);
    while (const auto n = search.next()) {
      if (c.stopping()) {
        counts.interrupted = true;
        return;
      }
      search.record(*n, ex.evaluate(scenario_at(*task.base, *n)));
    }
  }
}

void run_searches(const std::vector<const SearchGroup*>& groups, const SweepContext& c, Executor& ex,
                  const detail::OutcomeStore& store, tbb::task_arena& arena, detail::LoopCounts& counts) {
  std::atomic<std::size_t> done{0};
  arena.execute([&] {
    tbb::parallel_for(
        tbb::blocked_range<std::size_t>(0, groups.size(), 1),
        [&](const tbb::blocked_range<std::size_t>& range) {
          for (std::size_t i = range.begin(); i != range.end(); ++i) {
            if (c.stopping()) {
              counts.interrupted = true;
              return;
            }
            run_group(*groups[i], c, ex, store, counts);
            if (c.observer) c.observer->on_search_group_done(++done, groups.size());
          }
        },
        tbb::simple_partitioner());
  });
}

// The scenarios whose reference cost V_inf the run needs: the grid's to run and every search's.
std::vector<const Scenario*> needing_references(const std::vector<const Scenario*>& todo,
                                                const std::vector<const SearchGroup*>& groups) {
  std::vector<const Scenario*> out = todo;
  for (const SearchGroup* g : groups) {
    for (const auto& t : g->tasks) {
      out.push_back(t.base);
      if (t.reference) out.push_back(&*t.reference);
    }
  }
  return out;
}

// What must be trained: the terminals of the shard's grid scenarios and of its searches (a search
// group's grid scenarios, and a horizon match's reference, may all lie in other shards).
std::vector<Scenario> all_needed(const std::vector<Scenario>& shard,
                                 const std::vector<const SearchGroup*>& groups) {
  std::vector<Scenario> out = shard;
  for (const SearchGroup* g : groups) {
    for (const auto& t : g->tasks) {
      out.push_back(*t.base);
      if (t.reference) out.push_back(*t.reference);
    }
  }
  return out;
}

// The back ends of the profiles the suite runs, in their order, each once.
std::vector<std::string> profile_backends(const SuiteSpec& spec) {
  std::vector<std::string> out;
  for (const auto& name : spec.studies.solver_profiles) {
    const SolverProfile* p = spec.find_solver_profile(name);
    const std::string backend(to_string(p != nullptr ? p->settings.backend : kDefaultOcpBackend));
    if (std::find(out.begin(), out.end(), backend) == out.end()) out.push_back(backend);
  }
  return out;
}

// Side files: always rewritten from the full state, so that a resumed run ends up complete. Returns
// what of them the report reads, as the files hold it.
ReportInputs write_side_files(const SweepContext& c, const detail::Trainings& trainings,
                              const SweepSummary& summary) {
  ReportInputs in;
  in.certificates = detail::write_certificates_csv(c.dir / "certificates.csv", trainings);
  detail::write_curves(c.dir, c.spec, trainings);
  in.quadratic_parts =
      detail::write_quadratic_parts(c.dir / "quadratic_parts.csv", trainings, c.max_nx, c.problems, c.spec);
  if (!c.options.suite_text.empty()) {
    write_file_text(c.dir / "suite.toml", c.options.suite_text);
    in.suite_text = c.options.suite_text;
    in.suite = c.spec;  // as run: what the report takes of it (names, labels, [report]) the copy says too
  }
  if (!c.spec.report.notes_text.empty()) {
    write_file_text(c.dir / "notes.md", c.spec.report.notes_text);
    in.notes_text = c.spec.report.notes_text;
  }
  detail::write_terminal_files(c.dir, c.spec);
  Environment env = collect_environment(summary.threads, summary.timing_mode,
                                        EnvironmentOptions{c.options.source_dir, c.options.build_type});
  env.backends = profile_backends(c.spec);
  env.worker_processes = summary.worker_processes;
  env.jobs_chosen_by = summary.jobs_chosen_by;
  env.cpu_limits = summary.cpu_limits;
  write_environment_file((c.dir / "environment.json").string(), env);
  in.environment = std::move(env);
  return in;
}

// The rows, in results.csv's order, and horizons.csv made from them and the certificates: both from
// memory, as the files hold them.
void add_result_tables(const SweepContext& c, const std::vector<Scenario>& all, ReportInputs& in) {
  in.results = c.results->records();
  in.horizon_records = write_horizons_file(
      c.dir.string(),
      minimal_horizons(c.spec, all, in.results, in.certificates.value_or(std::vector<CertificateRecord>{})));
}

KnownOutcomes known_outcomes(const std::vector<detail::StoredRow>& rows) {
  KnownOutcomes known;
  for (const auto& r : rows) known[r.record.scenario_id] = outcome_of(r.record);
  return known;
}

// A fresh run must not append to another run's results; a resumed one must continue a run of tcbench.
void check_output_usable(const SweepContext& c, const std::string& results_path) {
  if (!c.options.resume && fs::exists(results_path) && fs::file_size(results_path) > 0) {
    throw Error(fmt::format("{} already holds results; pass --resume to continue it or choose another --out",
                            results_path));
  }
  if (c.options.resume) detail::check_resumable_record(c.dir);
}

// The shard's scenarios without a stored outcome, in shard order.
std::vector<const Scenario*> scenarios_to_run(const std::vector<Scenario>& shard, const KnownOutcomes& done) {
  std::vector<const Scenario*> todo;
  for (const auto& s : shard) {
    if (!done.contains(s.id)) todo.push_back(&s);
  }
  return todo;
}

// Says in the summary how many threads solve and why; returns how many CPUs training may use.
int choose_threads(const SweepOptions& options, SweepSummary& summary) {
  const UsableCpus cpus = usable_cpus();
  summary.cpu_limits = cpus.limits;
  summary.threads = options.timing ? 1 : (options.jobs > 0 ? options.jobs : cpus.count);
  summary.jobs_chosen_by =
      options.timing ? "timing mode" : (options.jobs > 0 ? "requested" : cpus.chosen_by());
  summary.timing_mode = options.timing ? "serial-timing" : "parallel-throughput";
  return cpus.count;
}

// The loops' counts into the summary, once every scenario and search has ended.
void count_outcomes(const SweepContext& c, const detail::LoopCounts& counts,
                    const detail::SolveDispatch& solves, std::size_t todo, std::size_t searches,
                    SweepSummary& summary) {
  summary.run = counts.finished.load();
  summary.converged = counts.converged.load();
  summary.errors = counts.errors.load();
  summary.crashed = counts.crashed.load();
  summary.solving_s = solves.solving_s();
  summary.stopped_because = c.abort_reason;
  summary.search_groups = searches;
  summary.interrupted = counts.interrupted.load() || (c.stopping() && summary.run < todo);
}

// Solves the shard's grid scenarios, then its horizon searches, on the summary's threads.
void solve_shard(SweepContext& c, const detail::Trainings& trainings,
                 const std::vector<const Scenario*>& todo, const std::vector<const SearchGroup*>& my_searches,
                 const detail::RowOrder& order, detail::SolveDispatch& solves, detail::OutcomeStore& store,
                 SweepSummary& summary) {
  if (c.observer != nullptr) c.observer->on_start(todo.size(), summary.skipped, my_searches.size());
  tbb::task_arena arena(summary.threads);
  if (solves.has_workers()) summary.worker_processes = summary.threads;
  const detail::References refs(needing_references(todo, my_searches), c, arena, solves);
  detail::LoopCounts counts;
  Executor ex(c, trainings, refs, solves, store, order.grid_ids(), counts);
  run_grid(todo, c, ex, arena, counts);
  if (!c.stopping()) {
    run_searches(my_searches, c, ex, store, arena, counts);
  } else if (!my_searches.empty()) {
    counts.interrupted = true;  // the searches never started
  }
  count_outcomes(c, counts, solves, todo.size(), my_searches.size(), summary);
}

// The side files and the results of the shard, then its run record.
void write_outputs(SweepContext& c, const detail::Trainings& trainings, const std::vector<Scenario>& all,
                   const std::vector<SearchGroup>& searches, const detail::RowOrder& order,
                   const detail::OutcomeStore& store, SweepSummary& summary) {
  summary.report = write_side_files(c, trainings, summary);
  if (!summary.interrupted) c.results->sort(order);
  add_result_tables(c, all, summary.report);
  // Last, so that "complete" means every file of the shard is written.
  const bool ended = !summary.interrupted && summary.stopped_because.empty();
  summary.report.shard = detail::write_run_record(c.dir, c.spec, all, searches, c.options, store.snapshot(),
                                                  ended ? "complete" : "interrupted");
}

}  // namespace

SweepSummary run_sweep(const SuiteSpec& spec, const std::vector<Scenario>& all, const SweepOptions& options,
                       SweepObserver* observer) {
  const Stopwatch watch;
  SweepSummary summary;
  SweepContext c{spec, options, observer, fs::path(options.out_dir), max_state_dim(spec), {}, nullptr,
                 {},   {},      {}};
  // Timing mode measures solves one at a time in this process; otherwise Ipopt solves in workers, the
  // first of which must know this program's systems and strategies: checked before DIR is touched.
  detail::SolveDispatch solves(c, !options.timing);
  const std::string results_path = (c.dir / "results.csv").string();
  detail::OutputDirectory out_dir(c.dir);  // locked before anything in DIR is read or changed
  check_output_usable(c, results_path);
  const std::vector<SearchGroup> searches = plan_searches(spec, all);
  const ShardPlan plan(all, searches, options.shard_count);
  const std::vector<Scenario> shard = plan.scenarios(options.shard_index);
  const std::vector<const SearchGroup*> my_searches = plan.searches(options.shard_index);
  const detail::RowOrder order(all, !searches.empty());
  summary.in_shard = shard.size();
  std::vector<detail::StoredRow> done_rows =
      options.resume ? detail::resumable_rows(results_path, results_header(c.max_nx), order,
                                              summary.dropped_partial_rows)
                     : std::vector<detail::StoredRow>{};
  const detail::RunRows run_rows(shard, my_searches);
  // Before results.csv is opened for appending: the file it appends to is the one without them.
  if (options.resume && options.rerun_failed)
    summary.rerun = detail::remove_failed_rows(results_path, run_rows, done_rows);
  // Opened before the (possibly long) training, so that an unwritable DIR fails at once.
  c.results = std::make_unique<detail::ResultsFile>(results_path, results_header(c.max_nx), done_rows);
  out_dir.keep();
  summary.lock = out_dir.lock();
  std::error_code ec;
  if (options.write_trajectories) fs::create_directories(c.dir / "trajectories", ec);
  detail::OutcomeStore store(known_outcomes(done_rows));
  const KnownOutcomes done = store.snapshot();
  // Until the run ends, its record says so (a killed run leaves it saying "running").
  detail::write_run_record(c.dir, spec, all, searches, options, done, "running");
  const std::vector<const Scenario*> todo = scenarios_to_run(shard, done);
  summary.skipped = shard.size() - todo.size();

  const int usable = choose_threads(options, summary);
  // Every TBB thread of the sweep, training's too, within that count: TBB's own default follows the
  // affinity mask but not a cgroup quota or Slurm's grant, and an arena larger than TBB's limit makes
  // it print a warning on stderr. Timing mode solves on one thread but trains on every usable CPU.
  const tbb::global_control parallelism(tbb::global_control::max_allowed_parallelism,
                                        static_cast<std::size_t>(options.timing ? usable : summary.threads));

  for (const auto& sys : spec.systems) c.problems.push_back(make_problem(sys.name, sys.resolved_params));
  const detail::Trainings trainings =
      detail::train_all(all_needed(shard, my_searches), c.problems, options.stop, observer);

  solve_shard(c, trainings, todo, my_searches, order, solves, store, summary);
  detail::count_result_rows(done_rows, run_rows, summary);

  write_outputs(c, trainings, all, searches, order, store, summary);
  summary.wall_s = watch.wall_s();
  return summary;
}

}  // namespace tcbench
