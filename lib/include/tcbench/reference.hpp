#pragma once
/// \file reference.hpp
/// V_inf(x0), the reference infinite-horizon cost: one long open-loop solve of the constrained OCP
/// (default N = 300) with the LQR quadratic cost x'Px of the linearisation as its tail. For the
/// benchmark problems the optimal state is deep inside the LQR region long before step 300, where
/// x'Px is the exact (unconstrained) cost-to-go, so the truncation error is negligible.

#include <optional>
#include <string>

#include "tcbench/ocp/ocp_solver.hpp"

namespace tcbench {

struct ReferenceSettings {
  int horizon = 300;
  [[nodiscard]] std::optional<std::string> validate() const;
};

struct ReferenceResult {
  double v_inf = 0.0;
  SolveStatus status = SolveStatus::kInvalidInput;
  int iterations = 0;
  double wall_time_s = 0.0;
  /// ||x_N|| of the reference trajectory: small means the tail is in the LQR region.
  double terminal_state_norm = 0.0;
  /// When the solve failed and met a non-finite value of the model: describe() of the first one
  /// (tcbench/non_finite.hpp); empty otherwise.
  std::string non_finite;
};

ReferenceResult infinite_horizon_cost(const Problem& problem, OcpSolver& solver, const VectorView& x0,
                                      const ReferenceSettings& settings = {});

}  // namespace tcbench
