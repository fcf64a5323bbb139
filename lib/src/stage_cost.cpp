#include "tcbench/stage_cost.hpp"

#include <fmt/format.h>

#include <Eigen/Eigenvalues>

#include "tcbench/error.hpp"

namespace tcbench {
namespace {

void check_symmetric(const Matrix& M, const char* name) {
  if (M.rows() != M.cols() || M.rows() == 0) {
    throw Error(
        fmt::format("stage cost: {} must be a non-empty square matrix, got {}x{}", name, M.rows(), M.cols()));
  }
  if (!M.allFinite()) throw Error(fmt::format("stage cost: {} has non-finite entries", name));
  if ((M - M.transpose()).norm() > 1e-12 * (1.0 + M.norm())) {
    throw Error(fmt::format("stage cost: {} must be symmetric", name));
  }
}

}  // namespace

StageCost::StageCost(Matrix Q, Matrix R) : Q_(std::move(Q)), R_(std::move(R)) {
  check_symmetric(Q_, "Q");
  check_symmetric(R_, "R");
  const double q_min = Eigen::SelfAdjointEigenSolver<Matrix>(Q_).eigenvalues().minCoeff();
  if (q_min < -1e-12 * (1.0 + Q_.norm())) {
    throw Error(
        fmt::format("stage cost: Q must be positive semidefinite (smallest eigenvalue {:.3g})", q_min));
  }
  const double r_min = Eigen::SelfAdjointEigenSolver<Matrix>(R_).eigenvalues().minCoeff();
  if (!(r_min > 0.0)) {
    throw Error(fmt::format("stage cost: R must be positive definite (smallest eigenvalue {:.3g})", r_min));
  }
}

}  // namespace tcbench
