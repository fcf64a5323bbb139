#pragma once
/// \file terminal/state_box_check.hpp
/// The checks every trained terminal cost gets beyond its own (docs/theory.md §8.3): whether its
/// theoretical horizon bound applied at all, and how V_f behaves on the whole state box X rather than
/// only on the region Omega it was fitted or certified on. A learned V_f that is fine on Omega can be
/// unbounded below on X, and the optimiser then drives x_N there; that is what these numbers expose.

#include <array>

#include "tcbench/problem.hpp"
#include "tcbench/terminal/strategy.hpp"
#include "tcbench/terminal/value_bound_check.hpp"

namespace tcbench {

/// Samples drawn uniformly from X for the state-box check, from a fixed seed (the same on every run).
inline constexpr int kStateBoxSamples = 2000;

/// The constants add_common_checks gives every certificate it can (certificates.csv columns that
/// exist whatever the strategy; `tcbench compare` knows them as declared columns).
inline constexpr std::array<const char*, 4> kCommonCertificateConstants = {
    "x_box_vf_min", "x_box_below_stage_fraction", kValueRatioMax, kValueRatioHorizon};

/// Adds to `trained.certificate`:
/// - the check "horizon_bound_applies", failed when the certificate has no theoretical horizon (its
///   horizon_source says why: c >= 1, c_lqr >= 1, ...);
/// - the constants "x_box_vf_min" (min of V_f over the samples of X) and "x_box_below_stage_fraction"
///   (the fraction of those samples with V_f(x) < l(x, 0), the lower envelope every value function of
///   this stage cost lies above), and the check "vf_nonnegative_on_x" (V_f >= 0 at every sample).
/// - the audit "gamma_bounds_value_functions" (add_value_bound_check, terminal/value_bound_check.hpp):
///   the certificate's gamma bounds V_N' / l(x, 0) on B_eps for the horizons its bound needs; an audit
///   of the theoretical horizon (Certificate::horizon_audit), not a check of the trained cost.
/// An unbounded X (an infinite bound) is not sampled; the check then says so and passes.
void add_common_checks(const Problem& problem, TrainedTerminal& trained);

}  // namespace tcbench
