#pragma once
// Private helper: a System whose derivatives come from one templated dynamics function via Eigen's
// forward-mode AutoDiff, first order for the Jacobians and nested (forward over forward) for the
// Hessian of lambda'f. Fixed-size derivative vectors keep every evaluation free of heap allocation.

#include <Eigen/Core>
#include <unsupported/Eigen/AutoDiff>

#include "tcbench/system.hpp"

namespace tcbench::detail {

template <class Model, int NX, int NU>
class AutoDiffSystem : public System {
 public:
  static constexpr int kNz = NX + NU;
  using StateD = Eigen::Matrix<double, NX, 1>;
  using InputD = Eigen::Matrix<double, NU, 1>;
  using Jet = Eigen::AutoDiffScalar<Eigen::Matrix<double, kNz, 1>>;
  using Jet2 = Eigen::AutoDiffScalar<Eigen::Matrix<Jet, kNz, 1>>;

  void step(const VectorView& x, const VectorView& u, VectorOut x_next) const final {
    const StateD xs = x;
    const InputD us = u;
    StateD out;
    model().dynamics(xs, us, out);
    x_next = out;
  }

  void linearize(const VectorView& x, const VectorView& u, VectorOut x_next, MatrixOut A,
                 MatrixOut B) const final {
    Eigen::Matrix<Jet, NX, 1> xj;
    Eigen::Matrix<Jet, NU, 1> uj;
    for (int i = 0; i < NX; ++i) xj(i) = Jet(x(i), kNz, i);
    for (int i = 0; i < NU; ++i) uj(i) = Jet(u(i), kNz, NX + i);
    Eigen::Matrix<Jet, NX, 1> out;
    model().dynamics(xj, uj, out);
    for (int r = 0; r < NX; ++r) {
      x_next(r) = out(r).value();
      A.row(r) = out(r).derivatives().template head<NX>().transpose();
      B.row(r) = out(r).derivatives().template tail<NU>().transpose();
    }
  }

  void lambda_hessian(const VectorView& x, const VectorView& u, const VectorView& lambda,
                      MatrixOut H) const final {
    Eigen::Matrix<Jet2, NX, 1> xj;
    Eigen::Matrix<Jet2, NU, 1> uj;
    for (int i = 0; i < kNz; ++i) {
      const double v = i < NX ? x(i) : u(i - NX);
      Jet2 z(Jet(v, kNz, i), Eigen::Matrix<Jet, kNz, 1>::Zero());
      z.derivatives()(i) = Jet(1.0);  // constant one: its own derivatives are zero
      if (i < NX) {
        xj(i) = z;
      } else {
        uj(i - NX) = z;
      }
    }
    Eigen::Matrix<Jet2, NX, 1> out;
    model().dynamics(xj, uj, out);
    H.setZero();
    for (int r = 0; r < NX; ++r) {
      if (lambda(r) == 0.0) continue;
      for (int i = 0; i < kNz; ++i) H.row(i) += lambda(r) * out(r).derivatives()(i).derivatives().transpose();
    }
  }

 protected:
  using System::System;

 private:
  const Model& model() const { return static_cast<const Model&>(*this); }
};

/// One explicit RK4 step of the ODE dx/dt = rhs(x, u) over h, u held constant (zero-order hold).
template <class Rhs, class State, class Input>
State rk4_step(const Rhs& rhs, const State& x, const Input& u, double h) {
  using T = typename State::Scalar;
  const T half_h(0.5 * h), full_h(h), sixth_h(h / 6.0), two(2.0);
  const State k1 = rhs(x, u);
  const State k2 = rhs(State(x + k1 * half_h), u);
  const State k3 = rhs(State(x + k2 * half_h), u);
  const State k4 = rhs(State(x + k3 * full_h), u);
  return x + (k1 + k2 * two + k3 * two + k4) * sixth_h;
}

}  // namespace tcbench::detail
