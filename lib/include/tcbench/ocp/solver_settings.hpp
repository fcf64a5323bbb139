#pragma once
/// \file ocp/solver_settings.hpp
/// The settings of an OcpSolver. What each field means, its suite key, its check, the back ends that
/// use it and how it enters scenario ids and worker messages are declared once, in the table of
/// ocp/solver_setting_fields.hpp; the field defaults are the initialisers here.

#include <map>
#include <optional>
#include <string>

#include "tcbench/ocp/ocp_backend.hpp"

namespace tcbench {

/// Solver settings; validate() names the first invalid field. Which back ends use a field is its
/// `back_ends` in solver_setting_fields(): the Riccati back end uses `backend`, tol, acceptable_tol,
/// max_iter, max_cpu_time, mu_strategy ("monotone" only), warm_start_mu_init and warm_start_bound_push,
/// and validate() refuses the Ipopt-only fields away from their defaults together with it.
struct SolverSettings {
  /// Which OcpSolver make_ocp_solver builds.
  OcpBackend backend = kDefaultOcpBackend;
  double tol = 1e-8;
  double acceptable_tol = 1e-6;
  int max_iter = 500;
  double max_cpu_time = 1e6;  ///< seconds per solve
  std::string mu_strategy = "monotone";
  int print_level = 0;  ///< Ipopt's console output, 0 = silent
  /// Warm start: initial barrier parameter and bound pushes used when a warm start is given.
  double warm_start_mu_init = 1e-6;
  double warm_start_bound_push = 1e-6;
  /// Reuse Ipopt's problem structures and MUMPS's symbolic factorisation between warm-started solves
  /// of the same shape (consecutive closed-loop steps). Cold solves always start fresh, so that a
  /// solve's result never depends on what the solver object solved before it.
  bool reuse_structure = true;
  /// Iterative-refinement steps Ipopt always performs per linear solve. Ipopt's default is 1; 0 lets
  /// it refine only when the residual test asks for it, which saves one MUMPS solve per iteration.
  int min_refinement_steps = 0;
  /// MUMPS's scaling (Ipopt's mumps_scaling/mumps_permuting_scaling). Off by default: the MPC KKT
  /// systems here are well scaled, and computing the scaling is a sizeable share of each factorisation.
  bool mumps_scaling = false;
  /// Any further Ipopt option by name, its value as text, applied last (after the per-solve
  /// warm-start options), e.g. {"min_refinement_steps", "0"}. validate() checks each name and value
  /// against Ipopt's registry of options (ipopt_option_problem), so a misspelt one is an error.
  std::map<std::string, std::string> ipopt_options;

  [[nodiscard]] std::optional<std::string> validate() const;
};

}  // namespace tcbench
