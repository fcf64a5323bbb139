// The restoration phase of InteriorPoint (interior_point.hpp): when the line search fails, a second
// interior-point method minimises the l1 constraint violation (restoration_structure.hpp) from the
// current iterate and hands its iterate back as soon as the regular phase's filter accepts it (Ipopt's
// RestoMinC_1Nrm with RestoFilterConvergenceCheck). Converging to an infeasible point instead means the
// problem is locally infeasible.
#include <algorithm>
#include <cmath>

#include "ocp/interior_point.hpp"
#include "ocp/interior_point_constants.hpp"

namespace tcbench::detail {

SolveStatus InteriorPoint::restore() {
  // At a point that is feasible already there is nothing to restore (Ipopt's test).
  if (err_.theta <= 1e-2 * set_->tol) return SolveStatus::kRestorationFailed;
  ++stats_->restorations;
  const double mu = std::max(mu_, err_.primal);
  resto_nlp_->start(*nlp_, z_, kRestoPenalty);
  start_restoration_point(mu, kRestoPenalty);
  InteriorPointSettings s = *set_;
  s.mu_init = mu;
  s.bound_push = 0.0;  // the iterate is interior already
  s.scaling_max_gradient = 0.0;
  s.restoration = false;
  s.given_bound_multipliers = true;
  s.max_iter = std::max(1, set_->max_iter - iter_);
  s.monitor = &return_test_;
  return_test_.start_infeasibility = err_.primal;
  RiccatiSolveStats inner;
  double objective = 0.0;
  const SolveStatus status =
      resto_ip_->solve(*resto_nlp_, resto_lo_, resto_hi_, false, s, resto_point_, objective, inner);
  stats_->restoration_iterations += inner.iterations;
  stats_->factorizations += inner.factorizations;
  stats_->inertia_corrections += inner.inertia_corrections;
  stats_->backtracks += inner.backtracks;
  stats_->second_order_corrections += inner.second_order_corrections;
  if (status == SolveStatus::kUserStop) {
    iter_ += inner.iterations - 1;  // the main loop counts the step that returns
    leave_restoration(resto_point_.z);
    return SolveStatus::kSuccess;
  }
  iter_ += inner.iterations;
  if (status == SolveStatus::kSuccess || status == SolveStatus::kAcceptable) {
    // The restoration problem is solved without a point the regular phase accepts: a local minimiser
    // of the constraint violation, i.e. infeasible, unless it is (nearly) feasible after all.
    z_trial_ = resto_point_.z.head(n_);
    double f = 0.0;
    const bool feasible =
        nlp_->values(z_trial_, g_trial_, f) && g_trial_.lpNorm<Eigen::Infinity>() <= 1e2 * set_->tol;
    return feasible ? SolveStatus::kRestorationFailed : SolveStatus::kInfeasible;
  }
  if (status == SolveStatus::kMaxIterations || status == SolveStatus::kMaxCpuTime ||
      status == SolveStatus::kInvalidNumberDetected) {
    return status;
  }
  return SolveStatus::kRestorationFailed;
}

// Ipopt's start of the restoration problem: z as it is, p and n minimising it for fixed z (so that
// g - p + n = 0), bound multipliers min(rho, z_L/U) for z and mu/p, mu/n for the slacks.
void InteriorPoint::start_restoration_point(double mu, double rho) {
  PrimalDual& w = resto_point_;
  w.z.head(n_) = z_;
  w.z_lower.setZero();
  w.z_upper.setZero();
  for (int i = 0; i < m_; ++i) {
    const double c = g_(i);
    const double a = mu / (2.0 * rho) - 0.5 * c;
    const double nv = a + std::sqrt(a * a + c * mu / (2.0 * rho));
    w.z(n_ + i) = c + nv;
    w.z(n_ + m_ + i) = nv;
    w.z_lower(n_ + i) = mu / (c + nv);
    w.z_lower(n_ + m_ + i) = mu / nv;
  }
  for (int i : lower_idx_) w.z_lower(i) = std::min(rho, zl_(i));
  for (int i : upper_idx_) w.z_upper(i) = std::min(rho, zu_(i));
  w.lambda.setZero();
  resto_lo_.head(n_) = lo_;
  resto_hi_.head(n_) = hi_;
  resto_lo_.tail(2 * m_).setZero();
  resto_hi_.tail(2 * m_).setConstant(INFINITY);
}

// The restoration phase's z becomes the iterate. As Ipopt does, the bound multipliers take one Newton
// step for complementarity in which the restoration's whole primal progress is the primal step (reset to
// 1 if they grow beyond bound_mult_reset_threshold), and the equality multipliers restart from zero.
void InteriorPoint::leave_restoration(const Vector& w) {
  z_trial_ = w.head(n_);
  dzl_.setZero();
  dzu_.setZero();
  for (int i : lower_idx_) {
    const double s_old = z_(i) - lo_(i), s_new = z_trial_(i) - lo_(i);
    dzl_(i) = (mu_ + zl_(i) * (s_old - s_new)) / s_old - zl_(i);
  }
  for (int i : upper_idx_) {
    const double s_old = hi_(i) - z_(i), s_new = hi_(i) - z_trial_(i);
    dzu_(i) = (mu_ + zu_(i) * (s_old - s_new)) / s_old - zu_(i);
  }
  const double alpha = dual_fraction_to_boundary(dzl_, dzu_);
  dzl_ *= alpha;
  dzu_ *= alpha;
  const double largest = std::max((zl_ + dzl_).maxCoeff(), (zu_ + dzu_).maxCoeff());
  if (largest > kBoundMultResetThreshold) {
    for (int i : lower_idx_) dzl_(i) = 1.0 - zl_(i);
    for (int i : upper_idx_) dzu_(i) = 1.0 - zu_(i);
  }
  lam_plus_ = -lam_;
  barrier_sums(z_trial_, log_sum_trial_, linear_sum_trial_);
  accept_trial(1.0, 1.0);
  soft_restoration_.leave();
  tiny_step_last_ = false;
}

// Back to the regular phase once the constraint violation has dropped by kRequiredInfeasibilityReduction
// and the point is acceptable to the regular phase's filter and reference point.
bool InteriorPoint::ReturnTest::stop(const Vector& w) {
  InteriorPoint& o = *outer;
  o.z_trial_ = w.head(o.n_);
  double f = 0.0;
  if (!o.nlp_->values(o.z_trial_, o.g_trial_, f)) return false;
  const double infeasibility = o.g_trial_.lpNorm<Eigen::Infinity>();
  if (infeasibility > std::max(kRequiredInfeasibilityReduction * start_infeasibility,
                               std::min(o.set_->tol, kConstrViolTol))) {
    return false;
  }
  double log_sum = 0.0, linear_sum = 0.0;
  o.barrier_sums(o.z_trial_, log_sum, linear_sum);
  return o.filter_.acceptable_after_restoration(o.g_trial_.lpNorm<1>(),
                                                o.barrier(o.sf_ * f, log_sum, linear_sum));
}

}  // namespace tcbench::detail
