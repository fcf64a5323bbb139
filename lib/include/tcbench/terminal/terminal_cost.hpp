#pragma once
/// \file terminal/terminal_cost.hpp
/// The terminal cost V_f(x_N) of the OCP, as seen by the solver: value, gradient, Hessian.
///
/// Implementations are immutable after training and shared read-only by all threads; evaluation
/// writes into caller-provided storage and must not allocate (it runs inside solver callbacks).

#include <string>

#include "tcbench/linalg.hpp"
#include "tcbench/quadratic_form.hpp"

namespace tcbench {

class TerminalCost {
 public:
  virtual ~TerminalCost() = default;

  /// V_f(x).
  [[nodiscard]] virtual double value(const VectorView& x) const = 0;
  /// g = grad V_f(x), size nx.
  virtual void gradient(const VectorView& x, VectorOut g) const = 0;
  /// H = Hessian of V_f at x, dense symmetric nx x nx.
  virtual void hessian(const VectorView& x, MatrixOut H) const = 0;
  /// Short description for reports, e.g. "x'Px".
  [[nodiscard]] virtual std::string describe() const = 0;
};

/// V_f = 0 (strategy "none").
class ZeroTerminalCost final : public TerminalCost {
 public:
  [[nodiscard]] double value(const VectorView&) const override { return 0.0; }
  void gradient(const VectorView&, VectorOut g) const override { g.setZero(); }
  void hessian(const VectorView&, MatrixOut H) const override { H.setZero(); }
  [[nodiscard]] std::string describe() const override { return "0"; }
};

/// V_f = x'Px with P symmetric (strategy "lqr", and the tail of the reference solve).
class QuadraticTerminalCost final : public TerminalCost {
 public:
  explicit QuadraticTerminalCost(Matrix P) : P_(std::move(P)) {}
  [[nodiscard]] double value(const VectorView& x) const override { return quadratic_form(P_, x); }
  void gradient(const VectorView& x, VectorOut g) const override { g.noalias() = 2.0 * (P_ * x); }
  void hessian(const VectorView&, MatrixOut H) const override { H = 2.0 * P_; }
  [[nodiscard]] std::string describe() const override { return "x'Px"; }
  [[nodiscard]] const Matrix& P() const { return P_; }

 private:
  Matrix P_;
};

}  // namespace tcbench
