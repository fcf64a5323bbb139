// The globalisation of InteriorPoint (interior_point.hpp): Ipopt's backtracking filter line search with
// second-order corrections, tiny-step handling and the fallbacks (soft restoration, restoration phase).
#include <algorithm>
#include <cmath>

#include "ocp/interior_point.hpp"
#include "ocp/interior_point_constants.hpp"

namespace tcbench::detail {

bool InteriorPoint::evaluate_trial(double alpha, const Vector& dz) {
  z_trial_ = z_ + alpha * dz;
  if (!nlp_->values(z_trial_, g_trial_, obj_trial_)) return false;
  obj_trial_ *= sf_;
  theta_trial_ = g_trial_.lpNorm<1>();
  barrier_sums(z_trial_, log_sum_trial_, linear_sum_trial_);
  phi_trial_ = barrier(obj_trial_, log_sum_trial_, linear_sum_trial_);
  return std::isfinite(phi_trial_);
}

// The step is below rounding in every component and the point is nearly feasible (Ipopt's test).
bool InteriorPoint::tiny_step() const {
  for (int i = 0; i < n_; ++i) {
    if (std::abs(dz_(i)) / (1.0 + std::abs(z_(i))) > kTinyStepTol) return false;
  }
  return err_.theta <= 1e-4;
}

InteriorPoint::StepOutcome InteriorPoint::line_search(SolveStatus& failure) {
  filter_.begin(err_.theta, barrier(obj_, log_sum_, linear_sum_), bgrad_.dot(dz_));
  bool accepted = false;
  bool dual_step_pending = true;  // the soft restoration step moves the multipliers itself
  double alpha_primal = 0.0;
  if (tiny_step()) {
    // Take the step unchecked; two tiny steps in a row force a barrier decrease (or the end).
    alpha_primal = primal_fraction_to_boundary(dz_);
    accepted = evaluate_trial(alpha_primal, dz_);
    if (accepted && tiny_step_last_) tiny_step_flag_ = true;
    tiny_step_last_ = lam_plus_.lpNorm<Eigen::Infinity>() < kTinyStepYTol;
  } else {
    tiny_step_last_ = false;
  }
  if (!accepted && soft_restoration_.active) {
    dual_step_pending = false;
    bool satisfies_filter = false;
    accepted = ++soft_restoration_.steps <= kMaxSoftRestoIters && soft_restoration_step(satisfies_filter);
    if (accepted && satisfies_filter) soft_restoration_.leave();
  } else if (!accepted) {
    double alpha_test = 0.0;
    accepted = backtrack(alpha_primal, alpha_test);
    if (accepted) filter_.update_after_accept(phi_trial_, alpha_test);
  }
  if (accepted) {
    if (dual_step_pending) accept_trial(alpha_primal, dual_fraction_to_boundary(dzl_, dzu_));
    return StepOutcome::kAccepted;
  }
  // The line search failed: Ipopt's soft restoration phase, then the restoration phase.
  if (!soft_restoration_.active) {
    filter_.augment();
    bool satisfies_filter = false;
    if (soft_restoration_step(satisfies_filter)) {
      soft_restoration_.active = !satisfies_filter;
      return StepOutcome::kAccepted;
    }
  }
  if (current_is_acceptable(err_)) {
    failure = SolveStatus::kAcceptable;
  } else if (!set_->restoration) {
    failure = SolveStatus::kRestorationFailed;
  } else if ((failure = restore()) == SolveStatus::kSuccess) {
    return StepOutcome::kAccepted;  // the restoration phase's point replaced the iterate
  }
  return StepOutcome::kFailed;
}

bool InteriorPoint::backtrack(double& alpha_primal, double& alpha_test) {
  const double alpha_max = primal_fraction_to_boundary(dz_);
  const double alpha_min = filter_.alpha_min();
  double alpha = alpha_max;
  for (int steps = 0; alpha > alpha_min || steps == 0; ++steps, alpha *= kAlphaRedFactor) {
    const bool evaluated = evaluate_trial(alpha, dz_);  // an evaluation error just shortens the step
    if (evaluated && filter_.acceptable(theta_trial_, phi_trial_, alpha)) {
      alpha_primal = alpha_test = alpha;
      return true;
    }
    if (evaluated && steps == 0 && err_.theta <= theta_trial_) {
      double alpha_soc = 0.0;
      if (second_order_correction(alpha_max, alpha_soc)) {
        alpha_primal = alpha_soc;
        alpha_test = alpha_max;  // the acceptance tests use the original step size
        return true;
      }
    }
    ++stats_->backtracks;
  }
  return false;
}

// Corrects the full step for the curvature of g: solve the same system with g replaced by
// g_soc = alpha g_soc + g(trial), up to max_soc times while theta keeps dropping by kappa_soc.
bool InteriorPoint::second_order_correction(double alpha_max, double& alpha_soc) {
  g_soc_ = g_;
  double theta_old = 0.0;
  double theta = theta_trial_;
  double alpha = alpha_max;
  for (int count = 0; count < set_->max_soc && (count == 0 || theta <= kKappaSoc * theta_old); ++count) {
    theta_old = theta;
    g_soc_ = alpha * g_soc_ + g_trial_;
    solve_kkt(bgrad_, g_soc_, dz_soc_, lam_soc_);
    alpha = primal_fraction_to_boundary(dz_soc_);
    if (!evaluate_trial(alpha, dz_soc_)) return false;
    if (filter_.acceptable(theta_trial_, phi_trial_, alpha_max)) {
      std::swap(dz_, dz_soc_);
      lam_soc_ -= lam_;
      std::swap(lam_plus_, lam_soc_);
      bound_multiplier_steps(dz_, dzl_, dzu_);
      alpha_soc = alpha;
      ++stats_->second_order_corrections;
      return true;
    }
    theta = theta_trial_;
  }
  return false;
}

// Ipopt's soft restoration: the full primal-dual step (one step size for all) is taken when it is
// acceptable to the filter or reduces the primal-dual error of the barrier problem.
bool InteriorPoint::soft_restoration_step(bool& satisfies_filter) {
  satisfies_filter = false;
  const double alpha = std::min(primal_fraction_to_boundary(dz_), dual_fraction_to_boundary(dzl_, dzu_));
  if (!evaluate_trial(alpha, dz_)) return false;
  if (filter_.acceptable(theta_trial_, phi_trial_, 0.0)) {
    satisfies_filter = true;
    accept_trial(alpha, alpha);
    return true;
  }
  auto compl_sum = [&](const Vector& z, const Vector& zl, const Vector& zu) {
    double sum = 0.0;
    for (int i : lower_idx_) sum += std::abs((z(i) - lo_(i)) * zl(i) - mu_);
    for (int i : upper_idx_) sum += std::abs((hi_(i) - z(i)) * zu(i) - mu_);
    return sum;
  };
  const double count = n_ + m_ + static_cast<double>(lower_idx_.size() + upper_idx_.size());
  const double current = (grad_lag_.lpNorm<1>() + err_.theta + compl_sum(z_, zl_, zu_)) / count;
  // The trial point's Lagrangian gradient needs its Jacobian (the current one is not needed any more).
  double objective = 0.0;
  if (!nlp_->first_order(z_trial_, g_trial_, objective, grad_trial_)) return false;
  lam_soc_ = lam_ + alpha * lam_plus_;
  dzl_soc_ = zl_ + alpha * dzl_;
  dzu_soc_ = zu_ + alpha * dzu_;
  nlp_->jacobian_transpose_times(lam_soc_, dz_soc_);
  dz_soc_ += sf_ * grad_trial_ - dzl_soc_ + dzu_soc_;
  const double trial = (dz_soc_.lpNorm<1>() + theta_trial_ + compl_sum(z_trial_, dzl_soc_, dzu_soc_)) / count;
  if (!(trial <= kSoftRestoReduction * current)) return false;
  accept_trial(alpha, alpha);
  return true;
}

}  // namespace tcbench::detail
