#pragma once
// Private: Ipopt's primal-dual interior-point algorithm (Wächter & Biegler 2006) for
//
//   min f(z)  s.t.  g(z) = 0,  lower <= z <= upper   (infinite bounds allowed),
//
// on an OcpStructure, which evaluates f, g and their derivatives and solves the condensed Newton systems.
// What it implements, with Ipopt's default constants:
//   - gradient-based objective scaling s_f at the starting point, bounds relaxed by the caller;
//   - starting point pushed into the interior (bound_push/bound_frac), cold bound multipliers 1 and
//     least-squares equality multipliers, warm multipliers pushed to >= mult_bound_push;
//   - monotone barrier update mu <- max(tol/11, min(0.2 mu, mu^1.5)) while the barrier error <= 10 mu;
//   - Newton step on the barrier subproblem with the bound multipliers eliminated (Sigma = Z/S), inertia
//     correction by delta_w (first 1e-4, then x8 / x100, shrinking x1/3 between iterations);
//   - fraction to the boundary tau = max(0.99, 1 - mu), separate primal and bound-dual step sizes, the
//     equality multipliers moving with the primal step size, kappa_sigma safeguard of the bound multipliers;
//   - filter line search (filter_acceptor.hpp) with second-order corrections, tiny-step detection,
//     Ipopt's soft restoration phase and then its restoration phase (a second InteriorPoint on the
//     restoration problem of restoration_structure.hpp) as fallbacks; a restoration that converges to an
//     infeasible point ends the solve with kInfeasible;
//   - termination on the scaled NLP error (s_d, s_c) <= tol together with Ipopt's absolute tests on the
//     unscaled problem, 15 consecutive acceptable iterations, max_iter, max_cpu_time, diverging iterates.
// All workspace is sized by resize(); solve() allocates nothing.

#include <memory>
#include <vector>

#include "ocp/filter_acceptor.hpp"
#include "ocp/ocp_structure.hpp"
#include "ocp/restoration_structure.hpp"
#include "tcbench/ocp/ocp_solver.hpp"
#include "tcbench/ocp/riccati_solver.hpp"

namespace tcbench::detail {

/// Asked at every iterate after the first step whether the solve should stop there (with kUserStop):
/// how the restoration phase hands its iterates to the regular phase.
class IterateMonitor {
 public:
  virtual ~IterateMonitor() = default;
  [[nodiscard]] virtual bool stop(const Vector& z) = 0;
};

struct InteriorPointSettings {
  double tol = 1e-8;
  double acceptable_tol = 1e-6;
  int max_iter = 3000;
  double max_cpu_time = 1e6;
  double mu_init = 0.1;
  double bound_push = 1e-2;       ///< relative push of the primal start away from the bounds
  double bound_frac = 1e-2;       ///< at most this fraction of the bound interval
  double mult_bound_push = 1e-6;  ///< warm start: bound multipliers at least this
  int max_soc = 4;
  double scaling_max_gradient = 100.0;
  double cpu_start = 0.0;                ///< thread CPU time at which max_cpu_time started to run
  bool restoration = true;               ///< the restoration phase may be run (not within itself)
  bool given_bound_multipliers = false;  ///< cold start keeping the start's bound multipliers
  IterateMonitor* monitor = nullptr;
};

/// Errors of an iterate, in the scaled problem unless named otherwise.
struct KktErrors {
  double dual = 0.0;        ///< ||grad L||_inf
  double primal = 0.0;      ///< ||g||_inf
  double theta = 0.0;       ///< ||g||_1, the filter's constraint violation
  double compl_mu = 0.0;    ///< max |s z - mu|
  double compl_zero = 0.0;  ///< max |s z|
  double s_d = 1.0;
  double s_c = 1.0;
  [[nodiscard]] double nlp_error() const;
  [[nodiscard]] double barrier_error() const;
};

/// Ipopt's soft restoration phase: entered when the line search fails, left once a step is acceptable to
/// the filter, after kMaxSoftRestoIters steps, or with a new barrier problem.
struct SoftRestoration {
  bool active = false;
  int steps = 0;

  void leave() {
    active = false;
    steps = 0;
  }
};

class InteriorPoint {
 public:
  InteriorPoint();
  ~InteriorPoint();
  InteriorPoint(const InteriorPoint&) = delete;
  InteriorPoint& operator=(const InteriorPoint&) = delete;

  /// Workspace for n variables and m constraints (and, with_restoration, for the restoration phase).
  void resize(int n, int m, int max_iter, bool with_restoration);

  /// Solves from `point` (with warm_start: its multipliers too, unscaled, Ipopt's signs) and leaves the
  /// final iterate there, unscaled. `objective` is the unscaled objective at it. Never throws.
  SolveStatus solve(OcpStructure& nlp, const Vector& lower, const Vector& upper, bool warm_start,
                    const InteriorPointSettings& settings, PrimalDual& point, double& objective,
                    RiccatiSolveStats& stats);

 private:
  enum class StepOutcome { kAccepted, kFailed };

  SolveStatus run();
  [[nodiscard]] bool set_bounds(const Vector& lower, const Vector& upper);
  [[nodiscard]] bool initialize(const PrimalDual& start, bool warm_start);
  void push_into_bounds(double push, double frac);
  void initial_multipliers(const PrimalDual& start, bool warm_start);
  [[nodiscard]] KktErrors errors(double mu);
  [[nodiscard]] bool current_is_acceptable(const KktErrors& e) const;
  [[nodiscard]] bool check_convergence(SolveStatus& status);
  [[nodiscard]] bool update_barrier();
  [[nodiscard]] bool compute_direction();
  void solve_kkt(const Vector& gradient, const Vector& g, Vector& dz, Vector& lambda_plus);
  void bound_multiplier_steps(const Vector& dz, Vector& dzl, Vector& dzu) const;
  [[nodiscard]] double primal_fraction_to_boundary(const Vector& dz) const;
  [[nodiscard]] double dual_fraction_to_boundary(const Vector& dzl, const Vector& dzu) const;
  // The barrier function phi = f - mu sum log(s) + kappa_d mu sum s_one_sided, kept as its two sums.
  void barrier_sums(const Vector& z, double& log_sum, double& linear_sum) const;
  [[nodiscard]] double barrier(double scaled_objective, double log_sum, double linear_sum) const;
  [[nodiscard]] bool evaluate_trial(double alpha, const Vector& dz);
  [[nodiscard]] StepOutcome line_search(SolveStatus& failure);
  [[nodiscard]] bool backtrack(double& alpha_primal, double& alpha_test);
  [[nodiscard]] bool second_order_correction(double alpha_max, double& alpha_soc);
  [[nodiscard]] bool soft_restoration_step(bool& satisfies_filter);
  [[nodiscard]] bool tiny_step() const;
  void accept_trial(double alpha_primal, double alpha_dual);
  [[nodiscard]] SolveStatus restore();
  void start_restoration_point(double mu, double rho);
  void leave_restoration(const Vector& w);
  void finish(PrimalDual& point, double& objective);

  // The restoration phase's test for handing its iterate back (Ipopt's RestoFilterConvergenceCheck).
  struct ReturnTest final : IterateMonitor {
    InteriorPoint* outer = nullptr;
    double start_infeasibility = 0.0;
    [[nodiscard]] bool stop(const Vector& w) override;
  };

  OcpStructure* nlp_ = nullptr;
  const InteriorPointSettings* set_ = nullptr;
  RiccatiSolveStats* stats_ = nullptr;
  FilterAcceptor filter_;
  int n_ = 0, m_ = 0;

  // Bounds (relaxed by the caller) and the indices that have them.
  Vector lo_, hi_;
  std::vector<int> lower_idx_, upper_idx_;
  std::vector<char> has_lo_, has_hi_;

  // Current iterate (multipliers of the scaled problem) and its function values.
  Vector z_, zl_, zu_, lam_;
  Vector g_, grad_, jtl_, grad_lag_;
  double obj_ = 0.0;                         // scaled
  double log_sum_ = 0.0, linear_sum_ = 0.0;  // barrier sums of the current iterate
  double sf_ = 1.0;                          // objective scaling

  // Newton direction (and a second-order correction, swapped in when it is taken).
  Vector sigma_, bgrad_, dz_, dzl_, dzu_, lam_plus_;
  Vector dz_soc_, dzl_soc_, dzu_soc_, lam_soc_, g_soc_;
  Vector res_z_, res_g_, corr_z_, corr_g_;  // iterative refinement

  // Trial point.
  Vector z_trial_, g_trial_, grad_trial_;
  double obj_trial_ = 0.0, theta_trial_ = 0.0, phi_trial_ = 0.0;
  double log_sum_trial_ = 0.0, linear_sum_trial_ = 0.0;

  double mu_ = 0.1, tau_ = 0.99;
  double delta_w_last_ = 0.0;
  double cpu_start_ = 0.0;
  int iter_ = 0;
  int acceptable_counter_ = 0;
  bool tiny_step_flag_ = false;
  bool tiny_step_last_ = false;
  SoftRestoration soft_restoration_;
  KktErrors err_;

  // The restoration phase: its problem, its own interior-point method, point and bounds.
  std::unique_ptr<RestorationStructure> resto_nlp_;
  std::unique_ptr<InteriorPoint> resto_ip_;
  PrimalDual resto_point_;
  Vector resto_lo_, resto_hi_;
  ReturnTest return_test_;
};

}  // namespace tcbench::detail
