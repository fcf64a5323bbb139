#pragma once
// Private: the filter acceptance test of Ipopt's line search (Wächter & Biegler 2006, Sec. 2.3-2.4) on
// the pair (theta = ||g||_1, phi = barrier objective), with Ipopt's constants. A trial point is accepted
// when theta does not exceed theta_max, it is not dominated by the filter, and
//   - if the switching condition alpha (-grad phi'd)^s_phi > delta theta^s_theta holds and theta <=
//   theta_min:
//     the Armijo condition phi(trial) <= phi + eta_phi alpha grad phi'd   (an "f-type" step), or else
//   - sufficient decrease: theta(trial) <= (1 - gamma_theta) theta  or  phi(trial) <= phi - gamma_phi theta.
// Steps that are not f-type with Armijo put the current point (with margins) into the filter.
// No allocation after reserve().

#include <utility>
#include <vector>

namespace tcbench::detail {

class FilterAcceptor {
 public:
  /// Room for `capacity` entries (at most one per iteration is added).
  void reserve(int capacity);
  /// Empties the filter; theta_max and theta_min are set again from the next reference point. Per solve.
  void start_solve();
  /// Empties the filter (after a change of the barrier parameter, as Ipopt does).
  void reset();

  /// The current iterate, reference of this line search.
  void begin(double theta, double phi, double grad_phi_dot_d);
  /// Smallest step size worth trying before the line search gives up (Ipopt's alpha_min).
  [[nodiscard]] double alpha_min() const;
  /// Whether a trial point with (theta, phi), reached with step size alpha_test, is acceptable.
  [[nodiscard]] bool acceptable(double theta, double phi, double alpha_test);
  /// Whether a point found by the restoration phase may be returned to: acceptable to the filter and a
  /// sufficient decrease of theta or phi with respect to the reference point.
  [[nodiscard]] bool acceptable_after_restoration(double theta, double phi) const;
  /// After acceptance: augments the filter unless the step was f-type with Armijo.
  void update_after_accept(double phi, double alpha_test);
  /// Adds the reference point (with margins), as before a restoration.
  void augment();

  [[nodiscard]] double reference_theta() const { return ref_theta_; }

 private:
  [[nodiscard]] bool is_f_type(double alpha_test) const;
  [[nodiscard]] bool armijo_holds(double phi, double alpha_test) const;
  [[nodiscard]] bool acceptable_to_current(double theta, double phi, bool from_restoration) const;
  [[nodiscard]] bool acceptable_to_filter(double theta, double phi) const;

  std::vector<std::pair<double, double>> entries_;  // (theta, phi) corners, margins included
  double theta_max_ = -1.0;
  double theta_min_ = -1.0;
  double ref_theta_ = 0.0;
  double ref_phi_ = 0.0;
  double ref_gtd_ = 0.0;
  bool last_rejection_due_to_filter_ = false;
  int successive_filter_rejections_ = 0;
  int filter_resets_ = 0;
};

}  // namespace tcbench::detail
