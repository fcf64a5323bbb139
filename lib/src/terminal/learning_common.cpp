#include "terminal/learning_common.hpp"
#include <fmt/format.h>
#include "tcbench/error.hpp"
#include "terminal/strategy_support.hpp"

#include <utility>

#include "tcbench/terminal/learned_certificate.hpp"
#include "tcbench/terminal/sampling.hpp"

namespace tcbench::detail {

Matrix design_matrix(const MonomialBasis& basis, const Matrix& states) {
  Matrix Phi(states.cols(), basis.size());
  Vector phi(basis.size());
  for (Eigen::Index j = 0; j < states.cols(); ++j) {
    basis.values(states.col(j), phi);
    Phi.row(j) = phi.transpose();
  }
  return Phi;
}

Vector state_costs(const Matrix& Q, const Matrix& states) {
  Vector l(states.cols());
  for (Eigen::Index j = 0; j < states.cols(); ++j) l(j) = states.col(j).dot(Q * states.col(j));
  return l;
}

Matrix hcat(const Matrix& a, const Matrix& b) {
  if (a.cols() == 0) return b;
  if (b.cols() == 0) return a;
  Matrix out(a.rows(), a.cols() + b.cols());
  out << a, b;
  return out;
}

TrainedTerminal certified_learned(const Problem& problem, const LearnedTerminalOptions& o,
                                  const OmegaChoice& omega, std::shared_ptr<const BasisTerminalCost> V,
                                  double c, const Matrix& eval, double run_time_s, const Stopwatch& watch,
                                  TrainedTerminal t) {
  const CertificationSettings cs = o.certification(problem.nx(), omega.omega);
  if (omega.automatic) t.certificate.set_auto("omega", omega.omega);
  const Matrix probes = hcat(eval, box_vertices(cs.omega));
  certify_learned_terminal(problem, *V, c, probes, probes, cs, t.certificate);
  t.certificate.set("certification_time_s", watch.wall_s(),
                    "wall time of the gamma/epsilon estimates and self-checks");
  t.cost = std::move(V);
  t.offline_time_s = run_time_s + watch.wall_s();
  t.offline_cpu_s = watch.cpu_s();
  return t;
}

TrainedTerminal uncertified(const std::string& strategy, bool finished) {
  if (!finished) {
    throw Error(fmt::format("strategy '{}': certify() needs a finished run of the same problem", strategy));
  }
  return trained_terminal(strategy, nullptr);
}

}  // namespace tcbench::detail
