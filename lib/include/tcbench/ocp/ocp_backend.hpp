#pragma once
/// \file ocp/ocp_backend.hpp
/// Which OcpSolver solves the OCPs: the Ipopt back end (ocp/ipopt_solver.hpp, the default) or the
/// structure-exploiting Riccati back end (ocp/riccati_solver.hpp). The names are what suites
/// (`[solver.NAME] backend = "riccati"`), `tcbench simulate --backend`, results.csv's `backend` column
/// and environment.json use; they are listed once, in kOcpBackendNames.

#include <array>
#include <optional>
#include <string_view>

#include "tcbench/enum_names.hpp"

namespace tcbench {

enum class OcpBackend {
  kIpopt,    ///< "ipopt": Ipopt 3.11 with MUMPS (one process-wide lock around MUMPS)
  kRiccati,  ///< "riccati": Ipopt's algorithm with a Riccati recursion per Newton system, no lock
};

/// The back end a SolverSettings has unless told otherwise; scenario ids name any other.
inline constexpr OcpBackend kDefaultOcpBackend = OcpBackend::kIpopt;

inline constexpr EnumNames<OcpBackend, 2> kOcpBackendNames{{"ipopt", "riccati"}};

/// What the sweep must know of a back end to schedule it, so that it asks the back end's traits and
/// never which back end it is: a new back end states its traits here and the sweep needs no edit.
struct OcpBackendTraits {
  /// Whether solvers of this back end may run on several threads of one process at once. Ipopt's may
  /// not (MUMPS is one process-wide library, and the lock around it would serialise every
  /// factorisation), so the sweep solves its scenarios in worker processes, one solver per process.
  bool thread_safe = true;
};

[[nodiscard]] constexpr OcpBackendTraits traits_of(OcpBackend backend) {
  switch (backend) {
    case OcpBackend::kIpopt:
      return {.thread_safe = false};
    case OcpBackend::kRiccati:
      return {.thread_safe = true};
  }
  return {};
}

[[nodiscard]] constexpr std::string_view to_string(OcpBackend backend) { return kOcpBackendNames(backend); }
[[nodiscard]] constexpr std::optional<OcpBackend> parse_ocp_backend(std::string_view name) {
  return kOcpBackendNames.parse(name);
}

}  // namespace tcbench
