#include "ocp/restoration_structure.hpp"

#include <algorithm>
#include <cmath>

namespace tcbench::detail {

void RestorationStructure::resize(int n, int m) {
  n_ = n;
  m_ = m;
  for (Vector* v : {&z_ref_, &dr2_, &z_, &grad_z_, &sigma_z_, &rhs_z_, &dz_, &jt_, &mz_}) v->resize(n);
  for (Vector* v : {&hp_, &hn_, &dreg_, &g_tilde_}) v->resize(m);
}

void RestorationStructure::start(OcpStructure& original, const Vector& z_ref, double rho) {
  orig_ = &original;
  rho_ = rho;
  z_ref_ = z_ref;
  dr2_ = z_ref.cwiseAbs().cwiseInverse().cwiseMin(1.0).cwiseAbs2();
}

bool RestorationStructure::set_barrier_parameter(double mu) {
  zeta_ = std::sqrt(mu);  // Ipopt's resto_proximity_weight (1) times mu^0.5
  return true;
}

double RestorationStructure::objective(const Vector& w) const {
  const double slack = w.segment(n_, m_).sum() + w.tail(m_).sum();
  return rho_ * slack + 0.5 * zeta_ * dr2_.dot((w.head(n_) - z_ref_).cwiseAbs2());
}

bool RestorationStructure::values(const Vector& w, Vector& g, double& objective_value) {
  z_ = w.head(n_);
  double unused = 0.0;
  if (!orig_->values(z_, g, unused)) return false;
  g += w.tail(m_) - w.segment(n_, m_);
  objective_value = objective(w);
  return std::isfinite(objective_value);
}

bool RestorationStructure::first_order(const Vector& w, Vector& g, double& objective_value,
                                       Vector& gradient) {
  z_ = w.head(n_);
  double unused = 0.0;
  if (!orig_->first_order(z_, g, unused, grad_z_)) return false;
  g += w.tail(m_) - w.segment(n_, m_);
  objective_value = objective(w);
  gradient.head(n_) = zeta_ * dr2_.cwiseProduct(z_ - z_ref_);
  gradient.tail(2 * m_).setConstant(rho_);
  return std::isfinite(objective_value);
}

void RestorationStructure::jacobian_transpose_times(const Vector& y, Vector& out) const {
  orig_->jacobian_transpose_times(y, jt_);
  out.head(n_) = jt_;
  out.segment(n_, m_) = -y;
  out.tail(m_) = y;
}

bool RestorationStructure::hessian(const Vector& w, const Vector& lambda, double objective_factor) {
  z_ = w.head(n_);
  objective_factor_ = objective_factor;
  return orig_->hessian(z_, lambda, 0.0);  // the original objective is not part of this problem
}

bool RestorationStructure::factor(const Vector& sigma, double delta_w, bool identity_hessian, const Vector*) {
  sigma_z_ = sigma.head(n_) + (objective_factor_ * zeta_) * dr2_;
  if (identity_hessian) {
    hp_.setOnes();
    hn_.setOnes();
  } else {
    hp_ = sigma.segment(n_, m_).array() + delta_w;
    hn_ = sigma.tail(m_).array() + delta_w;
  }
  dreg_ = hp_.cwiseInverse() + hn_.cwiseInverse();
  return orig_->factor(sigma_z_, delta_w, identity_hessian, &dreg_);
}

// p-rows: H_p dp - lambda+ = -grad_p, n-rows: H_n dn + lambda+ = -grad_n, so that
// J dz - dp + dn = -g becomes J dz - D lambda+ = -(g + grad_p/H_p - grad_n/H_n).
void RestorationStructure::solve(const Vector& gradient, const Vector& g, Vector& dw, Vector& lambda_plus) {
  g_tilde_ = g + gradient.segment(n_, m_).cwiseQuotient(hp_) - gradient.tail(m_).cwiseQuotient(hn_);
  rhs_z_ = gradient.head(n_);
  orig_->solve(rhs_z_, g_tilde_, dz_, lambda_plus);
  dw.head(n_) = dz_;
  dw.segment(n_, m_) = (lambda_plus - gradient.segment(n_, m_)).cwiseQuotient(hp_);
  dw.tail(m_) = -(lambda_plus + gradient.tail(m_)).cwiseQuotient(hn_);
}

// The (z, p, n) system itself: the z-rows through the original structure (whose last factorisation had
// this problem's H_z), the slack rows H_p dp - lambda and H_n dn + lambda, and J dz - dp + dn.
void RestorationStructure::multiply(const Vector& dw, const Vector& lambda, Vector& out_w,
                                    Vector& out_g) const {
  jt_ = dw.head(n_);
  orig_->multiply(jt_, lambda, mz_, out_g);
  out_w.head(n_) = mz_;
  out_w.segment(n_, m_) = hp_.cwiseProduct(dw.segment(n_, m_)) - lambda;
  out_w.tail(m_) = hn_.cwiseProduct(dw.tail(m_)) + lambda;
  out_g += dw.tail(m_) - dw.segment(n_, m_);
}

}  // namespace tcbench::detail
