#pragma once
/// \file basis.hpp
/// Monomial feature basis phi(x) for the learned terminal costs V(x) = w'phi(x) (theory §1.1).
///
/// The basis holds every monomial x^a = x_1^a_1 ... x_n^a_n of the configured exact degrees
/// (default {2, 3}); a degree d contributes binom(n + d - 1, d) functions, so n = 4 gives 10 + 20 = 30.
/// Multi-indices are enumerated in Python's `itertools.combinations_with_replacement` order, degree by
/// degree (degree 2: 00, 01, 02, 03, 11, ...; degree 3: 000, 001, ...), which is the layout theory §1.1
/// recommends; exponents() is the matrix E (one row per feature). Optionally feature k is scaled by
/// omega^-deg(k), phi_k(x) = (x / omega)^a, which keeps the design matrix of a fit on [-omega, omega]^n
/// well conditioned. Without constant and linear terms phi(0) = 0 and grad phi(0) = 0.
///
/// Derivatives (theory §1.1): d_j phi_k = s_k E_kj x^(E_k - e_j) and
/// d_j d_l phi_k = s_k E_kj (E_kl - delta_jl) x^(E_k - e_j - e_l), with s_k the scale factor.
///
/// A basis is immutable after construction and shared read-only; every evaluation writes into caller
/// storage and never allocates (the table of powers x_j^p it uses lives on the stack as long as
/// nx * (max degree + 1) <= 512, i.e. for every practical basis; beyond that it is heap-allocated).

#include <string>
#include <vector>

#include "tcbench/linalg.hpp"

namespace tcbench {

class MonomialBasis {
 public:
  /// Monomials in `nx` variables of the given exact degrees (strictly increasing, each >= 1), scaled by
  /// scale^-degree (scale > 0; 1 means unscaled). Throws tcbench::Error on invalid arguments.
  explicit MonomialBasis(int nx, std::vector<int> degrees = {2, 3}, double scale = 1.0);

  /// binom(nx + degree - 1, degree), the number of monomials of exact degree `degree` in `nx` variables.
  [[nodiscard]] static long count(int nx, int degree);

  [[nodiscard]] int nx() const { return nx_; }
  /// Number of features nb.
  [[nodiscard]] int size() const { return static_cast<int>(degree_of_.size()); }
  [[nodiscard]] const std::vector<int>& degrees() const { return degrees_; }
  [[nodiscard]] double scale() const { return scale_; }
  /// E (nb x nx): row k holds the exponents of feature k.
  [[nodiscard]] const Eigen::MatrixXi& exponents() const { return exponents_; }
  /// Total degree of feature k.
  [[nodiscard]] int degree(int k) const { return degree_of_[static_cast<std::size_t>(k)]; }
  /// s_k = scale^-degree(k), the factor in front of the monomial.
  [[nodiscard]] double coefficient(int k) const { return coefficient_[static_cast<std::size_t>(k)]; }
  /// Human-readable name of feature k, e.g. "x1^2*x3" (1-based variable names).
  [[nodiscard]] std::string feature_name(int k) const;

  /// phi = phi(x), size nb.
  void values(const VectorView& x, VectorOut phi) const;
  /// J(:, k) = grad phi_k(x): an nx x nb matrix.
  void gradients(const VectorView& x, MatrixOut J) const;
  /// H = Hessian of phi_k at x (nx x nx).
  void hessian(int k, const VectorView& x, MatrixOut H) const;

  /// w'phi(x) for a weight vector of size nb.
  [[nodiscard]] double weighted_value(const VectorView& w, const VectorView& x) const;
  /// g = sum_k w_k grad phi_k(x).
  void weighted_gradient(const VectorView& w, const VectorView& x, VectorOut g) const;
  /// H = sum_k w_k Hessian phi_k(x).
  void weighted_hessian(const VectorView& w, const VectorView& x, MatrixOut H) const;

  /// Weights of the unscaled monomials x^E_k that represent the same function: w_k s_k.
  [[nodiscard]] Vector unscaled_weights(const VectorView& w) const;
  /// Index of the feature with exponent row `exponent` (size nx), or -1 if the basis does not hold it.
  [[nodiscard]] int index_of(const std::vector<int>& exponent) const;

 private:
  // Feature k's nonzero exponents, stored sparsely: factors [begin_[k], begin_[k+1]) of var_/pow_.
  struct Factor {
    int var;
    int pow;
  };
  [[nodiscard]] const Factor* factors_begin(int k) const;
  [[nodiscard]] const Factor* factors_end(int k) const;
  static constexpr std::size_t kStackTable = 512;
  void power_table(const VectorView& x, double* table) const;
  template <class F>
  void with_powers(const VectorView& x, F&& body) const;

  int nx_;
  std::vector<int> degrees_;
  double scale_;
  int max_degree_ = 0;
  Eigen::MatrixXi exponents_;
  std::vector<int> degree_of_;
  std::vector<double> coefficient_;
  std::vector<Factor> factors_;
  std::vector<int> begin_;
};

}  // namespace tcbench
