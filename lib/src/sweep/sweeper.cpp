#include "tcbench/sweep/sweeper.hpp"

#include <fmt/format.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <string_view>
#include <thread>

#include <unistd.h>

#include "tcbench/closed_loop.hpp"
#include "tcbench/ocp/ipopt_solver.hpp"
#include "tcbench/reference.hpp"
#include "tcbench/report/csv.hpp"
#include "tcbench/report/environment.hpp"
#include "tcbench/stopwatch.hpp"
#include "tcbench/systems/catalog.hpp"

namespace tcbench {
namespace fs = std::filesystem;
namespace {

std::string num(double v) { return std::isfinite(v) ? format_number(v) : std::string(); }
std::string boolean(bool b) { return b ? "true" : "false"; }

int max_state_dim(const SuiteSpec& spec) {
  int n = 0;
  for (const auto& s : spec.systems) n = std::max(n, s.nx);
  return n;
}

// Appends rows to a CSV file, one flushed line per row, from any thread.
class RowSink {
 public:
  RowSink(const std::string& path, const std::vector<std::string>& header) {
    const bool fresh = !fs::exists(path) || fs::file_size(path) == 0;
    file_ = std::fopen(path.c_str(), "a");
    if (file_ == nullptr) throw Error(fmt::format("cannot open {} for writing", path));
    if (fresh) write(header);
  }
  ~RowSink() {
    if (file_ != nullptr) std::fclose(file_);
  }
  RowSink(const RowSink&) = delete;
  RowSink& operator=(const RowSink&) = delete;

  void write(const std::vector<std::string>& fields) {
    const std::string line = csv_line(fields);
    const std::lock_guard<std::mutex> lock(mutex_);
    std::fputs(line.c_str(), file_);  // csv_line ends the record
    // On disk before the next scenario starts: a crash or kill loses at most the rows in flight.
    std::fflush(file_);
    ::fsync(::fileno(file_));
  }

 private:
  std::FILE* file_ = nullptr;
  std::mutex mutex_;
};

struct Training {
  std::string system_label, terminal_label, strategy;
  std::shared_ptr<const TrainedTerminal> trained;
  std::string error;
};

std::string reference_key(const Scenario& s) {
  // V_inf depends on the system, x0, the reference horizon and the solver settings only.
  return fmt::format("{}|{}|{}|{}", s.system_index, s.x0_index, s.reference.horizon, s.solver_profile);
}

void write_text(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw Error(fmt::format("cannot write {}", path.string()));
  out << text;
}

void write_trajectory(const fs::path& path, const ClosedLoopResult& r, const StageCost& cost) {
  std::vector<std::string> header{"k"};
  for (int i = 0; i < r.x.rows(); ++i) header.push_back(fmt::format("x{}", i + 1));
  for (int i = 0; i < r.u.rows(); ++i) header.push_back(fmt::format("u{}", i + 1));
  header.push_back("stage_cost");
  std::string text = csv_line(header);
  for (int k = 0; k < r.x.cols(); ++k) {
    std::vector<std::string> row{std::to_string(k)};
    for (int i = 0; i < r.x.rows(); ++i) row.push_back(num(r.x(i, k)));
    const bool has_input = k < r.u.cols();
    for (int i = 0; i < r.u.rows(); ++i) row.push_back(has_input ? num(r.u(i, k)) : std::string());
    row.push_back(has_input ? num(r.stage_costs(k)) : std::string());
    text += csv_line(row);
  }
  (void)cost;
  write_text(path, text);
}

std::vector<std::string> result_row(const Scenario& s, int max_nx, const ClosedLoopResult* r,
                                    const ReferenceResult* ref, double median_s, double p95_s, double cpu_s,
                                    double wait_s, double wall_s, const std::string& error) {
  std::vector<std::string> row{s.id,
                               s.system_label,
                               s.terminal_label,
                               s.terminal_name,
                               s.solver_profile,
                               std::to_string(s.horizon),
                               std::to_string(s.x0_index)};
  for (int i = 0; i < max_nx; ++i) row.push_back(i < s.x0.size() ? num(s.x0(i)) : std::string());
  row.push_back(std::to_string(s.closed_loop.steps));
  if (r == nullptr) {
    row.insert(row.end(), {"error", "false", "", "", "", "", "", "", "", "", "", error});
  } else {
    const bool ref_ok = ref != nullptr && is_usable(ref->status);
    const double ratio = ref_ok && ref->v_inf > 0 ? r->closed_loop_cost / ref->v_inf : NAN;
    const SolveTimeSummary t = summarize_solves(r->steps);
    row.insert(row.end(),
               {std::string(to_string(r->status)), boolean(r->converged), num(r->closed_loop_cost),
                ref_ok ? num(ref->v_inf) : std::string(),
                ref != nullptr ? std::string(to_string(ref->status)) : std::string(), num(ratio),
                r->first_converged_step >= 0 ? std::to_string(r->first_converged_step) : std::string(),
                num(r->final_state_norm), num(r->max_constraint_violation),
                std::to_string(r->solver_failures), num(t.iterations_median), ""});
  }
  for (double v : {median_s, p95_s, cpu_s, wait_s, wall_s}) row.push_back(num(v));
  return row;
}

// The ids already in results.csv, for --resume, after checking that the file belongs to this suite.
// A row cut off by a crash (no final line feed) was never finished: it is dropped, everything before
// it is kept. Throws, touching nothing, when the file is malformed elsewhere, has another header or
// holds scenarios this suite does not have.
std::set<std::string> resumable_ids(const std::string& path, const std::vector<std::string>& header,
                                    const std::vector<Scenario>& all, std::size_t& dropped_partial_rows) {
  std::set<std::string> ids;
  if (!fs::exists(path)) return ids;
  std::string text;
  {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw Error(fmt::format("{}: cannot read file", path));
    text.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  std::size_t keep = text.size();
  if (!text.empty() && text.back() != '\n') {
    const auto last_lf = text.rfind('\n');
    keep = last_lf == std::string::npos ? 0 : last_lf + 1;
  }
  if (keep == 0) {  // not even a complete header: start afresh
    if (!text.empty()) {
      dropped_partial_rows = 1;
      fs::resize_file(path, 0);
    }
    return ids;
  }
  const CsvTable t = read_csv_string(std::string_view(text).substr(0, keep), path);
  if (t.header != header) {
    throw Error(
        fmt::format("{}: its columns differ from this suite's results (written by another suite or "
                    "tcbench version?); choose another --out",
                    path));
  }
  std::set<std::string> known;
  for (const auto& s : all) known.insert(s.id);
  const std::size_t col = t.require_column("scenario_id");
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    if (!known.contains(t.rows[r][col])) {
      throw Error(
          fmt::format("{}: scenario {} is not in this suite (the suite changed or the directory "
                      "belongs to another one); choose another --out",
                      t.location(r), t.rows[r][col]));
    }
    ids.insert(t.rows[r][col]);
  }
  if (keep < text.size()) {
    dropped_partial_rows = 1;
    fs::resize_file(path, keep);
  }
  return ids;
}

void write_certificates_csv(const fs::path& path, const std::vector<Training>& trainings) {
  std::vector<std::string> names;  // union of constant names, in first-seen order
  for (const auto& t : trainings) {
    if (!t.trained) continue;
    for (const auto& c : t.trained->certificate.constants) {
      if (std::find(names.begin(), names.end(), c.name) == names.end()) names.push_back(c.name);
    }
  }
  std::vector<std::string> header{"system",  "terminal",       "strategy",
                                  "horizon", "horizon_source", "checks_passed"};
  header.insert(header.end(), names.begin(), names.end());
  header.insert(header.end(), {"error", "offline_time_s", "offline_cpu_s"});
  std::string text = csv_line(header);
  for (const auto& t : trainings) {
    std::vector<std::string> row{t.system_label, t.terminal_label, t.strategy};
    if (!t.trained) {
      row.insert(row.end(), {"", "", "false"});
      for (std::size_t i = 0; i < names.size(); ++i) row.emplace_back();
      row.insert(row.end(), {t.error, "", ""});
    } else {
      const Certificate& c = t.trained->certificate;
      row.push_back(c.horizon ? std::to_string(*c.horizon) : std::string());
      row.push_back(c.horizon_source);
      row.push_back(boolean(c.checks_passed()));
      for (const auto& n : names) {
        const auto v = c.get(n);
        row.push_back(v ? num(*v) : std::string());
      }
      row.insert(row.end(), {"", num(t.trained->offline_time_s), num(t.trained->offline_cpu_s)});
    }
    text += csv_line(row);
  }
  write_text(path, text);
}

const Training* find_training(const std::vector<Training>& trainings, const std::string& system,
                              const std::string& terminal) {
  for (const auto& t : trainings) {
    if (t.system_label == system && t.terminal_label == terminal) return &t;
  }
  return nullptr;
}

// One curve table per [[studies.curve]]. A curve that takes its constants from a certificate is written
// only when that terminal was trained here (in this shard) and its certificate has the constants.
void write_curves(const fs::path& dir, const SuiteSpec& spec, const std::vector<Training>& trainings) {
  if (spec.studies.curves.empty()) return;
  fs::create_directories(dir / "curves");
  for (const auto& curve : spec.studies.curves) {
    CurveTable table;
    if (curve.certificate) {
      const Training* t = find_training(trainings, curve.certificate->system, curve.certificate->terminal);
      if (t == nullptr || !t->trained) continue;
      std::map<std::string, double> constants;
      for (const auto& c : t->trained->certificate.constants) constants.emplace(c.name, c.value);
      try {
        table = evaluate_curve(curve, constants);
      } catch (const Error&) {
        continue;  // a missing constant or a point outside the formula's domain: no curve
      }
    } else {
      table = evaluate_curve(curve);
    }
    std::string text = csv_line(table.header);
    for (const auto& row : table.rows) {
      std::vector<std::string> fields;
      for (const double v : row) fields.push_back(num(v));
      text += csv_line(fields);
    }
    write_text(dir / "curves" / (curve.label + ".csv"), text);
  }
}

// The quadratic part of every trained terminal cost at the origin, P = Hessian(V_f)(0) / 2 (for x'Px
// exactly P; for a learned cost the weights of its degree-2 features), one row of P per line.
void write_quadratic_parts(const fs::path& path, const std::vector<Training>& trainings, int max_nx,
                           const std::vector<Problem>& problems, const SuiteSpec& spec) {
  std::vector<std::string> header{"system", "terminal", "strategy", "row"};
  for (int j = 0; j < max_nx; ++j) header.push_back(fmt::format("p{}", j + 1));
  std::string text = csv_line(header);
  for (const auto& t : trainings) {
    if (!t.trained) continue;
    int nx = 0;
    for (std::size_t i = 0; i < spec.systems.size(); ++i) {
      if (spec.systems[i].label == t.system_label) nx = problems[i].nx();
    }
    const Vector zero = Vector::Zero(nx);
    Matrix H = Matrix::Zero(nx, nx);
    t.trained->cost->hessian(zero, H);
    for (int i = 0; i < nx; ++i) {
      std::vector<std::string> row{t.system_label, t.terminal_label, t.strategy, std::to_string(i + 1)};
      for (int j = 0; j < max_nx; ++j) row.push_back(j < nx ? num(0.5 * H(i, j)) : std::string());
      text += csv_line(row);
    }
  }
  write_text(path, text);
}

// Rewrites results.csv with its rows in the order of `order` (ids), rows of unknown ids last in file order.
void sort_results(const std::string& path, const std::vector<Scenario>& order) {
  CsvTable t = read_csv_file(path);
  const auto col = t.column("scenario_id");
  if (!col) return;
  std::map<std::string, std::size_t> rank;
  for (std::size_t i = 0; i < order.size(); ++i) rank.emplace(order[i].id, i);
  std::stable_sort(t.rows.begin(), t.rows.end(), [&](const auto& a, const auto& b) {
    auto ra = rank.find(a[*col]), rb = rank.find(b[*col]);
    const std::size_t ia = ra == rank.end() ? order.size() : ra->second;
    const std::size_t ib = rb == rank.end() ? order.size() : rb->second;
    return ia < ib;
  });
  std::string text = csv_line(t.header);
  for (const auto& row : t.rows) text += csv_line(row);
  const std::string tmp = path + ".tmp";
  write_text(tmp, text);
  fs::rename(tmp, path);
}

}  // namespace

std::vector<std::string> results_header(int max_nx) {
  std::vector<std::string> h{"scenario_id",    "system",  "terminal", "strategy",
                             "solver_profile", "horizon", "x0_index"};
  for (int i = 0; i < max_nx; ++i) h.push_back(fmt::format("x0_{}", i + 1));
  h.insert(h.end(), {"steps", "status", "converged", "closed_loop_cost", "v_inf", "v_inf_status",
                     "cost_ratio", "first_converged_step", "final_state_norm", "max_constraint_violation",
                     "solver_failures", "ipopt_iterations_median", "message", "solve_time_median_s",
                     "solve_time_p95_s", "solve_cpu_median_s", "mumps_wait_s", "scenario_wall_s"});
  return h;
}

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
  const fs::path dir(options.out_dir);
  const std::string results_path = (dir / "results.csv").string();
  if (!options.resume && fs::exists(results_path) && fs::file_size(results_path) > 0) {
    throw Error(fmt::format("{} already holds results; pass --resume to continue it or choose another --out",
                            results_path));
  }
  const std::vector<Scenario> shard = select_shard(all, options.shard_index, options.shard_count);
  summary.in_shard = shard.size();
  const int max_nx = max_state_dim(spec);
  const std::set<std::string> done =
      options.resume ? resumable_ids(results_path, results_header(max_nx), all, summary.dropped_partial_rows)
                     : std::set<std::string>{};
  // Create and open everything that must be writable before the (possibly long) training, so that an
  // unwritable DIR fails at once; a directory created here is removed again then.
  std::error_code ec;
  const bool dir_existed = fs::exists(dir, ec);
  fs::create_directories(dir, ec);
  if (ec) throw Error(fmt::format("cannot create output directory {}: {}", dir.string(), ec.message()));
  std::unique_ptr<RowSink> sink;
  try {
    sink = std::make_unique<RowSink>(results_path, results_header(max_nx));
  } catch (const Error&) {
    if (!dir_existed) fs::remove_all(dir, ec);
    throw;
  }
  if (options.write_trajectories) fs::create_directories(dir / "trajectories", ec);
  std::vector<const Scenario*> todo;
  for (const auto& s : shard) {
    if (!done.contains(s.id)) todo.push_back(&s);
  }
  summary.skipped = shard.size() - todo.size();

  // Problems: one immutable Problem per system, shared by every thread.
  std::vector<Problem> problems;
  for (const auto& sys : spec.systems) problems.push_back(make_problem(sys.name, sys.resolved_params));

  // Train each (system, strategy, options) of the shard once; scenarios share the result read-only.
  std::map<std::string, std::size_t> training_of;
  std::vector<Training> trainings;
  for (const auto& s : shard) {
    // Training can take minutes; a stop request ends it here and the scenario loop starts nothing.
    if (options.stop && options.stop->load()) break;
    if (training_of.contains(s.training_id)) continue;
    training_of.emplace(s.training_id, trainings.size());
    Training t{s.system_label, s.terminal_label, s.terminal_name, nullptr, {}};
    if (observer) observer->on_training(s.system_label, s.terminal_label);
    try {
      t.trained = std::make_shared<const TrainedTerminal>(
          make_strategy(s.terminal_name, s.terminal_options)->train(problems[s.system_index]));
    } catch (const std::exception& e) {
      t.error = e.what();
    }
    trainings.push_back(std::move(t));
  }

  const int hw = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const int threads = options.timing ? 1 : (options.jobs > 0 ? options.jobs : hw);
  summary.threads = threads;
  summary.timing_mode = options.timing ? "serial-timing" : "parallel-throughput";
  if (observer) observer->on_start(todo.size(), summary.skipped);

  tbb::task_arena arena(threads);
  using SolverMap = std::map<std::string, std::unique_ptr<IpoptOcpSolver>>;
  tbb::enumerable_thread_specific<SolverMap> solvers;
  auto solver_for = [&](const Scenario& s) -> IpoptOcpSolver& {
    auto& slot = solvers.local()[s.solver_profile];
    if (!slot) slot = std::make_unique<IpoptOcpSolver>(s.solver);
    return *slot;
  };

  // Reference costs V_inf, one per (system, x0, reference settings, solver profile).
  std::map<std::string, std::size_t> ref_index;
  std::vector<const Scenario*> ref_jobs;
  for (const Scenario* s : todo) {
    if (ref_index.emplace(reference_key(*s), ref_jobs.size()).second) ref_jobs.push_back(s);
  }
  std::vector<ReferenceResult> refs(ref_jobs.size());
  arena.execute([&] {
    tbb::parallel_for(std::size_t{0}, ref_jobs.size(), [&](std::size_t i) {
      if (options.stop && options.stop->load()) return;
      const Scenario& s = *ref_jobs[i];
      refs[i] = infinite_horizon_cost(problems[s.system_index], solver_for(s), s.x0, s.reference);
    });
  });

  std::atomic<std::size_t> finished{0}, converged{0}, errors{0};
  std::atomic<bool> interrupted{false};
  arena.execute([&] {
    tbb::parallel_for(
        tbb::blocked_range<std::size_t>(0, todo.size(), 1),
        [&](const tbb::blocked_range<std::size_t>& range) {
          for (std::size_t i = range.begin(); i != range.end(); ++i) {
            if (options.stop && options.stop->load()) {
              interrupted = true;
              return;
            }
            const Scenario& s = *todo[i];
            const Training& t = trainings[training_of.at(s.training_id)];
            const Stopwatch scenario_watch;
            std::vector<std::string> row;
            std::string status;
            if (!t.trained) {
              row = result_row(s, max_nx, nullptr, nullptr, NAN, NAN, NAN, NAN, 0.0,
                               "training failed: " + t.error);
              status = "error";
            } else {
              try {
                const Problem& p = problems[s.system_index];
                const int repeats = options.timing ? std::max(1, options.timing_repeats) : 1;
                std::vector<double> medians, p95s, cpus, waits;
                ClosedLoopResult r;
                for (int rep = 0; rep < repeats; ++rep) {
                  // The thread's solver: a closed loop starts with a cold solve, which rebuilds Ipopt's
                  // structures, so nothing from earlier scenarios leaks into this one.
                  r = simulate_closed_loop(p, *t.trained->cost, solver_for(s), s.x0, s.horizon,
                                           s.closed_loop);
                  const SolveTimeSummary ts = summarize_solves(r.steps);
                  medians.push_back(ts.wall_median_s);
                  p95s.push_back(ts.wall_p95_s);
                  cpus.push_back(ts.cpu_median_s);
                  double wait = 0.0;
                  for (const auto& st : r.steps) wait += st.mumps_wait_s;
                  waits.push_back(wait);
                }
                const ReferenceResult& ref = refs[ref_index.at(reference_key(s))];
                row = result_row(s, max_nx, &r, &ref, quantile(medians, 0.5), quantile(p95s, 0.5),
                                 quantile(cpus, 0.5), quantile(waits, 0.5), scenario_watch.wall_s(), "");
                status = std::string(to_string(r.status));
                if (r.converged) ++converged;
                if (options.write_trajectories &&
                    (spec.report.all_trajectory_files ||
                     spec.report.shows(s.system_label, s.terminal_label, s.horizon, s.x0_index))) {
                  write_trajectory(dir / "trajectories" / (s.id + ".csv"), r, p.cost);
                }
              } catch (const std::exception& e) {
                // A task boundary turns an exception into an error row; the sweep goes on.
                row = result_row(s, max_nx, nullptr, nullptr, NAN, NAN, NAN, NAN, scenario_watch.wall_s(),
                                 e.what());
                status = "error";
              }
            }
            if (status == "error") ++errors;
            sink->write(row);
            const std::size_t n = ++finished;
            if (observer) observer->on_scenario_done(n, todo.size(), status);
          }
        },
        tbb::simple_partitioner());
  });
  summary.run = finished.load();
  summary.converged = converged.load();
  summary.errors = errors.load();
  summary.interrupted =
      interrupted.load() || (options.stop && options.stop->load() && summary.run < todo.size());

  // Side files: always rewritten from the full state, so that a resumed run ends up complete.
  write_certificates_csv(dir / "certificates.csv", trainings);
  write_curves(dir, spec, trainings);
  write_quadratic_parts(dir / "quadratic_parts.csv", trainings, max_nx, problems, spec);
  if (!options.suite_text.empty()) write_text(dir / "suite.toml", options.suite_text);
  if (!spec.report.notes_text.empty()) write_text(dir / "notes.md", spec.report.notes_text);
  const Environment env = collect_environment(threads, summary.timing_mode,
                                              EnvironmentOptions{options.source_dir, options.build_type});
  write_environment_file((dir / "environment.json").string(), env);
  if (!summary.interrupted) sort_results(results_path, shard);
  write_horizons_csv(dir.string());
  summary.wall_s = watch.wall_s();
  return summary;
}

void write_horizons_csv(const std::string& dir_name) {
  const fs::path dir(dir_name);
  const CsvTable results = read_csv_file((dir / "results.csv").string());
  auto col = [&](const CsvTable& t, const char* name) { return t.require_column(name); };
  const std::size_t c_sys = col(results, "system"), c_term = col(results, "terminal"),
                    c_strat = col(results, "strategy"), c_h = col(results, "horizon"),
                    c_conv = col(results, "converged"), c_x0 = col(results, "x0_index");
  // (system, terminal) -> horizon -> (all converged so far, x0 indices seen)
  struct Cell {
    bool all_converged = true;
    std::set<std::string> x0s;
  };
  std::map<std::pair<std::string, std::string>, std::map<int, Cell>> grid;
  std::map<std::pair<std::string, std::string>, std::string> strategy;
  std::map<std::pair<std::string, std::string>, std::set<std::string>> x0_sets;
  for (const auto& row : results.rows) {
    const auto key = std::make_pair(row[c_sys], row[c_term]);
    Cell& cell = grid[key][std::stoi(row[c_h])];
    cell.all_converged = cell.all_converged && row[c_conv] == "true";
    cell.x0s.insert(row[c_x0]);
    x0_sets[key].insert(row[c_x0]);
    strategy[key] = row[c_strat];
  }
  std::map<std::pair<std::string, std::string>, std::string> theoretical;
  if (fs::exists(dir / "certificates.csv")) {
    const CsvTable certs = read_csv_file((dir / "certificates.csv").string());
    const auto cs = certs.column("system"), ct = certs.column("terminal"), ch = certs.column("horizon");
    if (cs && ct && ch) {
      for (const auto& row : certs.rows) theoretical[{row[*cs], row[*ct]}] = row[*ch];
    }
  }
  std::string text =
      csv_line({"system", "terminal", "strategy", "initial_states", "horizons_tested", "theoretical_horizon",
                "empirical_min_horizon", "raw_min_horizon", "conservatism"});
  for (const auto& [key, by_h] : grid) {
    const std::size_t n_x0 = x0_sets[key].size();
    std::string tested;
    int raw = -1, empirical = -1;
    // A horizon counts as converged when every initial state of the set converged at it.
    for (auto it = by_h.rbegin(); it != by_h.rend(); ++it) {
      const bool ok = it->second.all_converged && it->second.x0s.size() == n_x0;
      if (!ok) break;
      empirical = it->first;
    }
    for (const auto& [h, cell] : by_h) {
      tested += (tested.empty() ? "" : ";") + std::to_string(h);
      if (raw < 0 && cell.all_converged && cell.x0s.size() == n_x0) raw = h;
    }
    const std::string theo = theoretical.contains(key) ? theoretical[key] : std::string();
    std::string conservatism;
    if (!theo.empty() && empirical > 0) conservatism = format_number(std::stod(theo) / empirical);
    text += csv_line({key.first, key.second, strategy[key], std::to_string(n_x0), tested, theo,
                      empirical > 0 ? std::to_string(empirical) : "", raw > 0 ? std::to_string(raw) : "",
                      conservatism});
  }
  write_text(dir / "horizons.csv", text);
}

}  // namespace tcbench
