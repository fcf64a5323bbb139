#include "sweep/solve_dispatch.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "sweep/executor.hpp"
#include "sweep/scenario_row.hpp"
#include "sweep/worker_handshake.hpp"
#include "sweep/worker_protocol.hpp"
#include "tcbench/io/file_text.hpp"
#include "tcbench/io/results_schema.hpp"
#include "tcbench/stopwatch.hpp"

namespace tcbench::detail {
namespace {

using nlohmann::json;

// A row as a worker sent it (results.csv fields), decoded once by the table's own reader: what the
// sweep records is then what results.csv holds and a resumed run would read.
ResultRecord parse_row(const json& fields, int max_nx) {
  if (!fields.is_array()) throw Error("worker answer: the row is not a list of fields");
  return read_result_fields(fields.get<std::vector<std::string>>(), max_nx, "worker answer");
}

// Adds the wall time of its scope to a sweep's solving time.
class SolvingTime {
 public:
  explicit SolvingTime(std::atomic<std::int64_t>& total) : total_(total) {}
  ~SolvingTime() { total_ += static_cast<std::int64_t>(watch_.wall_s() * 1e9); }
  SolvingTime(const SolvingTime&) = delete;
  SolvingTime& operator=(const SolvingTime&) = delete;

 private:
  std::atomic<std::int64_t>& total_;
  const Stopwatch watch_;
};

}  // namespace

OcpSolver& ThreadSolvers::for_scenario(const Scenario& s) { return solvers_.local().for_scenario(s); }

SolveDispatch::SolveDispatch(SweepContext& c, bool use_workers) : c_(c) {
  // Only a back end that is not thread-safe needs them: a suite whose profiles all run on thread-safe
  // back ends (riccati) starts none.
  const auto& run = c.spec.studies.solver_profiles;
  const bool any_in_workers = std::any_of(run.begin(), run.end(), [&](const std::string& name) {
    const SolverProfile* p = c.spec.find_solver_profile(name);
    return !traits_of(p != nullptr ? p->settings.backend : kDefaultOcpBackend).thread_safe;
  });
  if (!use_workers || !any_in_workers || c.options.worker_command.empty()) return;
  command_ = c.options.worker_command;
  registrations_ = registrations_json();
  idle_.push_back(start_worker());
}

std::unique_ptr<WorkerProcess> SolveDispatch::start_worker() const {
  auto w = std::make_unique<WorkerProcess>(command_);
  // A worker says what it knows right after the program's setup, which may load data: a minute is
  // ample, and a worker that hangs there must not hang the sweep.
  constexpr double kHelloTimeout_s = 60.0;
  const std::optional<std::string> hello = w->receive(kHelloTimeout_s);
  if (!hello)
    throw Error(fmt::format("{} before it said which systems and strategies it knows", w->failure()));
  json message;
  try {
    message = json::parse(*hello);
  } catch (const json::exception&) {
    // not JSON: refused below, as any other line that is no hello
  }
  if (!message.is_object() || !message.contains(kHelloKey)) {
    throw Error(
        fmt::format("worker process {} ({}) did not say which systems and strategies it knows: is it "
                    "a tcbench program in worker mode?",
                    w->pid(), command_.front()));
  }
  if (std::string mismatch = registrations_mismatch(registrations_, message.at(kHelloKey)); !mismatch.empty())
    throw Error(mismatch);
  return w;
}

bool SolveDispatch::in_worker(const Scenario& s) const {
  return has_workers() && !traits_of(s.solver.backend).thread_safe;
}

std::optional<json> SolveDispatch::call(const Scenario& s, json job, double timeout_s, std::string& failure,
                                        const TrainedTerminal* trained) {
  std::unique_ptr<WorkerProcess> w;
  {
    const std::lock_guard lock(idle_mutex_);
    if (!idle_.empty()) {
      w = std::move(idle_.back());
      idle_.pop_back();
    }
  }
  try {
    if (!w) w = start_worker();
  } catch (const Error& e) {
    failure = e.what();
    count_crash(s, failure);
    return std::nullopt;
  }
  const bool sends_terminal = trained != nullptr && !w->trainings.contains(s.training_id);
  if (sends_terminal) job["terminal"] = terminal_json(s, *trained);
  std::optional<std::string> answer = w->call(message_text(job), timeout_s);
  if (!answer) {
    failure = w->failure();
    count_crash(s, failure);
    return std::nullopt;  // `w` is reaped and dropped; the next job starts a new worker
  }
  crashes_in_row_ = 0;
  if (sends_terminal) w->trainings.insert(s.training_id);
  {
    const std::lock_guard lock(idle_mutex_);
    idle_.push_back(std::move(w));
  }
  return json::parse(*answer);
}

void SolveDispatch::count_crash(const Scenario& s, const std::string& failure) {
  const int in_row = ++crashes_in_row_;
  if (in_row >= c_.options.max_consecutive_crashes) {
    c_.abort(fmt::format(
        "{} worker processes crashed in a row, the last on scenario {} ({}, {}, N = {}, x0 #{}): {}", in_row,
        s.id, s.system_label, s.terminal_label, s.horizon, s.x0_index, failure));
  }
}

ReferenceAnswer SolveDispatch::reference(const Scenario& s) {
  const SolvingTime timed(solving_ns_);
  // Not computed is not a result: kInternalError would look like Ipopt's own status of that name.
  const auto lost = [](ScenarioStatus status, std::string why) {
    return ReferenceAnswer{ReferenceResult{0.0, SolveStatus::kInternalError, 0, 0.0, 0.0, {}}, status,
                           std::move(why)};
  };
  if (!in_worker(s)) {
    try {
      return {infinite_horizon_cost(c_.problems[s.system_index], solvers_.for_scenario(s), s.x0, s.reference),
              std::nullopt,
              {}};
    } catch (const std::exception& e) {  // a task boundary, as for a closed loop (scenario_row)
      return lost(ScenarioStatus::kError, e.what());
    }
  }
  std::string failure;
  const auto answer = call(s, {{"job", kReferenceJob}, {"scenario", scenario_json(s)}},
                           std::numeric_limits<double>::infinity(), failure, nullptr);
  if (!answer) return lost(ScenarioStatus::kCrashed, failure);
  if (const auto it = answer->find("error"); it != answer->end())
    return lost(ScenarioStatus::kError, it->get<std::string>());
  return {reference_from_json(answer->at("reference")), std::nullopt, {}};
}

ResultRecord SolveDispatch::row(const Scenario& s, const TrainedTerminal& trained,
                                const ReferenceResult& reference,
                                const std::filesystem::path& trajectory_file) {
  const SolvingTime timed(solving_ns_);
  ScenarioRow out =
      in_worker(s) ? row_in_worker(s, trained, reference, !trajectory_file.empty())
                   : scenario_row(s, c_.problems[s.system_index], *trained.cost, solvers_.for_scenario(s),
                                  reference, repeats(), !trajectory_file.empty());
  // The trajectory before the row: a row in results.csv always has its complete trajectory file.
  if (!out.trajectory_csv.empty()) write_file_text(trajectory_file, out.trajectory_csv);
  return std::move(out.record);
}

int SolveDispatch::repeats() const { return c_.options.timing ? std::max(1, c_.options.timing_repeats) : 1; }

ScenarioRow SolveDispatch::row_in_worker(const Scenario& s, const TrainedTerminal& trained,
                                         const ReferenceResult& reference, bool with_trajectory) {
  const Stopwatch watch;
  const json job = {
      {"job", kScenarioJob},  {"scenario", scenario_json(s)},  {"reference", reference_json(reference)},
      {"repeats", repeats()}, {"trajectory", with_trajectory}, {"max_nx", c_.max_nx}};
  // A loop checks its time limit before each step, so it may overrun by a step: the worker gets half
  // the limit again and 5 s more before it counts as hung.
  const double limit = s.closed_loop.time_limit_s;
  const double timeout = std::isfinite(limit) ? repeats() * limit * 1.5 + 5.0 : limit;
  std::string failure;
  const auto answer = call(s, job, timeout, failure, &trained);
  if (!answer) {
    ScenarioRow crashed{error_record(s, failure + " while it ran this scenario", watch.wall_s()), {}};
    crashed.record.status = ScenarioStatus::kCrashed;
    return crashed;
  }
  if (const auto it = answer->find("error"); it != answer->end()) {
    return {error_record(s, it->get<std::string>(), watch.wall_s()), {}};
  }
  return {parse_row(answer->at("row"), c_.max_nx), answer->at("trajectory").get<std::string>()};
}

}  // namespace tcbench::detail
