#pragma once
// The example's additions to tcbench, registered by name: after register_all(), `list`, `simulate`,
// `train`, `run`, `merge` and `compare` know them like the built-ins (docs/extending.md).

namespace example {

/// The system "pendulum": an inverted pendulum with a torque limit (pendulum.cpp).
void register_pendulum();
/// The strategy "scaled-lqr": V_f = alpha x'Px with its own certificate (scaled_lqr.cpp).
void register_scaled_lqr();

/// Both; what main.cpp runs before the command line.
inline void register_all() {
  register_pendulum();
  register_scaled_lqr();
}

}  // namespace example
