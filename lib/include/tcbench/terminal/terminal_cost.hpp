#pragma once
/// \file terminal/terminal_cost.hpp
/// The terminal cost V_f(x_N) of the OCP, as seen by the solver: value, gradient, Hessian.
///
/// Implementations are immutable after training and shared read-only by all threads; evaluation
/// writes into caller-provided storage and must not allocate (it runs inside solver callbacks).
///
/// The contract of an implementation (a user's strategy's as well; docs/extending.md):
///  * value, gradient and hessian are const and run concurrently on the same object from every
///    worker thread of a sweep: no mutable members (scratch space, if any, per thread, as
///    LqrFiniteTailCost does).
///  * They run inside Ipopt's callbacks: no heap allocation (tests/terminal_allocation_test.cpp counts
///    those of the learned costs), no exceptions; a value that is not finite is allowed.
///  * gradient and hessian are the exact derivatives of value; the Hessian is dense, symmetric, nx x nx.
///  * The same x gives the same numbers, bit for bit, on every thread and in every run (results must
///    not depend on the thread count).
///  * describe() is a short formula for reports. Whatever the cost holds that defines it (matrices,
///    weights) is what its strategy's codec saves (terminal/cost_codec.hpp), so that a cost read back
///    from a file evaluates exactly like this one.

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
