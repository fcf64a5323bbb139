#include "tcbench/terminal/greedy_policy.hpp"

#include <fmt/format.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

#include "tcbench/enum_names.hpp"
#include "tcbench/error.hpp"

namespace tcbench {
namespace {

constexpr double kArmijo = 1e-4;
constexpr int kMaxHalvings = 60;
constexpr int kMaxRegularisations = 40;

}  // namespace

std::string_view to_string(GreedyStatus status) {
  // In the order of GreedyStatus.
  static constexpr EnumNames<GreedyStatus, 4> kNames{
      {"converged", "max-iterations", "line-search-failed", "non-finite"}};
  static_assert(kNames.names.size() == static_cast<std::size_t>(GreedyStatus::kNonFinite) + 1);
  return kNames(status);
}

void GreedySettings::validate() const {
  if (max_iterations < 1) {
    throw Error(fmt::format("greedy solver: max_iterations must be >= 1, got {}", max_iterations));
  }
  if (!(step_tol > 0.0) || !std::isfinite(step_tol)) {
    throw Error(fmt::format("greedy solver: step_tol must be positive and finite, got {}", step_tol));
  }
}

GreedyWorkspace::GreedyWorkspace(int nx, int nu)
    : x_next(nx),
      grad_v(nx),
      qx(nx),
      ru(nu),
      g(nu),
      du(nu),
      u_trial(nu),
      A(nx, nx),
      B(nx, nu),
      hess_v(nx, nx),
      lambda_hess(nx + nu, nx + nu),
      bt_hess(nu, nx),
      H(nu, nu),
      H_reg(nu, nu),
      llt(nu) {}

GreedySolver::GreedySolver(const Problem& problem, const TerminalCost& V, GreedySettings settings)
    : problem_(problem), V_(V), settings_(settings) {
  settings_.validate();
}

double GreedySolver::objective_with(double state_cost, const VectorView&, const VectorView& u,
                                    GreedyWorkspace& ws) const {
  ws.ru.noalias() = problem_.cost.R() * u;
  return state_cost + u.dot(ws.ru) + V_.value(ws.x_next);
}

double GreedySolver::objective(const VectorView& x, const VectorView& u, GreedyWorkspace& ws) const {
  ws.qx.noalias() = problem_.cost.Q() * x;
  problem_.system->step(x, u, ws.x_next);
  return objective_with(x.dot(ws.qx), x, u, ws);
}

bool GreedySolver::newton_system(const VectorView& x, const VectorView& u, GreedyWorkspace& ws) const {
  const System& sys = *problem_.system;
  const Matrix& R = problem_.cost.R();
  const int nu = problem_.nu();
  sys.linearize(x, u, ws.x_next, ws.A, ws.B);
  V_.gradient(ws.x_next, ws.grad_v);
  V_.hessian(ws.x_next, ws.hess_v);
  sys.lambda_hessian(x, u, ws.grad_v, ws.lambda_hess);
  ws.g.noalias() = 2.0 * (R * u);
  ws.g.noalias() += ws.B.transpose() * ws.grad_v;
  ws.bt_hess.noalias() = ws.B.transpose() * ws.hess_v;
  ws.H.noalias() = ws.bt_hess * ws.B;
  ws.H += 2.0 * R;
  ws.H += ws.lambda_hess.bottomRightCorner(nu, nu);
  return ws.g.allFinite() && ws.H.allFinite();
}

bool GreedySolver::newton_step(GreedyWorkspace& ws) const {
  // Symmetrise (round-off) and regularise until positive definite.
  ws.H_reg = 0.5 * (ws.H + ws.H.transpose());
  ws.llt.compute(ws.H_reg);
  if (ws.llt.info() != Eigen::Success) {
    double mu = 1e-8 * (1.0 + ws.H.cwiseAbs().maxCoeff());
    bool ok = false;
    for (int r = 0; r < kMaxRegularisations && !ok; ++r, mu *= 10.0) {
      ws.H_reg = 0.5 * (ws.H + ws.H.transpose());
      ws.H_reg.diagonal().array() += mu;
      ws.llt.compute(ws.H_reg);
      ok = ws.llt.info() == Eigen::Success;
    }
    if (!ok) return false;
  }
  ws.du = ws.llt.solve(ws.g);
  ws.du = -ws.du;
  return ws.du.allFinite();
}

bool GreedySolver::line_search(const VectorView& x, double state_cost, VectorOut u, double& J,
                               GreedyWorkspace& ws) const {
  const double slope = ws.g.dot(ws.du);  // < 0: H_reg is positive definite
  // When the predicted decrease is below the round-off level of J, the objective cannot discriminate
  // steps any more and the full Newton step is taken.
  const bool roundoff_level = std::abs(slope) <= 1e-13 * (1.0 + std::abs(J));
  double t = 1.0;
  for (int h = 0; h <= kMaxHalvings; ++h, t *= 0.5) {
    ws.u_trial = u + t * ws.du;
    problem_.system->step(x, ws.u_trial, ws.x_next);
    const double J_trial = objective_with(state_cost, x, ws.u_trial, ws);
    if (std::isfinite(J_trial) && (roundoff_level || J_trial <= J + kArmijo * t * slope)) {
      u = ws.u_trial;
      J = J_trial;
      return true;
    }
  }
  return false;
}

GreedyResult GreedySolver::solve(const VectorView& x, VectorOut u, GreedyWorkspace& ws) const {
  const int nx = problem_.nx(), nu = problem_.nu();
  if (x.size() != nx || u.size() != nu || ws.x_next.size() != nx || ws.g.size() != nu) {
    throw Error(fmt::format("greedy solver: expected x of size {} and u of size {}, got {} and {}", nx, nu,
                            x.size(), u.size()));
  }
  ws.qx.noalias() = problem_.cost.Q() * x;
  const double state_cost = x.dot(ws.qx);
  GreedyResult res;
  problem_.system->step(x, u, ws.x_next);
  double J = objective_with(state_cost, x, u, ws);
  const auto finish = [&](GreedyStatus status) {
    res.status = status;
    res.objective = J;
    return res;
  };
  if (!std::isfinite(J)) return finish(GreedyStatus::kNonFinite);
  for (int it = 1; it <= settings_.max_iterations; ++it) {
    res.iterations = it;
    if (!newton_system(x, u, ws) || !newton_step(ws)) return finish(GreedyStatus::kNonFinite);
    const double step_norm = ws.du.norm();
    const bool accepted = line_search(x, state_cost, u, J, ws);
    // Converged; a rejected tiny step means u already sits at the round-off floor.
    if (step_norm <= settings_.step_tol * (1.0 + u.norm())) return finish(GreedyStatus::kConverged);
    if (!accepted) {
      problem_.system->step(x, u, ws.x_next);
      J = objective_with(state_cost, x, u, ws);
      return finish(GreedyStatus::kLineSearchFailed);
    }
  }
  return finish(GreedyStatus::kMaxIterations);
}

GreedyBatch solve_greedy_batch(const Problem& problem, const TerminalCost& V, const Matrix& states,
                               const Matrix* warm_start, const GreedySettings& settings) {
  const int nx = problem.nx(), nu = problem.nu();
  const auto M = states.cols();
  if (states.rows() != nx) {
    throw Error(fmt::format("solve_greedy_batch: states must have {} rows, got {}", nx, states.rows()));
  }
  if (warm_start != nullptr && (warm_start->rows() != nu || warm_start->cols() != M)) {
    throw Error(fmt::format("solve_greedy_batch: warm start must be {}x{}, got {}x{}", nu, M,
                            warm_start->rows(), warm_start->cols()));
  }
  const GreedySolver solver(problem, V, settings);
  GreedyBatch out;
  out.u = warm_start != nullptr ? *warm_start : Matrix::Zero(nu, M);
  out.objective.resize(M);
  out.status.assign(static_cast<std::size_t>(M), GreedyStatus::kConverged);
  std::vector<int> iterations(static_cast<std::size_t>(M), 0);
  tbb::parallel_for(tbb::blocked_range<Eigen::Index>(0, M, 8),
                    [&](const tbb::blocked_range<Eigen::Index>& r) {
                      GreedyWorkspace ws(nx, nu);
                      Vector u(nu);
                      for (Eigen::Index j = r.begin(); j != r.end(); ++j) {
                        u = out.u.col(j);
                        const GreedyResult res = solver.solve(states.col(j), u, ws);
                        out.u.col(j) = u;
                        out.objective(j) = res.objective;
                        out.status[static_cast<std::size_t>(j)] = res.status;
                        iterations[static_cast<std::size_t>(j)] = res.iterations;
                      }
                    });
  for (Eigen::Index j = 0; j < M; ++j) {
    if (out.status[static_cast<std::size_t>(j)] != GreedyStatus::kConverged) ++out.failures;
  }
  out.max_iterations_used = iterations.empty() ? 0 : *std::max_element(iterations.begin(), iterations.end());
  return out;
}

}  // namespace tcbench
