#pragma once
// Private: the one description of how problem (7)'s variables and multipliers are laid out, shared by
// both back ends so that an iterate, a warm start or a bound means the same in either.
//
// z = [u_0, x_1, u_1, x_2, ..., u_{N-1}, x_N]: block k holds (u_k, x_{k+1}), so (x_k, u_k) for k >= 1 is
// one contiguous run of nx + nu variables and every Hessian block of the Lagrangian is dense over
// consecutive indices. g = [g_0, ..., g_{N-1}] with g_k = f(x_k, u_k) - x_{k+1}; lambda is laid out as g,
// z_lower and z_upper as z.

#include "tcbench/linalg.hpp"

namespace tcbench {

class System;
struct PrimalDual;
struct OcpSolution;

namespace detail {

/// Sizes and the offsets of the flat layout.
struct OcpLayout {
  int nx = 0;
  int nu = 0;
  int horizon = 0;
  [[nodiscard]] int nb() const { return nx + nu; }
  [[nodiscard]] int u_index(int k) const { return k * nb(); }
  [[nodiscard]] int x_index(int k) const { return (k - 1) * nb() + nu; }  // k >= 1 (x_0 is data)
  [[nodiscard]] int g_index(int k) const { return k * nx; }
  [[nodiscard]] int num_variables() const { return horizon * nb(); }
  [[nodiscard]] int num_constraints() const { return horizon * nx; }
  bool operator==(const OcpLayout&) const = default;
};

/// The boxes of problem (7) in the layout, as the system states them: U on every u_k, X on
/// x_1..x_{N-1}, and x_N free (-inf, +inf; no terminal set in any scheme). Each back end then maps the
/// values to its own convention for "no bound". `lower` and `upper` have num_variables() entries.
void box_bounds(const OcpLayout& layout, const System& system, VectorOut lower, VectorOut upper);

/// The cold start's primal point: inputs zero, every state equal to x0 (a rollout could diverge on
/// unstable plants). `z` has num_variables() entries.
void cold_start_primal(const OcpLayout& layout, const VectorView& x0, VectorOut z);

/// The cold start: the primal point above, every multiplier zero; `it` is resized to the layout.
void cold_start(const OcpLayout& layout, const VectorView& x0, PrimalDual& it);

/// Whether `w` has the layout's sizes (a warm start of another shape is useless).
[[nodiscard]] bool has_layout_shape(const OcpLayout& layout, const PrimalDual& w);

/// out.x (x0, then x_1..x_N) and out.u from out.iterate.z.
void unpack_trajectories(const OcpLayout& layout, const VectorView& x0, OcpSolution& out);

}  // namespace detail
}  // namespace tcbench
