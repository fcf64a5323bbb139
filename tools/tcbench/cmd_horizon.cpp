// tcbench horizon: the theoretical minimal stabilising horizon of one strategy from its certificate
// constants (theory.md §4.3 Kohler-Allgower, §5.1-5.2 the seed's Theorem 5, §6 Grune), with every
// intermediate term echoed as theory §8 asks ("always print the inputs next to the number").
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <string>
#include <tuple>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli_common.hpp"
#include "io/json_number.hpp"
#include "tcbench/horizon.hpp"

namespace tcbench::cli {
namespace {

namespace hz = tcbench::horizon;

struct HorizonArgs {
  std::string method;
  double C = 0, rho = 0, eps = 0, vbar = 0, gamma = 0, c = 0;
  int tail = 0;
  std::string reading = "B";
  bool json = false;
  std::map<std::string, CLI::Option*> options;  // flag -> option, to tell "given" from "default"
};

bool given(const HorizonArgs& a, const std::string& flag) { return a.options.at(flag)->count() > 0; }

// Each method names the flags it needs; any other value flag would be silently ignored, which hides
// mistakes (e.g. --c given to ka), so it is rejected instead.
void check_flags(const HorizonArgs& a, const std::vector<std::string>& required) {
  for (const auto& flag : required) {
    if (!given(a, flag)) throw UsageError(fmt::format("{} is required for --method {}", flag, a.method));
  }
  for (const auto& [flag, option] : a.options) {
    const bool used = std::find(required.begin(), required.end(), flag) != required.end() ||
                      (flag == "--reading" && a.method == "avi");
    if (!used && option->count() > 0) {
      throw UsageError(fmt::format("{} is not used by --method {}", flag, a.method));
    }
  }
}

void check_value(bool ok, const std::string& flag, const char* requirement, double value) {
  if (!std::isfinite(value) || !ok)
    throw UsageError(fmt::format("{} must be {}, got {}", flag, requirement, value));
}

// JSON for people (io/json_number.hpp): the "absent" log terms (-inf) are written as null.
nlohmann::ordered_json number(double v) { return json_number_or_null<nlohmann::ordered_json>(v); }

void put_terms(nlohmann::ordered_json& j, const hz::HorizonTerms& t) {
  j["gamma"] = t.gamma;
  j["rho_gamma"] = t.rho_gamma;
  j["L_gamma"] = t.L_gamma;
  j["n0"] = t.n0;
  j["gamma_lower"] = t.gamma_lower;
  j["gamma_vbar"] = t.gamma_vbar;
  j["gamma_star"] = t.gamma_star;
  j["log_first"] = number(t.log_first);
  j["log_decrease"] = number(t.log_decrease);
  j["ratio"] = t.ratio;
  j["horizon"] = t.horizon;
  j["horizon_strict"] = t.horizon_strict;
}

std::string fmt_log(double v) { return std::isfinite(v) ? fmt::format("{:.6f}", v) : "absent"; }

void print_terms(const hz::HorizonTerms& t, const char* first_name, const char* decrease_name) {
  fmt::print("  rho_gamma            {:.6f}\n", t.rho_gamma);
  fmt::print("  L_gamma              {:.6f}\n", t.L_gamma);
  fmt::print("  N_0                  {}\n", t.n0);
  fmt::print("  gamma_lower          {:.6f}\n", t.gamma_lower);
  fmt::print("  gamma_vbar           {:.6f}\n", t.gamma_vbar);
  fmt::print("  {:<20} {}\n", first_name, fmt_log(t.log_first));
  fmt::print("  {:<20} {}\n", decrease_name, fmt_log(t.log_decrease));
  fmt::print("  max{{..., 0}} / L      {:.6f}\n", t.ratio);
}

int run_ka(const HorizonArgs& a) {
  check_flags(a, {"--C", "--rho", "--eps", "--vbar", "--tail"});
  check_value(a.C >= 1, "--C", ">= 1", a.C);
  check_value(a.rho > 0 && a.rho < 1, "--rho", "in (0, 1)", a.rho);
  check_value(a.eps > 0, "--eps", "> 0", a.eps);
  check_value(a.vbar >= 0, "--vbar", ">= 0", a.vbar);
  if (a.tail < 0) throw UsageError(fmt::format("--tail must be >= 0, got {}", a.tail));
  const hz::HorizonTerms t = hz::ka_terms(a.C, a.rho, a.eps, a.vbar, a.tail);
  if (a.json) {
    nlohmann::ordered_json j;
    j["method"] = "ka";
    j["C"] = a.C;
    j["rho"] = a.rho;
    j["eps"] = a.eps;
    j["vbar"] = a.vbar;
    j["tail"] = a.tail;
    put_terms(j, t);
    fmt::print("{}\n", j.dump(2));
  } else {
    fmt::print(
        "Kohler-Allgower finite tail (docs/theory.md §4.3): C = {}, rho = {}, eps = {}, vbar = {}, M = {}\n",
        a.C, a.rho, a.eps, a.vbar, a.tail);
    fmt::print("  gamma = C/(1-rho)    {:.6f}\n", t.gamma);
    print_terms(t, "ln gamma_lower", "ln(C rho^M gamma)");
    fmt::print("  N_KA(M)              {}  (strict alpha > 0: {})\n", t.horizon, t.horizon_strict);
  }
  return kExitOk;
}

int run_avi(const HorizonArgs& a) {
  check_flags(a, {"--gamma", "--eps", "--vbar", "--c"});
  check_value(a.gamma > 1, "--gamma", "> 1", a.gamma);
  check_value(a.eps > 0, "--eps", "> 0", a.eps);
  check_value(a.vbar >= 0, "--vbar", ">= 0", a.vbar);
  check_value(a.c >= 0 && a.c < 1, "--c", "in [0, 1) (c = c_e + c_delta)", a.c);
  const bool reading_a = a.reading == "A" || a.reading == "a";
  const hz::HorizonTerms ta = hz::seed_terms(a.gamma, a.eps, a.vbar, a.c, hz::Reading::kA);
  const hz::HorizonTerms tb = hz::seed_terms(a.gamma, a.eps, a.vbar, a.c, hz::Reading::kB);
  const double c_N = a.c / (1 - a.c);
  if (a.json) {
    nlohmann::ordered_json j;
    j["method"] = "avi";
    j["eps"] = a.eps;
    j["vbar"] = a.vbar;
    j["c"] = a.c;
    j["c_N"] = c_N;
    j["reading"] = reading_a ? "A" : "B";
    put_terms(j, reading_a ? ta : tb);
    j["horizon_reading_A"] = ta.horizon;
    j["horizon_reading_B"] = tb.horizon;
    fmt::print("{}\n", j.dump(2));
  } else {
    // Theory §5.2 recommends reporting B and printing A alongside; --reading picks the one marked.
    fmt::print(
        "Seed Theorem 5 (docs/theory.md §5.1-5.2): gamma = {}, eps = {}, vbar = {}, c = {} (c_N = {:.6f})\n",
        a.gamma, a.eps, a.vbar, a.c, c_N);
    for (const auto& [name, t, selected] : {std::tuple{"A (gamma_star = gamma_vbar)", ta, reading_a},
                                            std::tuple{"B (gamma_star = gamma_lower)", tb, !reading_a}}) {
      fmt::print("reading {}{}\n", name, selected ? "  [selected]" : "");
      print_terms(t, "ln gamma_star", "ln c_N + ln gamma");
      fmt::print("  N_vbar               {}  (Theorem 5: N > N_vbar; strict c_V > 0: {})\n", t.horizon,
                 t.horizon_strict);
    }
  }
  return kExitOk;
}

int run_grune(const HorizonArgs& a) {
  check_flags(a, {"--gamma"});
  check_value(a.gamma >= 1, "--gamma", ">= 1", a.gamma);
  const int N = hz::grune_min_horizon_constant(a.gamma);
  const double threshold = hz::grune_threshold_constant(a.gamma);
  const double alpha = hz::grune_alpha_constant(a.gamma, N);
  const double alpha_below = hz::grune_alpha_constant(a.gamma, N - 1);
  const double L = a.gamma > 1 ? hz::l_gamma(a.gamma) : std::nan("");
  if (a.json) {
    nlohmann::ordered_json j;
    j["method"] = "grune";
    j["gamma"] = a.gamma;
    j["L_gamma"] = number(L);
    j["threshold"] = threshold;
    j["horizon"] = N;
    j["alpha"] = number(alpha);
    j["alpha_below"] = number(alpha_below);
    fmt::print("{}\n", j.dump(2));
  } else {
    fmt::print("Grune, no terminal cost, constant gamma (docs/theory.md §6): gamma = {}\n", a.gamma);
    fmt::print("  L_gamma              {}\n", std::isfinite(L) ? fmt::format("{:.6f}", L) : "infinite");
    fmt::print("  1 + ln gamma / L     {:.6f}\n", threshold);
    fmt::print("  alpha_{:<13} {:.6g}\n", N - 1, alpha_below);
    fmt::print("  alpha_{:<13} {:.6g}\n", N, alpha);
    fmt::print("  N*                   {}\n", N);
  }
  return kExitOk;
}

int run_horizon(const HorizonArgs& a) {
  if (a.method == "ka") return run_ka(a);
  if (a.method == "avi") return run_avi(a);
  if (a.method == "grune") return run_grune(a);
  throw not_one_of("--method", {"ka", "avi", "grune"}, a.method);
}

}  // namespace

Runner add_horizon_command(CLI::App& app) {
  auto args = std::make_shared<HorizonArgs>();
  auto* cmd =
      app.add_subcommand("horizon", "Theoretical minimal stabilising horizon from certificate constants");
  cmd->add_option("--method", args->method,
                  "ka (Kohler-Allgower tail), avi (seed Theorem 5) or grune (no V_f)")
      ->required();  // checked by run_horizon, which suggests the closest method
  auto& o = args->options;
  o["--C"] = cmd->add_option("--C", args->C, "ka: overshoot constant C >= 1 of the local law");
  o["--rho"] = cmd->add_option("--rho", args->rho, "ka: decay rate rho in (0, 1)");
  o["--eps"] = cmd->add_option("--eps", args->eps, "ka, avi: epsilon > 0 of B_eps = {l(x,0) <= eps}");
  o["--vbar"] = cmd->add_option("--vbar", args->vbar, "ka, avi: value level vbar >= 0 of X_vbar");
  o["--tail"] = cmd->add_option("--tail", args->tail, "ka: tail length M >= 0");
  o["--gamma"] =
      cmd->add_option("--gamma", args->gamma, "avi: gamma > 1 of Assumption 3; grune: constant gamma");
  o["--c"] = cmd->add_option("--c", args->c, "avi: c = c_e + c_delta in [0, 1)");
  o["--reading"] =
      cmd->add_option("--reading", args->reading, "avi: reading A or B of Theorem 5 (docs/theory.md §5.2)")
          ->check(CLI::IsMember({"A", "B", "a", "b"}))
          ->capture_default_str();
  cmd->add_flag("--json", args->json, "Print one JSON object");
  return [args] { return run_horizon(*args); };
}

}  // namespace tcbench::cli
