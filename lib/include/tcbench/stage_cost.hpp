#pragma once
/// \file stage_cost.hpp
/// Quadratic stage cost l(x, u) = x'Qx + u'Ru with Q positive semidefinite and R positive definite.
/// Not scaled by the sampling time: models that want a time-scaled cost put it into Q and R.

#include "tcbench/linalg.hpp"
#include "tcbench/quadratic_form.hpp"

namespace tcbench {

class StageCost {
 public:
  /// Throws tcbench::Error unless Q is symmetric positive semidefinite and R symmetric positive definite.
  StageCost(Matrix Q, Matrix R);

  [[nodiscard]] const Matrix& Q() const { return Q_; }
  [[nodiscard]] const Matrix& R() const { return R_; }
  [[nodiscard]] int nx() const { return static_cast<int>(Q_.rows()); }
  [[nodiscard]] int nu() const { return static_cast<int>(R_.rows()); }

  /// Allocation-free (quadratic_form.hpp): the OCP solvers evaluate it in every iteration.
  [[nodiscard]] double value(const VectorView& x, const VectorView& u) const {
    return quadratic_form(Q_, x) + quadratic_form(R_, u);
  }
  /// l_min(x) = min_u l(x, u) = l(x, 0) = x'Qx.
  [[nodiscard]] double state_part(const VectorView& x) const { return quadratic_form(Q_, x); }
  /// Gradients: dl/dx = 2Qx, dl/du = 2Ru.
  void gradient(const VectorView& x, const VectorView& u, VectorOut gx, VectorOut gu) const {
    gx.noalias() = 2.0 * (Q_ * x);
    gu.noalias() = 2.0 * (R_ * u);
  }

 private:
  Matrix Q_;
  Matrix R_;
};

}  // namespace tcbench
