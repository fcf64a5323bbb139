// RiccatiOcpSolver (tcbench/ocp/riccati_solver.hpp): problem (7) in the Ipopt back end's layout, bounds
// relaxed as Ipopt relaxes them, starting points as the Ipopt back end makes them, and the interior-point
// method of ocp/interior_point.hpp on the stage structure of ocp/ocp_structure.hpp.
#include "tcbench/ocp/riccati_solver.hpp"

#include <fmt/format.h>

#include <cmath>

#include "ocp/interior_point.hpp"
#include "ocp/ocp_structure.hpp"
#include "tcbench/error.hpp"
#include "tcbench/stopwatch.hpp"

namespace tcbench {
namespace {

constexpr double kInfiniteBound = 1e19;       // Ipopt's nlp_lower/upper_bound_inf: larger means no bound
constexpr double kWarmStartBoundFrac = 1e-3;  // Ipopt's warm_start_bound_frac
constexpr double kColdMuInit = 0.1;           // Ipopt's mu_init
constexpr double kColdBoundPush = 1e-2;       // Ipopt's bound_push and bound_frac

// A bound relaxed by Ipopt's bound_relax_factor; beyond +-1e19 none (infinity).
double relaxed(double bound, double factor, double sign) {
  if (!(std::abs(bound) < kInfiniteBound)) return sign * INFINITY;
  return bound + sign * factor * std::max(1.0, std::abs(bound));
}

bool usable_warm_start(const PrimalDual* w, Eigen::Index n, Eigen::Index m) {
  return w != nullptr && w->z.size() == n && w->z_lower.size() == n && w->z_upper.size() == n &&
         w->lambda.size() == m && w->z.allFinite() && w->z_lower.allFinite() && w->z_upper.allFinite() &&
         w->lambda.allFinite();
}

}  // namespace

std::optional<std::string> RiccatiSettings::validate() const {
  if (!(bound_relax_factor >= 0.0) || !std::isfinite(bound_relax_factor)) {
    return fmt::format("bound_relax_factor must be >= 0 and finite, got {}", bound_relax_factor);
  }
  if (max_second_order_corrections < 0) {
    return fmt::format("max_second_order_corrections must be >= 0, got {}", max_second_order_corrections);
  }
  if (!(scaling_max_gradient >= 0.0) || !std::isfinite(scaling_max_gradient)) {
    return fmt::format("scaling_max_gradient must be >= 0 and finite, got {}", scaling_max_gradient);
  }
  return std::nullopt;
}

struct RiccatiOcpSolver::Impl {
  SolverSettings settings;
  RiccatiSettings riccati;
  std::unique_ptr<detail::OcpStructure> nlp;
  detail::InteriorPoint ip;
  int nx = 0, nu = 0, horizon = 0;
  Vector lower, upper;
  RiccatiSolveStats stats;

  // Workspace is per shape: a new (nx, nu, N) allocates once, the same shape again does not.
  void ensure_shape(int nx_, int nu_, int horizon_) {
    if (nlp && nx == nx_ && nu == nu_ && horizon == horizon_) return;
    nlp = detail::make_ocp_structure(nx_, nu_, horizon_);
    nx = nx_;
    nu = nu_;
    horizon = horizon_;
    const int n = nlp->num_variables(), m = nlp->num_constraints();
    ip.resize(n, m, settings.max_iter, /*with_restoration=*/true);
    lower.resize(n);
    upper.resize(n);
  }

  // Boxes on every u_k and on x_1..x_{N-1}; x_N is free (no terminal set in any scheme).
  void set_bounds(const System& sys) {
    const Box& X = sys.state_box();
    const Box& U = sys.input_box();
    const double f = riccati.bound_relax_factor;
    const int nb = nx + nu;
    for (int k = 0; k < horizon; ++k) {
      for (int i = 0; i < nu; ++i) {
        lower(k * nb + i) = relaxed(U.lower(i), f, -1.0);
        upper(k * nb + i) = relaxed(U.upper(i), f, 1.0);
      }
      const bool terminal = (k + 1 == horizon);
      for (int i = 0; i < nx; ++i) {
        lower(k * nb + nu + i) = terminal ? -INFINITY : relaxed(X.lower(i), f, -1.0);
        upper(k * nb + nu + i) = terminal ? INFINITY : relaxed(X.upper(i), f, 1.0);
      }
    }
  }

  // The Ipopt back end's cold start: inputs zero, every state equal to x0, multipliers zero.
  void cold_start(const VectorView& x0, PrimalDual& it) const {
    const int n = horizon * (nx + nu), m = horizon * nx;
    it.z.resize(n);
    for (int k = 0; k < horizon; ++k) {
      it.z.segment(k * (nx + nu), nu).setZero();
      it.z.segment(k * (nx + nu) + nu, nx) = x0;
    }
    it.z_lower.setZero(n);
    it.z_upper.setZero(n);
    it.lambda.setZero(m);
  }

  [[nodiscard]] detail::InteriorPointSettings ip_settings(bool warm) const {
    detail::InteriorPointSettings s;
    s.tol = settings.tol;
    s.acceptable_tol = settings.acceptable_tol;
    s.max_iter = settings.max_iter;
    s.max_cpu_time = settings.max_cpu_time;
    s.mu_init = warm ? settings.warm_start_mu_init : kColdMuInit;
    s.bound_push = warm ? settings.warm_start_bound_push : kColdBoundPush;
    s.bound_frac = warm ? kWarmStartBoundFrac : kColdBoundPush;
    s.mult_bound_push = settings.warm_start_bound_push;  // as the Ipopt back end sets it
    s.max_soc = riccati.max_second_order_corrections;
    s.scaling_max_gradient = riccati.scaling_max_gradient;
    return s;
  }

  // Ipopt's honor_original_bounds: the final point is projected into the unrelaxed boxes, so that a
  // solution never violates them by the relaxation (the objective stays that of the unprojected point).
  void honor_original_bounds(const System& sys, Vector& z) const {
    const Box& X = sys.state_box();
    const Box& U = sys.input_box();
    const int nb = nx + nu;
    for (int k = 0; k < horizon; ++k) {
      auto u = z.segment(k * nb, nu);
      u = u.cwiseMax(U.lower).cwiseMin(U.upper);
      if (k + 1 == horizon) break;  // x_N is free
      auto x = z.segment(k * nb + nu, nx);
      x = x.cwiseMax(X.lower).cwiseMin(X.upper);
    }
  }

  void fill_trajectories(const VectorView& x0, OcpSolution& out) const {
    const int nb = nx + nu;
    out.x.resize(nx, horizon + 1);
    out.u.resize(nu, horizon);
    out.x.col(0) = x0;
    for (int k = 0; k < horizon; ++k) {
      out.u.col(k) = out.iterate.z.segment(k * nb, nu);
      out.x.col(k + 1) = out.iterate.z.segment(k * nb + nu, nx);
    }
  }
};

RiccatiOcpSolver::RiccatiOcpSolver(SolverSettings settings, RiccatiSettings riccati)
    : impl_(std::make_unique<Impl>()) {
  if (auto problem = settings.validate()) throw Error("solver settings: " + *problem);
  if (auto problem = riccati.validate()) throw Error("riccati settings: " + *problem);
  impl_->settings = std::move(settings);
  impl_->riccati = riccati;
}

RiccatiOcpSolver::~RiccatiOcpSolver() = default;

const RiccatiSolveStats& RiccatiOcpSolver::last_stats() const { return impl_->stats; }
const SolverSettings& RiccatiOcpSolver::settings() const { return impl_->settings; }

OcpSolution RiccatiOcpSolver::solve(const Problem& problem, const TerminalCost& terminal,
                                    const VectorView& x0, int horizon, const PrimalDual* warm_start) {
  OcpSolution out;
  solve_into(problem, terminal, x0, horizon, warm_start, out);
  return out;
}

void RiccatiOcpSolver::solve_into(const Problem& problem, const TerminalCost& terminal, const VectorView& x0,
                                  int horizon, const PrimalDual* warm_start, OcpSolution& out) {
  if (horizon < 1) throw Error(fmt::format("OCP horizon must be >= 1, got {}", horizon));
  const Stopwatch watch;
  Impl& s = *impl_;
  s.stats = RiccatiSolveStats{};
  out.horizon = horizon;
  out.objective = 0.0;
  out.iterations = 0;
  out.mumps_wait_s = 0.0;
  out.warm_started = false;
  out.non_finite.reset();
  const int nx = problem.nx(), nu = problem.nu();
  if (x0.size() != nx || !x0.allFinite()) {
    out.status = SolveStatus::kInvalidInput;
    out.wall_time_s = watch.wall_s();
    out.cpu_time_s = watch.cpu_s();
    return;
  }
  s.ensure_shape(nx, nu, horizon);
  const int n = s.nlp->num_variables(), m = s.nlp->num_constraints();
  // A warm start of another shape (or with non-finite entries) is useless, not an error.
  const bool warm = usable_warm_start(warm_start, n, m);
  if (warm && warm_start != &out.iterate) {
    out.iterate.z = warm_start->z;
    out.iterate.z_lower = warm_start->z_lower;
    out.iterate.z_upper = warm_start->z_upper;
    out.iterate.lambda = warm_start->lambda;
  } else if (!warm) {
    s.cold_start(x0, out.iterate);
  }
  s.set_bounds(*problem.system);
  s.nlp->bind(problem, terminal, x0);
  detail::InteriorPointSettings ips = s.ip_settings(warm);
  ips.cpu_start = thread_cpu_seconds();  // max_cpu_time counts from here, restoration phases included
  out.status = s.ip.solve(*s.nlp, s.lower, s.upper, warm, ips, out.iterate, out.objective, s.stats);
  out.iterations = s.stats.iterations;
  out.warm_started = warm;
  out.non_finite = s.nlp->non_finite();
  s.honor_original_bounds(*problem.system, out.iterate.z);
  s.fill_trajectories(x0, out);
  out.wall_time_s = watch.wall_s();
  out.cpu_time_s = watch.cpu_s();
}

}  // namespace tcbench
