#pragma once
// The example's additions to tcbench, registered by name: after register_all(), `list`, `simulate`,
// `train`, `run`, `merge` and `compare` know them like the built-ins (docs/extending.md).

#include <tcbench/program.hpp>

namespace example {

/// The system "pendulum": an inverted pendulum with a torque limit (pendulum.cpp).
void register_pendulum();
/// The strategy "scaled-lqr": V_f = alpha x'Px with its own certificate (scaled_lqr.cpp).
void register_scaled_lqr();

/// Both, after the program's name and version (what its output directories record as the program that
/// ran, and what `--resume` compares); what main.cpp runs before the command line, in every mode.
inline void register_all() {
  tcbench::declare_program({"tcbench-example", "1.0"});
  register_pendulum();
  register_scaled_lqr();
}

}  // namespace example
