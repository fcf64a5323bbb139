// Theoretical minimal horizons (theory.md §4.3, §5.1-5.2, §6). See horizon.hpp for the formulas and
// for the numerical conventions (log space, snapping of near-integers before ceil/floor).
#include "tcbench/horizon.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string_view>

#include "plural.hpp"
#include "tcbench/error.hpp"

namespace tcbench::horizon {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// A rounded quantity within this relative distance of an integer is taken to be that integer. The
// rounding error of the quantities rounded here is a few ulps (~1e-15 relative), so 1e-12 leaves a
// margin of three orders of magnitude while remaining far below the resolution of any realistic input
// (constants given to a handful of significant digits).
constexpr double kSnapRelative = 1e-12;

// alpha_N (theory §6) within this distance of zero does not count as positive. The log-space products
// carry an absolute error of about N * 1e-16 * |ln p|, so a mathematically zero alpha_N can come out
// slightly positive; declaring it "not positive" can only lengthen the reported horizon.
constexpr double kAlphaZero = 1e-10;

[[noreturn]] void fail(std::string_view fn, std::string_view message) {
  throw Error(fmt::format("tcbench::horizon::{}: {}", fn, message));
}

void require_finite(std::string_view fn, std::string_view name, double value) {
  if (!std::isfinite(value)) fail(fn, fmt::format("{} must be finite, got {}", name, value));
}

void check_gamma(std::string_view fn, double gamma) {
  require_finite(fn, "gamma", gamma);
  // gamma = 1 would make L_gamma infinite and the bound meaningless (theory §4.3: rho_gamma = 0).
  if (!(gamma > 1.0)) fail(fn, fmt::format("gamma must be > 1, got {}", gamma));
}

void check_epsilon(std::string_view fn, double epsilon) {
  require_finite(fn, "epsilon", epsilon);
  if (!(epsilon > 0.0)) fail(fn, fmt::format("epsilon must be > 0, got {}", epsilon));
}

void check_vbar(std::string_view fn, double vbar) {
  require_finite(fn, "vbar", vbar);
  if (!(vbar >= 0.0)) fail(fn, fmt::format("vbar must be >= 0, got {}", vbar));
}

// x, or the integer nearest to x when x is within kSnapRelative * max(1, scale) of it; `scale` is the
// magnitude of the operands x was computed from (the size of their rounding error).
double snap(double x, double scale) {
  const double k = std::round(x);
  return std::abs(x - k) <= kSnapRelative * std::max(1.0, std::abs(scale)) ? k : x;
}

double ceil_snapped(double x) { return std::ceil(snap(x, x)); }
double floor_snapped(double x) { return std::floor(snap(x, x)); }

int to_int(std::string_view fn, std::string_view what, double value) {
  if (!(value <= static_cast<double>(std::numeric_limits<int>::max()))) {
    fail(fn, fmt::format("{} = {} does not fit into an int", what, value));
  }
  return static_cast<int>(value);
}

double l_gamma_unchecked(double gamma) { return std::log1p(1.0 / (gamma - 1.0)); }

int n0_checked(std::string_view fn, double gamma, double epsilon, double vbar) {
  // Snap relative to the operands vbar/eps and gamma: their difference carries their rounding error.
  const double x = snap((vbar - gamma * epsilon) / epsilon, vbar / epsilon + gamma);
  return x <= 0.0 ? 0 : to_int(fn, "N_0", std::ceil(x));
}

// Fills the terms shared by theory §4.3 and §5.1 (gamma already validated).
HorizonTerms common_terms(std::string_view fn, double gamma, double epsilon, double vbar) {
  HorizonTerms t;
  t.gamma = gamma;
  t.rho_gamma = (gamma - 1.0) / gamma;
  t.L_gamma = l_gamma_unchecked(gamma);
  t.n0 = n0_checked(fn, gamma, epsilon, vbar);
  t.gamma_lower = std::min(gamma, vbar / epsilon);
  t.gamma_vbar = std::max(gamma, vbar / epsilon);
  return t;
}

// Completes ratio, horizon and horizon_strict from gamma_star/log_first/log_decrease.
void finish_terms(std::string_view fn, HorizonTerms& t) {
  t.ratio = std::max({t.log_first, t.log_decrease, 0.0}) / t.L_gamma;
  t.horizon = to_int(fn, "horizon", static_cast<double>(t.n0) + ceil_snapped(t.ratio));
  // Terminal-state lemma: N - N_0 >= max{ln gamma_star, 0} / L (non-strict, V(N) <= eps suffices).
  double steps = ceil_snapped(std::max(t.log_first, 0.0) / t.L_gamma);
  // Decrease: exp(log_decrease) * rho_gamma^(N - N_0) < 1, i.e. N - N_0 > log_decrease / L (strict).
  if (std::isfinite(t.log_decrease)) steps = std::max(steps, floor_snapped(t.log_decrease / t.L_gamma) + 1.0);
  t.horizon_strict = to_int(fn, "horizon_strict", static_cast<double>(t.n0) + steps);
}

HorizonTerms ka_terms_impl(std::string_view fn, double C, double rho, double epsilon, double vbar, int tail) {
  require_finite(fn, "C", C);
  if (!(C >= 1.0))
    fail(fn, fmt::format("C must be >= 1 (docs/theory.md §4.1, k = 0 gives C >= 1), got {}", C));
  require_finite(fn, "rho", rho);
  if (!(rho > 0.0 && rho < 1.0)) fail(fn, fmt::format("rho must lie in (0, 1), got {}", rho));
  check_epsilon(fn, epsilon);
  check_vbar(fn, vbar);
  if (tail < 0) fail(fn, fmt::format("tail (M) must be >= 0, got {}", tail));
  const double gamma = C / (1.0 - rho);  // > 1 since C >= 1 and 0 < 1 - rho < 1
  HorizonTerms t = common_terms(fn, gamma, epsilon, vbar);
  t.gamma_star = t.gamma_lower;
  t.log_first = std::log(t.gamma_lower);
  // ln(C rho^M gamma) in log space: rho^M underflows for long tails.
  t.log_decrease = std::log(C) + static_cast<double>(tail) * std::log(rho) + std::log(gamma);
  finish_terms(fn, t);
  return t;
}

HorizonTerms seed_terms_impl(std::string_view fn, double gamma, double epsilon, double vbar, double c,
                             Reading reading) {
  check_gamma(fn, gamma);
  check_epsilon(fn, epsilon);
  check_vbar(fn, vbar);
  require_finite(fn, "c", c);
  if (!(c >= 0.0 && c < 1.0)) fail(fn, fmt::format("c = c_e + c_delta must lie in [0, 1), got {}", c));
  HorizonTerms t = common_terms(fn, gamma, epsilon, vbar);
  switch (reading) {
    case Reading::kA:
      t.gamma_star = t.gamma_vbar;
      break;
    case Reading::kB:
      t.gamma_star = t.gamma_lower;
      break;
    default:
      fail(fn, fmt::format("reading must be Reading::kA or Reading::kB, got {}", static_cast<int>(reading)));
  }
  t.log_first = std::log(t.gamma_star);
  // ln c_N = ln c - ln(1 - c); c = 0 removes the decrease term (theory §5.1, header).
  t.log_decrease = c > 0.0 ? std::log(c) - std::log1p(-c) + std::log(gamma) : -kInf;
  finish_terms(fn, t);
  return t;
}

// Grune's gamma_k (theory §6): finite and >= 1 (V_k >= l* for k >= 1).
void check_gammas(std::string_view fn, const std::vector<double>& gammas) {
  for (std::size_t k = 0; k < gammas.size(); ++k) {
    const double g = gammas[k];
    if (!std::isfinite(g) || !(g >= 1.0)) {
      fail(fn, fmt::format("gammas[{}] (gamma_{}) must be finite and >= 1, got {}", k, k + 1, g));
    }
  }
}

void check_grune_gamma(std::string_view fn, double gamma) {
  require_finite(fn, "gamma", gamma);
  if (!(gamma >= 1.0)) fail(fn, fmt::format("gamma must be >= 1, got {}", gamma));
}

// ln((gamma - 1) / gamma) = -L_gamma, -infinity for gamma = 1.
double log_q(double gamma) { return gamma == 1.0 ? -kInf : -l_gamma_unchecked(gamma); }

// alpha_N = 1 - (gamma_N - 1) p / (1 - p) with p = prod_{i=2}^N (gamma_i - 1) / gamma_i = exp(log_p):
// the formula of theory §6 with numerator and denominator divided by prod gamma_i (no overflow).
// N = 1 (empty products, p = 1) has a vanishing denominator: no certificate, -infinity.
double alpha_from_log_p(int N, double gamma_N, double log_p) {
  if (N == 1) return -kInf;
  const double p = std::exp(log_p);
  const double one_minus_p = -std::expm1(log_p);
  return 1.0 - (gamma_N - 1.0) * p / one_minus_p;
}

}  // namespace

double l_gamma(double gamma) {
  check_gamma("l_gamma", gamma);
  return l_gamma_unchecked(gamma);
}

int n0(double gamma, double epsilon, double vbar) {
  constexpr std::string_view fn = "n0";
  check_gamma(fn, gamma);
  check_epsilon(fn, epsilon);
  check_vbar(fn, vbar);
  return n0_checked(fn, gamma, epsilon, vbar);
}

HorizonTerms ka_terms(double C, double rho, double epsilon, double vbar, int tail) {
  return ka_terms_impl("ka_terms", C, rho, epsilon, vbar, tail);
}

int ka_horizon(double C, double rho, double epsilon, double vbar, int tail) {
  return ka_terms_impl("ka_horizon", C, rho, epsilon, vbar, tail).horizon;
}

HorizonTerms seed_terms(double gamma, double epsilon, double vbar, double c, Reading reading) {
  return seed_terms_impl("seed_terms", gamma, epsilon, vbar, c, reading);
}

int seed_horizon(double gamma, double epsilon, double vbar, double c, Reading reading) {
  return seed_terms_impl("seed_horizon", gamma, epsilon, vbar, c, reading).horizon;
}

double grune_alpha(const std::vector<double>& gammas, int N) {
  constexpr std::string_view fn = "grune_alpha";
  if (N < 1) fail(fn, fmt::format("N must be >= 1, got {}", N));
  if (gammas.size() < static_cast<std::size_t>(N)) {
    fail(fn, fmt::format("gammas has {}, N = {} needs gamma_1..gamma_N",
                         counted(gammas.size(), "entry", "entries"), N));
  }
  check_gammas(fn, gammas);
  double log_p = 0.0;
  for (int i = 2; i <= N; ++i) log_p += log_q(gammas[static_cast<std::size_t>(i - 1)]);
  return alpha_from_log_p(N, gammas[static_cast<std::size_t>(N - 1)], log_p);
}

double grune_alpha_constant(double gamma, int N) {
  constexpr std::string_view fn = "grune_alpha_constant";
  check_grune_gamma(fn, gamma);
  if (N < 1) fail(fn, fmt::format("N must be >= 1, got {}", N));
  // Closed form 1 - (gamma-1)^N / (gamma^{N-1} - (gamma-1)^{N-1}) = 1 - (gamma-1) q / (1 - q),
  // q = ((gamma-1)/gamma)^{N-1}.
  return alpha_from_log_p(N, gamma, gamma == 1.0 ? -kInf : static_cast<double>(N - 1) * log_q(gamma));
}

int grune_min_horizon(const std::vector<double>& gammas) {
  constexpr std::string_view fn = "grune_min_horizon";
  if (gammas.empty()) fail(fn, "gammas must not be empty");
  check_gammas(fn, gammas);
  // Running sum of ln((gamma_i - 1)/gamma_i): one pass instead of re-evaluating each alpha_N.
  double log_p = 0.0;
  for (std::size_t k = 0; k < gammas.size(); ++k) {
    const int N = static_cast<int>(k) + 1;
    if (N >= 2) log_p += log_q(gammas[k]);
    if (alpha_from_log_p(N, gammas[k], log_p) > kAlphaZero) return N;
    if (N == std::numeric_limits<int>::max()) break;
  }
  return -1;
}

double grune_threshold_constant(double gamma) {
  check_grune_gamma("grune_threshold_constant", gamma);
  return gamma == 1.0 ? 1.0 : 1.0 + std::log(gamma) / l_gamma_unchecked(gamma);
}

int grune_min_horizon_constant(double gamma) {
  constexpr std::string_view fn = "grune_min_horizon_constant";
  check_grune_gamma(fn, gamma);
  // Smallest integer strictly above the threshold; a threshold that is (after snapping) the integer k
  // has alpha_k = 0 exactly, so the answer is k + 1.
  return to_int(fn, "horizon", floor_snapped(grune_threshold_constant(gamma)) + 1.0);
}

double seed_performance_alpha(double gamma, double epsilon, double vbar, double c_e, double c_delta, int N) {
  constexpr std::string_view fn = "seed_performance_alpha";
  check_gamma(fn, gamma);
  check_epsilon(fn, epsilon);
  check_vbar(fn, vbar);
  require_finite(fn, "c_e", c_e);
  require_finite(fn, "c_delta", c_delta);
  if (!(c_e >= 0.0)) fail(fn, fmt::format("c_e must be >= 0, got {}", c_e));
  if (!(c_delta >= 0.0)) fail(fn, fmt::format("c_delta must be >= 0, got {}", c_delta));
  const double c = c_e + c_delta;
  if (!(c < 1.0)) fail(fn, fmt::format("c_e + c_delta must be < 1, got {} + {} = {}", c_e, c_delta, c));
  if (N < 1) fail(fn, fmt::format("N must be >= 1, got {}", N));
  const int N0 = n0_checked(fn, gamma, epsilon, vbar);
  double c_V = 1.0;
  if (c > 0.0) {
    // c_N rho_gamma^{N - N_0} gamma in log space (rho_gamma^{N - N_0} underflows for long horizons).
    const double log_term = std::log(c) - std::log1p(-c) -
                            static_cast<double>(N - N0) * l_gamma_unchecked(gamma) + std::log(gamma);
    c_V = 1.0 - std::exp(log_term);
  }
  return c_V / (1.0 + c_e);
}

}  // namespace tcbench::horizon
