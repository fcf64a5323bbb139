#include "tcbench/sweep/worker.hpp"

#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <thread>

#include "sweep/scenario_row.hpp"
#include "sweep/worker_handshake.hpp"
#include "sweep/worker_protocol.hpp"
#include "tcbench/io/results_schema.hpp"
#include "tcbench/ocp/ocp_solver.hpp"
#include "tcbench/reference.hpp"
#include "tcbench/systems/catalog.hpp"
#include "tcbench/terminal/cost_codec.hpp"
#include "tcbench/terminal/strategy.hpp"

namespace tcbench {
namespace {

using nlohmann::json;
constexpr int kSocket = 3;  // where the sweep put our end (sweep/worker_process.cpp)

// What a worker keeps between jobs: the problems, the terminal costs it was given and one solver per
// profile, as a thread of the sweep would.
class WorkerState {
 public:
  json answer(const json& job) {
    const Scenario s = detail::scenario_from_json(job.at("scenario"));
    const Problem& p = problem(s);
    if (job.at("job") == detail::kReferenceJob) {
      return {{"reference", detail::reference_json(infinite_horizon_cost(p, solver(s), s.x0, s.reference))}};
    }
    if (const auto it = job.find("terminal"); it != job.end()) costs_[s.training_id] = restore(*it, p);
    const TerminalCost& cost = *costs_.at(s.training_id);
    const detail::ScenarioRow r =
        detail::scenario_row(s, p, cost, solver(s), detail::reference_from_json(job.at("reference")),
                             job.at("repeats").get<int>(), job.at("trajectory").get<bool>());
    return {{"row", result_fields(r.record, job.at("max_nx").get<int>())}, {"trajectory", r.trajectory_csv}};
  }

 private:
  const Problem& problem(const Scenario& s) {
    auto it = problems_.find(s.system_index);
    if (it == problems_.end())
      it = problems_.emplace(s.system_index, make_problem(s.system_name, s.system_params)).first;
    return it->second;
  }

  OcpSolver& solver(const Scenario& s) { return solvers_.for_scenario(s); }

  static std::shared_ptr<const TerminalCost> restore(const json& terminal, const Problem& p) {
    const std::string strategy = terminal.at("strategy").get<std::string>();
    if (const auto cost = terminal.find("cost"); cost != terminal.end())
      return cost_codec(strategy).restore(p, CostFields(*cost, "cost"));
    return make_strategy(strategy, terminal.at("options").get<StrategyOptions>())->train(p).cost;
  }

  std::map<std::size_t, Problem> problems_;
  std::map<std::string, std::shared_ptr<const TerminalCost>> costs_;
  detail::ProfileSolvers solvers_;
};

// The sweep's end of the socket closes when the sweep exits, however it exits (also by SIGKILL):
// then this process ends at once, even in the middle of a closed loop, so that it never outlives it.
void watch_the_sweep() {
  std::thread([] {
    pollfd p{kSocket, 0, 0};  // no events asked: poll reports only the hang-up
    while (true) {
      const int ready = ::poll(&p, 1, -1);
      if (ready > 0 && (p.revents & (POLLHUP | POLLERR | POLLNVAL)) != 0) _exit(0);
    }
  }).detach();
}

}  // namespace

std::vector<std::string> self_worker_command() { return {"/proc/self/exe", std::string(kSweepWorkerFlag)}; }

int run_sweep_worker() {
  watch_the_sweep();
  // First, unasked: what this process knows, which the sweep compares with its own registries.
  if (!detail::send_line(kSocket, detail::message_text({{detail::kHelloKey, detail::registrations_json()}})))
    return 0;
  WorkerState state;
  std::string buffer;
  char chunk[65536];
  while (true) {
    std::size_t end = buffer.find('\n');
    while (end == std::string::npos) {
      const ssize_t n = ::recv(kSocket, chunk, sizeof chunk, 0);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) return 0;  // the sweep is done with us
      buffer.append(chunk, static_cast<std::size_t>(n));
      end = buffer.find('\n');
    }
    const std::string request = buffer.substr(0, end);
    buffer.erase(0, end + 1);
    json answer;
    try {
      answer = state.answer(json::parse(request));
    } catch (const std::exception& e) {
      answer = {{"error", e.what()}};
    }
    if (!detail::send_line(kSocket, detail::message_text(answer))) return 0;
  }
}

}  // namespace tcbench
