#include "ocp/ocp_layout.hpp"

#include <cmath>

#include "tcbench/ocp/ocp_solver.hpp"
#include "tcbench/system.hpp"

namespace tcbench::detail {

void box_bounds(const OcpLayout& layout, const System& system, VectorOut lower, VectorOut upper) {
  const Box& X = system.state_box();
  const Box& U = system.input_box();
  const int nx = layout.nx, nu = layout.nu;
  for (int k = 0; k < layout.horizon; ++k) {
    lower.segment(layout.u_index(k), nu) = U.lower;
    upper.segment(layout.u_index(k), nu) = U.upper;
    const bool terminal_state = (k + 1 == layout.horizon);
    if (terminal_state) {
      lower.segment(layout.x_index(k + 1), nx).setConstant(-INFINITY);
      upper.segment(layout.x_index(k + 1), nx).setConstant(INFINITY);
    } else {
      lower.segment(layout.x_index(k + 1), nx) = X.lower;
      upper.segment(layout.x_index(k + 1), nx) = X.upper;
    }
  }
}

void cold_start_primal(const OcpLayout& layout, const VectorView& x0, VectorOut z) {
  for (int k = 0; k < layout.horizon; ++k) {
    z.segment(layout.u_index(k), layout.nu).setZero();
    z.segment(layout.x_index(k + 1), layout.nx) = x0;
  }
}

void cold_start(const OcpLayout& layout, const VectorView& x0, PrimalDual& it) {
  const int n = layout.num_variables();
  it.z.resize(n);
  cold_start_primal(layout, x0, it.z);
  it.z_lower.setZero(n);
  it.z_upper.setZero(n);
  it.lambda.setZero(layout.num_constraints());
}

bool has_layout_shape(const OcpLayout& layout, const PrimalDual& w) {
  const Eigen::Index n = layout.num_variables();
  return w.z.size() == n && w.z_lower.size() == n && w.z_upper.size() == n &&
         w.lambda.size() == layout.num_constraints();
}

void unpack_trajectories(const OcpLayout& layout, const VectorView& x0, OcpSolution& out) {
  const Vector& z = out.iterate.z;
  out.x.resize(layout.nx, layout.horizon + 1);
  out.u.resize(layout.nu, layout.horizon);
  out.x.col(0) = x0;
  for (int k = 0; k < layout.horizon; ++k) {
    out.u.col(k) = z.segment(layout.u_index(k), layout.nu);
    out.x.col(k + 1) = z.segment(layout.x_index(k + 1), layout.nx);
  }
}

}  // namespace tcbench::detail
