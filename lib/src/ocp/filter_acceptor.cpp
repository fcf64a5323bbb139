#include "ocp/filter_acceptor.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace tcbench::detail {
namespace {

// Ipopt's defaults (theta_max_fact, theta_min_fact, gamma_theta, gamma_phi, delta, s_theta, s_phi, eta_phi,
// alpha_min_frac, obj_max_inc, max_filter_resets, filter_reset_trigger).
constexpr double kThetaMaxFactor = 1e4;
constexpr double kThetaMinFactor = 1e-4;
constexpr double kGammaTheta = 1e-5;
constexpr double kGammaPhi = 1e-8;
constexpr double kDelta = 1.0;
constexpr double kSTheta = 1.1;
constexpr double kSPhi = 2.3;
constexpr double kEtaPhi = 1e-8;
constexpr double kAlphaMinFrac = 0.05;
constexpr double kObjMaxInc = 5.0;
constexpr int kMaxFilterResets = 5;
constexpr int kFilterResetTrigger = 5;
constexpr double kEps = std::numeric_limits<double>::epsilon();

// lhs <= rhs up to rounding relative to `base` (Ipopt's Compare_le).
bool compare_le(double lhs, double rhs, double base) { return lhs - rhs <= 10.0 * kEps * std::abs(base); }

}  // namespace

void FilterAcceptor::reserve(int capacity) { entries_.reserve(static_cast<std::size_t>(capacity)); }

void FilterAcceptor::start_solve() {
  theta_max_ = -1.0;
  theta_min_ = -1.0;
  filter_resets_ = 0;
  reset();
}

void FilterAcceptor::reset() {
  entries_.clear();
  last_rejection_due_to_filter_ = false;
  successive_filter_rejections_ = 0;
}

void FilterAcceptor::begin(double theta, double phi, double grad_phi_dot_d) {
  ref_theta_ = theta;
  ref_phi_ = phi;
  ref_gtd_ = grad_phi_dot_d;
  // At a feasible point a slightly positive directional derivative is rounding; treat it as descent.
  if (ref_theta_ == 0.0 && ref_gtd_ > 0.0 && ref_gtd_ < 100.0 * kEps) ref_gtd_ = -kEps;
  if (theta_max_ < 0.0) theta_max_ = kThetaMaxFactor * std::max(1.0, theta);
  if (theta_min_ < 0.0) theta_min_ = kThetaMinFactor * std::max(1.0, theta);
}

double FilterAcceptor::alpha_min() const {
  double alpha = kGammaTheta;
  if (ref_gtd_ < 0.0) {
    alpha = std::min(kGammaTheta, kGammaPhi * ref_theta_ / -ref_gtd_);
    if (ref_theta_ <= theta_min_) {
      alpha = std::min(alpha, kDelta * std::pow(ref_theta_, kSTheta) / std::pow(-ref_gtd_, kSPhi));
    }
  }
  return kAlphaMinFrac * alpha;
}

bool FilterAcceptor::is_f_type(double alpha_test) const {
  return ref_gtd_ < 0.0 && alpha_test * std::pow(-ref_gtd_, kSPhi) > kDelta * std::pow(ref_theta_, kSTheta);
}

bool FilterAcceptor::armijo_holds(double phi, double alpha_test) const {
  return compare_le(phi - ref_phi_, kEtaPhi * alpha_test * ref_gtd_, ref_phi_);
}

bool FilterAcceptor::acceptable_to_current(double theta, double phi, bool from_restoration) const {
  // Reject a barrier objective that explodes (Ipopt's obj_max_inc, in orders of magnitude).
  if (!from_restoration && phi > ref_phi_) {
    const double base = std::abs(ref_phi_) > 10.0 ? std::log10(std::abs(ref_phi_)) : 1.0;
    if (std::log10(phi - ref_phi_) > kObjMaxInc + base) return false;
  }
  return compare_le(theta, (1.0 - kGammaTheta) * ref_theta_, ref_theta_) ||
         compare_le(phi - ref_phi_, -kGammaPhi * ref_theta_, ref_phi_);
}

bool FilterAcceptor::acceptable_to_filter(double theta, double phi) const {
  return std::all_of(entries_.begin(), entries_.end(),
                     [&](const auto& e) { return theta <= e.first || phi <= e.second; });
}

bool FilterAcceptor::acceptable(double theta, double phi, double alpha_test) {
  if (theta_max_ > 0.0 && theta > theta_max_) return false;
  const bool accept = (alpha_test > 0.0 && is_f_type(alpha_test) && ref_theta_ <= theta_min_)
                          ? armijo_holds(phi, alpha_test)
                          : acceptable_to_current(theta, phi, false);
  if (!accept) {
    last_rejection_due_to_filter_ = false;
    return false;
  }
  if (!acceptable_to_filter(theta, phi)) {
    last_rejection_due_to_filter_ = true;
    return false;
  }
  // Ipopt's filter reset heuristic: a filter that keeps blocking otherwise acceptable steps is dropped.
  if (filter_resets_ < kMaxFilterResets) {
    if (last_rejection_due_to_filter_) {
      if (++successive_filter_rejections_ >= kFilterResetTrigger) {
        ++filter_resets_;
        reset();
      }
    } else {
      successive_filter_rejections_ = 0;
    }
  }
  last_rejection_due_to_filter_ = false;
  return true;
}

bool FilterAcceptor::acceptable_after_restoration(double theta, double phi) const {
  return acceptable_to_filter(theta, phi) && acceptable_to_current(theta, phi, true);
}

void FilterAcceptor::update_after_accept(double phi, double alpha_test) {
  if (!is_f_type(alpha_test) || !armijo_holds(phi, alpha_test)) augment();
}

void FilterAcceptor::augment() {
  const double theta = (1.0 - kGammaTheta) * ref_theta_;
  const double phi = ref_phi_ - kGammaPhi * ref_theta_;
  // Entries the new one dominates are redundant.
  std::erase_if(entries_, [&](const auto& e) { return theta <= e.first && phi <= e.second; });
  // Never grow beyond the reserved room (no allocation): the oldest entry goes first.
  if (entries_.size() == entries_.capacity() && !entries_.empty()) entries_.erase(entries_.begin());
  entries_.emplace_back(theta, phi);
}

}  // namespace tcbench::detail
