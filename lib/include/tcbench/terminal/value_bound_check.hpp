#pragma once
/// \file terminal/value_bound_check.hpp
/// The check that a certificate's gamma bounds the value functions its horizon bound needs
/// (docs/theory.md §8.3). The seed's Theorem 5 and the Köhler–Allgöwer bound both take one gamma with
///   V_N'(x) <= gamma l(x, 0)   for every horizon N' >= 0 and every x in B_eps = {x'Qx <= eps}
/// (the argument of docs/theory.md §4.3 uses it at the predicted states in B_eps); a gamma measured at
/// one horizon only (V_f / l, horizon 0) does not bound V_N' when V_f is a poor control Lyapunov
/// function, and the formula then gives a horizon the theory does not support.

#include <array>
#include <cstdint>

#include "tcbench/problem.hpp"
#include "tcbench/terminal/certificate.hpp"
#include "tcbench/terminal/terminal_cost.hpp"

namespace tcbench {

/// Random points of B_eps at which the value functions are evaluated (even-numbered ones on its
/// boundary, odd-numbered ones inside): sqrt(eps) lqr_local::unit_ellipsoid_probes(cost, K, 32,
/// kValueCheckSeed, false), which draws them from the Q-metric alone.
inline constexpr int kValueCheckPoints = 32;
inline constexpr std::uint64_t kValueCheckSeed = 0x7a1e'b0'0dULL;
/// The horizons N' besides 0 (V_0 = V_f): OCP solves with the trained V_f.
inline constexpr std::array<int, 6> kValueCheckHorizons = {1, 2, 4, 8, 16, 32};

/// The constants the audit sets.
inline constexpr const char* kValueRatioMax = "value_ratio_max";
inline constexpr const char* kValueRatioHorizon = "value_ratio_horizon";

/// Adds the audit "gamma_bounds_value_functions" (Certificate::audits: it decides horizon_audit(), not
/// checks_passed(); the trained cost may be fine while the horizon formula was fed a gamma too small) to
/// a certificate that has a horizon and the
/// constants `gamma` and `epsilon` (the names the seed and Köhler–Allgöwer bounds read): it fails
/// when V_N'(x) / l(x, 0) > gamma (1 + 1e-6) at some point and horizon (the allowance covers the solver
/// tolerance) or when a solve is not usable, and names the largest ratio, its horizon and the point.
/// Also sets the constants value_ratio_max (the largest ratio) and value_ratio_horizon (its N'). A
/// certificate without a horizon, gamma or epsilon gets the audit passed with "not checked: ...". The
/// solves run in parallel (one Ipopt solver per thread); the result does not depend on the thread count.
void add_value_bound_check(const Problem& problem, const TerminalCost& vf, Certificate& cert);

}  // namespace tcbench
