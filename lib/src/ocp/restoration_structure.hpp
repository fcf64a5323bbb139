#pragma once
// Private: Ipopt's feasibility restoration problem (Wächter & Biegler 2006, Sec. 3.3) for an OcpStructure
// with variables z (n of them) and constraints g (m):
//
//   min  rho sum(p + n) + zeta/2 ||D_R (z - z_R)||^2   s.t.  g(z) - p + n = 0,  bounds of z,  p, n >= 0,
//
// in the variables w = [z; p; n] (n + 2m), D_R = diag(min(1, 1/|z_R|)), zeta = sqrt(mu) with the current
// barrier parameter of the restoration problem (the proximity term fades as the phase converges). Everything
// is evaluated through the original structure, including its Riccati recursion: the rows of p and n are
// eliminated from each Newton system, which leaves the original system with the dual regularisation D =
// 1/(Sigma_p + delta_w) + 1/(Sigma_n + delta_w) (see riccati_kkt.hpp). The Hessian is that of lambda'g only
// (the objective's is zeta D_R^2, diagonal). Workspace is sized by resize().

#include "ocp/ocp_structure.hpp"

namespace tcbench::detail {

class RestorationStructure final : public OcpStructure {
 public:
  void resize(int n, int m);
  /// A restoration of `original` (which stays bound to its problem) from its iterate z_ref.
  void start(OcpStructure& original, const Vector& z_ref, double rho);

  [[nodiscard]] int num_variables() const override { return n_ + 2 * m_; }
  [[nodiscard]] int num_constraints() const override { return m_; }
  void bind(const Problem&, const TerminalCost&, const VectorView&) override {}
  bool set_barrier_parameter(double mu) override;
  bool values(const Vector& w, Vector& g, double& objective) override;
  bool first_order(const Vector& w, Vector& g, double& objective, Vector& gradient) override;
  void jacobian_transpose_times(const Vector& y, Vector& out) const override;
  bool hessian(const Vector& w, const Vector& lambda, double objective_factor) override;
  bool factor(const Vector& sigma, double delta_w, bool identity_hessian,
              const Vector* dual_regularization) override;
  void solve(const Vector& gradient, const Vector& g, Vector& dw, Vector& lambda_plus) override;
  void multiply(const Vector& dw, const Vector& lambda, Vector& out_w, Vector& out_g) const override;

 private:
  double objective(const Vector& w) const;

  OcpStructure* orig_ = nullptr;
  int n_ = 0, m_ = 0;
  double rho_ = 0.0, zeta_ = 0.0, objective_factor_ = 1.0;
  Vector z_ref_, dr2_;                        // z_R and D_R^2
  Vector z_, grad_z_, sigma_z_, rhs_z_, dz_;  // z-parts (n)
  mutable Vector jt_, mz_;
  Vector hp_, hn_, dreg_, g_tilde_;  // eliminated p and n rows (m)
};

}  // namespace tcbench::detail
