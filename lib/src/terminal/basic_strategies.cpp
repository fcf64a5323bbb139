#include "tcbench/terminal/basic_strategies.hpp"

#include <Eigen/Eigenvalues>

#include "tcbench/lqr.hpp"
#include "tcbench/stopwatch.hpp"

namespace tcbench {

TrainedTerminal NoneStrategy::train(const Problem&) const {
  const Stopwatch watch;
  TrainedTerminal t;
  t.strategy = name();
  t.cost = std::make_shared<ZeroTerminalCost>();
  t.certificate.strategy = name();
  t.certificate.horizon_source = "no bound computed yet";
  t.offline_time_s = watch.wall_s();
  t.offline_cpu_s = watch.cpu_s();
  return t;
}

TrainedTerminal LqrStrategy::train(const Problem& problem) const {
  const Stopwatch watch;
  const LqrSolution lqr = lqr_at_origin(problem);
  TrainedTerminal t;
  t.strategy = name();
  t.cost = std::make_shared<QuadraticTerminalCost>(lqr.P);
  Certificate& c = t.certificate;
  c.strategy = name();
  const Eigen::VectorXd eig = Eigen::SelfAdjointEigenSolver<Matrix>(lqr.P).eigenvalues();
  c.set("lambda_min_P", eig.minCoeff(), "smallest eigenvalue of the DARE solution P");
  c.set("lambda_max_P", eig.maxCoeff(), "largest eigenvalue of P");
  c.set("spectral_radius", lqr.closed_loop_spectral_radius, "max |eig(A + BK)| of the linearisation");
  c.set("dare_residual", lqr.residual, "Frobenius norm of the Riccati residual at P");
  c.horizon_source = "no bound computed yet";
  t.offline_time_s = watch.wall_s();
  t.offline_cpu_s = watch.cpu_s();
  return t;
}

}  // namespace tcbench
