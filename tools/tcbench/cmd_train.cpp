// tcbench train: trains one strategy offline on one problem and prints its certificate.
#include <fmt/format.h>

#include <nlohmann/json.hpp>

#include "cli_common.hpp"
#include "io/certificate_json.hpp"
#include "io/json_number.hpp"
#include "tcbench/systems/catalog.hpp"
#include "terminal_file_args.hpp"

namespace tcbench::cli {
namespace {

struct TrainArgs : ProblemArgs {
  bool json = false;
  std::string save;
};

int run_train(const TrainArgs& a) {
  const Problem problem = a.problem();
  const auto strategy = make_strategy(a.terminal, a.options());
  if (!a.save.empty()) check_can_save(a, a.save);
  const TrainedTerminal t = strategy->train(problem);
  if (!a.save.empty()) save_terminal_file(a, a.save, t, problem);
  const Certificate& c = t.certificate;
  if (a.json) {
    nlohmann::json j;
    j["system"] = a.system;
    j["terminal"] = a.terminal;
    for (const auto& k : c.constants) j[k.name] = json_number_or_null(k.value);
    j["horizon"] = c.horizon ? nlohmann::json(*c.horizon) : nlohmann::json(nullptr);
    j["horizon_source"] = c.horizon_source;
    j["bound"] = c.bound;
    j["bound_set"] = c.bound_set;
    j["auto_options"] = c.auto_options_text();
    j["offline_time_s"] = t.offline_time_s;
    j["offline_cpu_s"] = t.offline_cpu_s;
    j["checks_passed"] = c.checks_passed();
    j["failed_checks"] = c.failed_checks();
    nlohmann::json constants = nlohmann::json::array();
    for (const auto& k : c.constants)
      constants.push_back({{"name", k.name}, {"value", json_number_or_null(k.value)}, {"how", k.how}});
    j["constants"] = constants;
    const auto number = [](double v) { return json_number_or_null(v); };
    j["checks"] = self_checks_json<nlohmann::json>(c.checks, number);
    j["horizon_audit"] = c.horizon_audit();
    j["audits"] = self_checks_json<nlohmann::json>(c.audits, number);
    if (!a.save.empty()) j["saved_to"] = a.save;
    fmt::print("{}\n", j.dump(2));
    return kExitOk;
  }
  fmt::print("certificate of '{}' on '{}' (offline {:.3f} s)\n", a.terminal, a.system, t.offline_time_s);
  for (const auto& k : c.constants) fmt::print("  {:<22} {:<14.6g} {}\n", k.name, k.value, k.how);
  fmt::print("  {:<22} {:<14} {}\n", "horizon", c.horizon ? std::to_string(*c.horizon) : "none",
             c.horizon_source);
  fmt::print("  {:<22} {}\n", "bound", c.bound.empty() ? "not stated" : c.bound);
  fmt::print("  {:<22} {}\n", "bound_set", c.bound_set.empty() ? "not stated" : c.bound_set);
  if (!c.auto_options.empty()) fmt::print("  {:<22} {}\n", "auto_options", c.auto_options_text());
  for (const auto& s : c.checks) {
    fmt::print("  check {:<36} {} (worst margin {:.3g}) {}\n", s.name, s.passed ? "pass" : "FAIL",
               s.worst_margin, s.detail);
  }
  // Audits judge the theoretical horizon, not the trained cost: a FAIL here says the horizon is not
  // backed while the checks above may all pass.
  for (const auto& s : c.audits) {
    fmt::print("  audit {:<36} {} (worst margin {:.3g}) {}\n", s.name, s.passed ? "pass" : "FAIL",
               s.worst_margin, s.detail);
  }
  if (c.horizon) fmt::print("  {:<22} {}\n", "horizon_audit", c.horizon_audit());
  if (!a.save.empty()) fmt::print("  saved to {}\n", a.save);
  return kExitOk;
}

}  // namespace

Runner add_train_command(CLI::App& app) {
  auto args = std::make_shared<TrainArgs>();
  auto* cmd = app.add_subcommand("train", "Train a terminal-cost strategy offline and print its certificate");
  add_problem_options(*cmd, *args);
  cmd->add_flag("--json", args->json, "Print one JSON object");
  cmd->add_option(
      "--save", args->save,
      "Write the trained cost and its certificate to this JSON file (for simulate --terminal-file "
      "and a suite's terminal file = ...)");
  return [args] { return run_train(*args); };
}

}  // namespace tcbench::cli
