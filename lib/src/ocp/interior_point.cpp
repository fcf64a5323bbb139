// Ipopt's interior-point iteration on an OcpStructure (see interior_point.hpp). The constants are Ipopt's
// defaults, named as its options are; the line search is in interior_point_line_search.cpp.
#include "ocp/interior_point.hpp"

#include <algorithm>
#include <cmath>

#include "ocp/interior_point_constants.hpp"
#include "tcbench/stopwatch.hpp"

namespace tcbench::detail {

double KktErrors::nlp_error() const { return std::max({dual / s_d, primal, compl_zero / s_c}); }
double KktErrors::barrier_error() const { return std::max({dual / s_d, primal, compl_mu / s_c}); }

InteriorPoint::InteriorPoint() = default;
InteriorPoint::~InteriorPoint() = default;

void InteriorPoint::resize(int n, int m, int max_iter, bool with_restoration) {
  n_ = n;
  m_ = m;
  for (Vector* v :
       {&lo_, &hi_,  &z_,   &zl_,     &zu_,      &grad_,    &jtl_,     &grad_lag_,   &sigma_, &bgrad_,
        &dz_, &dzl_, &dzu_, &dz_soc_, &dzl_soc_, &dzu_soc_, &z_trial_, &grad_trial_, &res_z_, &corr_z_}) {
    v->resize(n);
  }
  for (Vector* v : {&lam_, &g_, &lam_plus_, &lam_soc_, &g_soc_, &g_trial_, &res_g_, &corr_g_}) v->resize(m);
  lower_idx_.reserve(static_cast<std::size_t>(n));
  upper_idx_.reserve(static_cast<std::size_t>(n));
  has_lo_.resize(static_cast<std::size_t>(n));
  has_hi_.resize(static_cast<std::size_t>(n));
  // At most one filter entry per iteration; beyond this the oldest entries are dropped.
  filter_.reserve(std::min(max_iter, 10000) + 8);
  if (with_restoration) {
    resto_nlp_ = std::make_unique<RestorationStructure>();
    resto_nlp_->resize(n, m);
    resto_ip_ = std::make_unique<InteriorPoint>();
    resto_ip_->resize(n + 2 * m, m, max_iter, false);
    for (Vector* v :
         {&resto_point_.z, &resto_point_.z_lower, &resto_point_.z_upper, &resto_lo_, &resto_hi_}) {
      v->resize(n + 2 * m);
    }
    resto_point_.lambda.resize(m);
    return_test_.outer = this;
  }
}

SolveStatus InteriorPoint::solve(OcpStructure& nlp, const Vector& lower, const Vector& upper, bool warm_start,
                                 const InteriorPointSettings& settings, PrimalDual& point, double& objective,
                                 RiccatiSolveStats& stats) {
  nlp_ = &nlp;
  set_ = &settings;
  stats_ = &stats;
  stats = RiccatiSolveStats{};
  cpu_start_ = settings.cpu_start;
  // Nothing carries over from an earlier solve: results depend on this solve's inputs only.
  iter_ = 0;
  acceptable_counter_ = 0;
  tiny_step_flag_ = tiny_step_last_ = false;
  soft_restoration_.leave();
  delta_w_last_ = 0.0;
  sf_ = 1.0;
  err_ = KktErrors{};
  filter_.start_solve();
  z_ = point.z;
  zl_.setZero();
  zu_.setZero();
  lam_.setZero();
  obj_ = 0.0;

  nlp.set_barrier_parameter(settings.mu_init);
  SolveStatus status = SolveStatus::kInvalidProblemDefinition;
  if (set_bounds(lower, upper)) {
    status = initialize(point, warm_start) ? run() : SolveStatus::kInvalidNumberDetected;
  }
  finish(point, objective);
  stats.status = status;
  return status;
}

SolveStatus InteriorPoint::run() {
  SolveStatus status = SolveStatus::kInternalError;
  for (;;) {
    if (check_convergence(status)) return status;
    if (!nlp_->hessian(z_, lam_, sf_)) return SolveStatus::kInvalidNumberDetected;
    if (!update_barrier()) return SolveStatus::kSearchDirectionTooSmall;
    if (!compute_direction()) return SolveStatus::kStepComputationError;
    if (line_search(status) == StepOutcome::kFailed) return status;
    ++iter_;
    if (!nlp_->first_order(z_, g_, obj_, grad_)) return SolveStatus::kInvalidNumberDetected;
    obj_ *= sf_;
    grad_ *= sf_;
  }
}

bool InteriorPoint::set_bounds(const Vector& lower, const Vector& upper) {
  lo_ = lower;
  hi_ = upper;
  lower_idx_.clear();
  upper_idx_.clear();
  for (int i = 0; i < n_; ++i) {
    const auto k = static_cast<std::size_t>(i);
    has_lo_[k] = std::isfinite(lo_(i)) ? 1 : 0;
    has_hi_[k] = std::isfinite(hi_(i)) ? 1 : 0;
    if (has_lo_[k] && has_hi_[k] && lo_(i) > hi_(i)) return false;
    if (has_lo_[k]) lower_idx_.push_back(i);
    if (has_hi_[k]) upper_idx_.push_back(i);
  }
  return true;
}

bool InteriorPoint::initialize(const PrimalDual& start, bool warm_start) {
  // Ipopt's gradient-based scaling: the objective is multiplied by s_f <= 1 so that its gradient at the
  // user's starting point has max-norm <= scaling_max_gradient. Tolerances refer to the scaled problem.
  if (!nlp_->first_order(z_, g_, obj_, grad_)) return false;
  const double gmax = grad_.lpNorm<Eigen::Infinity>();
  if (set_->scaling_max_gradient > 0.0 && gmax > set_->scaling_max_gradient) {
    sf_ = std::max(set_->scaling_max_gradient / gmax, kScalingMinValue);
  }
  z_trial_ = z_;
  push_into_bounds(set_->bound_push, set_->bound_frac);
  if (z_trial_ != z_ && !nlp_->first_order(z_, g_, obj_, grad_)) return false;
  obj_ *= sf_;
  grad_ *= sf_;
  initial_multipliers(start, warm_start);
  barrier_sums(z_, log_sum_, linear_sum_);
  mu_ = set_->mu_init;
  tau_ = std::max(kTauMin, 1.0 - mu_);
  return true;
}

// x <- max(x, lo + p_L), min(x, hi - p_U), p = min(push max(1, |bound|), frac (hi - lo)) (W&B 2006, 3.6).
void InteriorPoint::push_into_bounds(double push, double frac) {
  for (int i = 0; i < n_; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const double width = (has_lo_[k] && has_hi_[k]) ? hi_(i) - lo_(i) : INFINITY;
    if (has_lo_[k])
      z_(i) = std::max(z_(i), lo_(i) + std::min(push * std::max(1.0, std::abs(lo_(i))), frac * width));
    if (has_hi_[k])
      z_(i) = std::min(z_(i), hi_(i) - std::min(push * std::max(1.0, std::abs(hi_(i))), frac * width));
  }
}

void InteriorPoint::initial_multipliers(const PrimalDual& start, bool warm_start) {
  if (warm_start) {
    // The previous solution's multipliers, in the scaled problem, capped and pushed off zero.
    for (int i : lower_idx_)
      zl_(i) = std::max(std::min(sf_ * start.z_lower(i), kWarmMultInitMax), set_->mult_bound_push);
    for (int i : upper_idx_)
      zu_(i) = std::max(std::min(sf_ * start.z_upper(i), kWarmMultInitMax), set_->mult_bound_push);
    lam_ = (sf_ * start.lambda).cwiseMax(-kWarmMultInitMax).cwiseMin(kWarmMultInitMax);
    return;
  }
  for (int i : lower_idx_) zl_(i) = set_->given_bound_multipliers ? start.z_lower(i) : kBoundMultInitVal;
  for (int i : upper_idx_) zu_(i) = set_->given_bound_multipliers ? start.z_upper(i) : kBoundMultInitVal;
  // Least-squares multipliers: [I J'; J 0] [w; lambda] = [-(grad f - z_L + z_U); 0], by the same sweep.
  sigma_.setZero();
  g_soc_.setZero();
  lam_.setZero();
  if (!nlp_->factor(sigma_, 0.0, /*identity_hessian=*/true, nullptr)) return;
  bgrad_ = grad_ - zl_ + zu_;
  solve_kkt(bgrad_, g_soc_, dz_, lam_);
  if (!lam_.allFinite() || lam_.lpNorm<Eigen::Infinity>() > kConstrMultInitMax) lam_.setZero();
}

KktErrors InteriorPoint::errors(double mu) {
  KktErrors e;
  nlp_->jacobian_transpose_times(lam_, jtl_);
  grad_lag_ = grad_ + jtl_ - zl_ + zu_;
  e.dual = grad_lag_.lpNorm<Eigen::Infinity>();
  e.primal = g_.lpNorm<Eigen::Infinity>();
  e.theta = g_.lpNorm<1>();
  for (int i : lower_idx_) {
    const double c = (z_(i) - lo_(i)) * zl_(i);
    e.compl_zero = std::max(e.compl_zero, std::abs(c));
    e.compl_mu = std::max(e.compl_mu, std::abs(c - mu));
  }
  for (int i : upper_idx_) {
    const double c = (hi_(i) - z_(i)) * zu_(i);
    e.compl_zero = std::max(e.compl_zero, std::abs(c));
    e.compl_mu = std::max(e.compl_mu, std::abs(c - mu));
  }
  // Ipopt's s_d and s_c: large multipliers make the dual and complementarity errors relative.
  const double n_bounds = static_cast<double>(lower_idx_.size() + upper_idx_.size());
  const double z_sum = zl_.lpNorm<1>() + zu_.lpNorm<1>();
  e.s_d = std::max(kSMax, (lam_.lpNorm<1>() + z_sum) / (m_ + n_bounds)) / kSMax;
  if (n_bounds > 0) e.s_c = std::max(kSMax, z_sum / n_bounds) / kSMax;
  return e;
}

bool InteriorPoint::current_is_acceptable(const KktErrors& e) const {
  return e.nlp_error() <= set_->acceptable_tol && e.dual / sf_ <= kAcceptableDualInfTol &&
         e.primal <= kAcceptableConstrViolTol && e.compl_zero / sf_ <= kAcceptableComplInfTol;
}

bool InteriorPoint::check_convergence(SolveStatus& status) {
  err_ = errors(mu_);
  if (set_->monitor != nullptr && iter_ > 0 && set_->monitor->stop(z_)) {
    status = SolveStatus::kUserStop;
    return true;
  }
  if (err_.nlp_error() <= set_->tol && err_.dual / sf_ <= kDualInfTol && err_.primal <= kConstrViolTol &&
      err_.compl_zero / sf_ <= kComplInfTol) {
    status = SolveStatus::kSuccess;
    return true;
  }
  if (current_is_acceptable(err_)) {
    if (++acceptable_counter_ >= kAcceptableIter) {
      status = SolveStatus::kAcceptable;
      return true;
    }
  } else {
    acceptable_counter_ = 0;
  }
  if (z_.lpNorm<Eigen::Infinity>() > kDivergingIteratesTol) {
    status = SolveStatus::kDivergingIterates;
  } else if (iter_ >= set_->max_iter) {
    status = SolveStatus::kMaxIterations;
  } else if (thread_cpu_seconds() - cpu_start_ >= set_->max_cpu_time) {
    status = SolveStatus::kMaxCpuTime;
  } else {
    return false;
  }
  return true;
}

// Monotone (Fiacco-McCormick) update; false when a tiny step asks for a decrease that is not possible
// any more (Ipopt: "solved to best possible numerical accuracy").
bool InteriorPoint::update_barrier() {
  auto compl_mu = [&](double mu) {
    double worst = 0.0;
    for (int i : lower_idx_) worst = std::max(worst, std::abs((z_(i) - lo_(i)) * zl_(i) - mu));
    for (int i : upper_idx_) worst = std::max(worst, std::abs((hi_(i) - z_(i)) * zu_(i) - mu));
    return worst;
  };
  double error = err_.barrier_error();
  bool tiny = tiny_step_flag_;
  tiny_step_flag_ = false;
  bool done = false;
  while ((error <= kBarrierTolFactor * mu_ || tiny) && !done) {
    double mu = std::min(kMuLinearDecrease * mu_, std::pow(mu_, kMuSuperlinearPower));
    mu = std::max(mu, std::min(set_->tol, sf_ * kComplInfTol) / (kBarrierTolFactor + 1.0));
    const bool changed = mu != mu_;
    if (!changed && tiny) return false;
    mu_ = mu;
    tau_ = std::max(kTauMin, 1.0 - mu_);
    if (changed && nlp_->set_barrier_parameter(mu_)) {
      // The objective itself depends on mu: evaluate it again at the current point (where it was
      // evaluated before, so this does not fail in practice).
      if (!nlp_->first_order(z_, g_, obj_, grad_)) return false;
      obj_ *= sf_;
      grad_ *= sf_;
      err_ = errors(mu_);
    }
    if (changed) {
      error = std::max({err_.dual / err_.s_d, err_.primal, compl_mu(mu_) / err_.s_c});
      done = error > kBarrierTolFactor * mu_;
    } else {
      done = true;
    }
    if (done && changed) {  // a new barrier problem: a new filter
      filter_.reset();
      soft_restoration_.leave();
    }
    tiny = false;
  }
  return true;
}

// Newton step of the barrier problem with the bound multipliers eliminated, inertia-corrected.
bool InteriorPoint::compute_direction() {
  sigma_.setZero();
  bgrad_ = grad_;
  for (int i : lower_idx_) {
    const double s = z_(i) - lo_(i);
    sigma_(i) += zl_(i) / s;
    bgrad_(i) -= mu_ / s;
    if (!has_hi_[static_cast<std::size_t>(i)])
      bgrad_(i) += kKappaD * mu_;  // Ipopt's damping of one-sided bounds
  }
  for (int i : upper_idx_) {
    const double s = hi_(i) - z_(i);
    sigma_(i) += zu_(i) / s;
    bgrad_(i) += mu_ / s;
    if (!has_lo_[static_cast<std::size_t>(i)]) bgrad_(i) -= kKappaD * mu_;
  }
  ++stats_->factorizations;
  if (!nlp_->factor(sigma_, 0.0, false, nullptr)) {
    double delta = delta_w_last_ == 0.0 ? kFirstHessianPerturbation
                                        : std::max(kMinHessianPerturbation, kPerturbDecFact * delta_w_last_);
    for (;;) {
      ++stats_->factorizations;
      if (nlp_->factor(sigma_, delta, false, nullptr)) break;
      delta *= (delta_w_last_ == 0.0 || 1e5 * delta_w_last_ < delta) ? kPerturbIncFactFirst : kPerturbIncFact;
      if (delta > kMaxHessianPerturbation) {
        delta_w_last_ = 0.0;
        return false;
      }
    }
    delta_w_last_ = delta;
    ++stats_->inertia_corrections;
    stats_->last_delta_w = delta;
  }
  solve_kkt(bgrad_, g_, dz_, lam_plus_);
  if (!dz_.allFinite() || !lam_plus_.allFinite()) return false;
  lam_plus_ -= lam_;  // from here on the multiplier step
  bound_multiplier_steps(dz_, dzl_, dzu_);
  return true;
}

// The Newton system H dz + J' lambda = -gradient, J dz = -g with Ipopt's iterative refinement: while the
// residual is large relative to the solution and the right-hand side (residual_ratio_max), correct with
// the same factorisation (at most max_refinement_steps times). The eliminated slacks of the restoration
// phase make these systems badly scaled; the recursion alone then loses digits that matter.
void InteriorPoint::solve_kkt(const Vector& gradient, const Vector& g, Vector& dz, Vector& lambda_plus) {
  nlp_->solve(gradient, g, dz, lambda_plus);
  const double rhs = std::max(gradient.lpNorm<Eigen::Infinity>(), g.lpNorm<Eigen::Infinity>());
  for (int step = 0; step < kMaxRefinementSteps; ++step) {
    nlp_->multiply(dz, lambda_plus, res_z_, res_g_);
    res_z_ = -gradient - res_z_;
    res_g_ = -g - res_g_;
    const double residual = std::max(res_z_.lpNorm<Eigen::Infinity>(), res_g_.lpNorm<Eigen::Infinity>());
    const double solution = std::max(dz.lpNorm<Eigen::Infinity>(), lambda_plus.lpNorm<Eigen::Infinity>());
    if (!(residual > kResidualRatioMax * (std::min(solution, kMaxCond * rhs) + rhs))) return;
    res_z_ = -res_z_;
    res_g_ = -res_g_;
    nlp_->solve(res_z_, res_g_, corr_z_, corr_g_);
    dz += corr_z_;
    lambda_plus += corr_g_;
  }
}

// The eliminated rows: dz_L = mu/s_L - z_L - (z_L/s_L) dz, dz_U = mu/s_U - z_U + (z_U/s_U) dz.
void InteriorPoint::bound_multiplier_steps(const Vector& dz, Vector& dzl, Vector& dzu) const {
  dzl.setZero();
  dzu.setZero();
  for (int i : lower_idx_) {
    const double s = z_(i) - lo_(i);
    dzl(i) = (mu_ - zl_(i) * dz(i)) / s - zl_(i);
  }
  for (int i : upper_idx_) {
    const double s = hi_(i) - z_(i);
    dzu(i) = (mu_ + zu_(i) * dz(i)) / s - zu_(i);
  }
}

double InteriorPoint::primal_fraction_to_boundary(const Vector& dz) const {
  double alpha = 1.0;
  for (int i : lower_idx_) {
    if (dz(i) < 0.0) alpha = std::min(alpha, -tau_ * (z_(i) - lo_(i)) / dz(i));
  }
  for (int i : upper_idx_) {
    if (dz(i) > 0.0) alpha = std::min(alpha, tau_ * (hi_(i) - z_(i)) / dz(i));
  }
  return alpha;
}

double InteriorPoint::dual_fraction_to_boundary(const Vector& dzl, const Vector& dzu) const {
  double alpha = 1.0;
  for (int i : lower_idx_) {
    if (dzl(i) < 0.0) alpha = std::min(alpha, -tau_ * zl_(i) / dzl(i));
  }
  for (int i : upper_idx_) {
    if (dzu(i) < 0.0) alpha = std::min(alpha, -tau_ * zu_(i) / dzu(i));
  }
  return alpha;
}

void InteriorPoint::barrier_sums(const Vector& z, double& log_sum, double& linear_sum) const {
  log_sum = 0.0;
  linear_sum = 0.0;
  for (int i : lower_idx_) {
    const double s = z(i) - lo_(i);
    log_sum += std::log(s);
    if (!has_hi_[static_cast<std::size_t>(i)]) linear_sum += s;
  }
  for (int i : upper_idx_) {
    const double s = hi_(i) - z(i);
    log_sum += std::log(s);
    if (!has_lo_[static_cast<std::size_t>(i)]) linear_sum += s;
  }
}

double InteriorPoint::barrier(double scaled_objective, double log_sum, double linear_sum) const {
  return scaled_objective - mu_ * log_sum + kKappaD * mu_ * linear_sum;
}

// z + alpha dz, with the multipliers following (the equality ones with the primal step size), then
// Ipopt's safeguard that keeps every z_i s_i within a factor kappa_sigma of mu.
void InteriorPoint::accept_trial(double alpha_primal, double alpha_dual) {
  std::swap(z_, z_trial_);  // the trial point is always the last one evaluated
  log_sum_ = log_sum_trial_;
  linear_sum_ = linear_sum_trial_;
  lam_ += alpha_primal * lam_plus_;
  zl_ += alpha_dual * dzl_;
  zu_ += alpha_dual * dzu_;
  for (int i : lower_idx_) {
    const double s = z_(i) - lo_(i);
    zl_(i) = std::max(std::min(zl_(i), kKappaSigma * mu_ / s), mu_ / (kKappaSigma * s));
  }
  for (int i : upper_idx_) {
    const double s = hi_(i) - z_(i);
    zu_(i) = std::max(std::min(zu_(i), kKappaSigma * mu_ / s), mu_ / (kKappaSigma * s));
  }
}

void InteriorPoint::finish(PrimalDual& point, double& objective) {
  point.z = z_;
  point.z_lower = zl_ / sf_;
  point.z_upper = zu_ / sf_;
  point.lambda = lam_ / sf_;
  objective = obj_ / sf_;
  RiccatiSolveStats& s = *stats_;
  s.iterations = iter_;
  s.objective_scaling = sf_;
  s.final_mu = mu_;
  s.kkt_error = err_.nlp_error();
  s.dual_infeasibility = err_.dual / sf_;
  s.primal_infeasibility = err_.primal;
  s.complementarity = err_.compl_zero / sf_;
}

}  // namespace tcbench::detail
