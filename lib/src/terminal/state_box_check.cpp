#include "tcbench/terminal/state_box_check.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>

#include "tcbench/random.hpp"
#include "tcbench/terminal/value_bound_check.hpp"

namespace tcbench {
namespace {

constexpr std::uint64_t kStateBoxSeed = 0x5eed'0f'b0cULL;

void add_horizon_check(Certificate& cert) {
  SelfCheck check{"horizon_bound_applies", cert.horizon.has_value(), cert.horizon ? 0.0 : -1.0,
                  cert.horizon ? "the certificate gives a theoretical horizon"
                               : "no theoretical horizon: " + cert.horizon_source};
  cert.checks.push_back(std::move(check));
}

void add_state_box_check(const Problem& problem, const TerminalCost& vf, Certificate& cert) {
  const Box& box = problem.system->state_box();
  if (!box.lower.allFinite() || !box.upper.allFinite()) {
    cert.checks.push_back({"vf_nonnegative_on_x", true, 0.0, "not sampled: X is unbounded"});
    return;
  }
  SeededGenerator generator(kStateBoxSeed);
  const Matrix samples = uniform_points(generator, box, kStateBoxSamples);
  const Vector u0 = Vector::Zero(problem.nu());
  double vf_min = std::numeric_limits<double>::infinity();
  int below_stage = 0, non_finite = 0;
  for (int j = 0; j < samples.cols(); ++j) {
    const Vector x = samples.col(j);
    const double v = vf.value(x);
    if (!std::isfinite(v)) {
      ++non_finite;
      continue;
    }
    vf_min = std::min(vf_min, v);
    if (v < problem.cost.value(x, u0)) ++below_stage;
  }
  const int finite = kStateBoxSamples - non_finite;
  cert.set("x_box_vf_min", finite > 0 ? vf_min : std::numeric_limits<double>::quiet_NaN(),
           fmt::format("min of V_f over {} uniform samples of the state box X, docs/theory.md §8.3", finite));
  cert.set(
      "x_box_below_stage_fraction",
      finite > 0 ? static_cast<double>(below_stage) / finite : std::numeric_limits<double>::quiet_NaN(),
      fmt::format("fraction of {} uniform samples of X with V_f(x) < l(x, 0), docs/theory.md §8.3", finite));
  const bool passed = non_finite == 0 && vf_min >= 0.0;
  cert.checks.push_back(
      {"vf_nonnegative_on_x", passed, non_finite > 0 ? -std::numeric_limits<double>::infinity() : vf_min,
       non_finite > 0 ? fmt::format("V_f not finite at {} of {} samples of X", non_finite, kStateBoxSamples)
                      : fmt::format("min V_f over {} samples of X = {:.6g}", kStateBoxSamples, vf_min)});
}

}  // namespace

void add_common_checks(const Problem& problem, TrainedTerminal& trained) {
  add_horizon_check(trained.certificate);
  if (trained.cost) {
    add_state_box_check(problem, *trained.cost, trained.certificate);
    add_value_bound_check(problem, *trained.cost, trained.certificate);
  }
}

}  // namespace tcbench
