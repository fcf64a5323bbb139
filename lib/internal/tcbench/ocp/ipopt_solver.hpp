#pragma once
/// \file ocp/ipopt_solver.hpp
/// Ipopt back end of OcpSolver: exact sparse Jacobian and Lagrangian Hessian, warm start, and reuse
/// of Ipopt's structures (and MUMPS's symbolic factorisation) between solves of the same shape.
///
/// Thread safety: Debian's Ipopt 3.11.9 calls the sequential MUMPS, which is not re-entrant. tcbench
/// serialises exactly the dmumps_c calls behind one process-wide lock (see mumps_lock.hpp); everything
/// else in Ipopt runs in parallel. Use one IpoptOcpSolver per thread.

#include <memory>
#include <optional>
#include <string>

#include "tcbench/ocp/ocp_solver.hpp"

namespace tcbench {

/// Why Ipopt would not take option `name` = `value` (unknown name, a value of the wrong type, out
/// of range, or not one of the option's strings), or nothing when it would. Ipopt itself ignores
/// such options with a message on its own output, which tcbench silences: checking first is what
/// keeps a misspelt option in a suite from being dropped without a word. Thread-safe.
[[nodiscard]] std::optional<std::string> ipopt_option_problem(const std::string& name,
                                                              const std::string& value);

class IpoptOcpSolver final : public OcpSolver {
 public:
  /// Throws tcbench::Error when the settings are invalid.
  explicit IpoptOcpSolver(SolverSettings settings = {});
  ~IpoptOcpSolver() override;
  IpoptOcpSolver(const IpoptOcpSolver&) = delete;
  IpoptOcpSolver& operator=(const IpoptOcpSolver&) = delete;

  OcpSolution solve(const Problem& problem, const TerminalCost& terminal, const VectorView& x0, int horizon,
                    const PrimalDual* warm_start = nullptr) override;

  [[nodiscard]] const SolverSettings& settings() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace tcbench
