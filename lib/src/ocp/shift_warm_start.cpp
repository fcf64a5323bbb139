// shift_warm_start (tcbench/ocp/ocp_solver.hpp): back-end neutral, since both back ends share the
// layout of ocp/ocp_layout.hpp, so a warm start from either fits the other.
#include "ocp/ocp_layout.hpp"
#include "tcbench/ocp/ocp_solver.hpp"
#include "tcbench/system.hpp"

namespace tcbench {
namespace {

// `from` moved forward by one block of `block` entries; the last block repeats itself.
void shift_blocks(const Vector& from, Eigen::Index block, Vector& to) {
  const Eigen::Index n = from.size();
  to.resize(n);
  to.head(n - block) = from.tail(n - block);
  to.tail(block) = from.tail(block);
}

}  // namespace

PrimalDual shift_warm_start(const OcpSolution& previous, const System& system) {
  const detail::OcpLayout layout{system.nx(), system.nu(), previous.horizon};
  const PrimalDual& p = previous.iterate;
  // An iterate of another shape (a solve that stopped before its first iterate has none) has no blocks
  // to shift; the empty warm start is ignored by both back ends as one of another shape.
  if (layout.horizon < 1 || !detail::has_layout_shape(layout, p)) return {};
  PrimalDual w;
  // Every block (u_k, x_{k+1}) one step forward, and the multipliers of g_k likewise.
  shift_blocks(p.z, layout.nb(), w.z);
  shift_blocks(p.z_lower, layout.nb(), w.z_lower);
  shift_blocks(p.z_upper, layout.nb(), w.z_upper);
  shift_blocks(p.lambda, layout.nx, w.lambda);
  // Predict the new terminal state from the old one under the repeated last input.
  const int N = layout.horizon;
  const Vector u_last = p.z.segment(layout.u_index(N - 1), layout.nu);
  const Vector x_last = p.z.segment(layout.x_index(N), layout.nx);
  Vector x_pred(layout.nx);
  system.step(x_last, u_last, x_pred);
  if (x_pred.allFinite()) w.z.segment(layout.x_index(N), layout.nx) = x_pred;
  return w;
}

}  // namespace tcbench
