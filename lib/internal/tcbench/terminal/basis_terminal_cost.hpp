#pragma once
/// \file terminal/basis_terminal_cost.hpp
/// Learned terminal cost V(x) = w'phi(x) on a monomial basis (theory §1.1; the V^i of AVI, theory §2,
/// and of policy iteration, theory §3).
///
/// Value, gradient and Hessian are computed directly from the basis' exponents (no scratch storage),
/// so evaluation never allocates and the object is safe to share read-only across threads.

#include <memory>
#include <string>

#include "tcbench/basis.hpp"
#include "tcbench/terminal/terminal_cost.hpp"

namespace tcbench {

class BasisTerminalCost final : public TerminalCost {
 public:
  /// Throws tcbench::Error when `basis` is null or `weights` does not have basis->size() entries.
  BasisTerminalCost(std::shared_ptr<const MonomialBasis> basis, Vector weights);

  [[nodiscard]] double value(const VectorView& x) const override { return basis_->weighted_value(w_, x); }
  void gradient(const VectorView& x, VectorOut g) const override { basis_->weighted_gradient(w_, x, g); }
  void hessian(const VectorView& x, MatrixOut H) const override { basis_->weighted_hessian(w_, x, H); }
  /// e.g. "w'phi(x), 30 monomials of degree 2,3".
  [[nodiscard]] std::string describe() const override;

  [[nodiscard]] const MonomialBasis& basis() const { return *basis_; }
  [[nodiscard]] const std::shared_ptr<const MonomialBasis>& basis_ptr() const { return basis_; }
  /// Weights of the (possibly scaled) features of basis().
  [[nodiscard]] const Vector& weights() const { return w_; }

 private:
  std::shared_ptr<const MonomialBasis> basis_;
  Vector w_;
};

}  // namespace tcbench
