// make_ocp_solver (tcbench/ocp/ocp_solver.hpp): the back end a SolverSettings names.
#include <memory>

#include "tcbench/ocp/ipopt_solver.hpp"
#include "tcbench/ocp/riccati_solver.hpp"

namespace tcbench {

std::unique_ptr<OcpSolver> make_ocp_solver(const SolverSettings& settings) {
  switch (settings.backend) {
    case OcpBackend::kRiccati:
      return std::make_unique<RiccatiOcpSolver>(settings);
    case OcpBackend::kIpopt:
      break;
  }
  return std::make_unique<IpoptOcpSolver>(settings);
}

}  // namespace tcbench
