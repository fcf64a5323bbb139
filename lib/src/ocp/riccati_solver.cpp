// RiccatiOcpSolver (tcbench/ocp/riccati_solver.hpp): problem (7) in the layout of ocp/ocp_layout.hpp, bounds
// relaxed as Ipopt relaxes them, the layout's cold start (the Ipopt back end's), and the interior-point
// method of ocp/interior_point.hpp on the stage structure of ocp/ocp_structure.hpp.
#include "tcbench/ocp/riccati_solver.hpp"

#include <fmt/format.h>

#include <cmath>

#include "ocp/interior_point.hpp"
#include "ocp/ocp_layout.hpp"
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

bool usable_warm_start(const PrimalDual* w, const detail::OcpLayout& layout) {
  return w != nullptr && detail::has_layout_shape(layout, *w) && w->z.allFinite() && w->z_lower.allFinite() &&
         w->z_upper.allFinite() && w->lambda.allFinite();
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
  detail::OcpLayout layout;
  Vector lower, upper;
  RiccatiSolveStats stats;

  // Workspace is per shape: a new (nx, nu, N) allocates once, the same shape again does not.
  void ensure_shape(const detail::OcpLayout& wanted) {
    if (nlp && layout == wanted) return;
    nlp = detail::make_ocp_structure(wanted.nx, wanted.nu, wanted.horizon);
    layout = wanted;
    const int n = layout.num_variables(), m = layout.num_constraints();
    ip.resize(n, m, settings.max_iter, /*with_restoration=*/true);
    lower.resize(n);
    upper.resize(n);
  }

  // The boxes of ocp/ocp_layout.hpp, relaxed as Ipopt relaxes them (x_N stays free).
  void set_bounds(const System& sys) {
    detail::box_bounds(layout, sys, lower, upper);
    const double f = riccati.bound_relax_factor;
    lower = lower.unaryExpr([f](double b) { return relaxed(b, f, -1.0); });
    upper = upper.unaryExpr([f](double b) { return relaxed(b, f, 1.0); });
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
    for (int k = 0; k < layout.horizon; ++k) {
      auto u = z.segment(layout.u_index(k), layout.nu);
      u = u.cwiseMax(U.lower).cwiseMin(U.upper);
      if (k + 1 == layout.horizon) break;  // x_N is free
      auto x = z.segment(layout.x_index(k + 1), layout.nx);
      x = x.cwiseMax(X.lower).cwiseMin(X.upper);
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
  s.ensure_shape(detail::OcpLayout{nx, nu, horizon});
  // A warm start of another shape (or with non-finite entries) is useless, not an error.
  const bool warm = usable_warm_start(warm_start, s.layout);
  if (warm && warm_start != &out.iterate) {
    out.iterate.z = warm_start->z;
    out.iterate.z_lower = warm_start->z_lower;
    out.iterate.z_upper = warm_start->z_upper;
    out.iterate.lambda = warm_start->lambda;
  } else if (!warm) {
    detail::cold_start(s.layout, x0, out.iterate);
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
  detail::unpack_trajectories(s.layout, x0, out);
  out.wall_time_s = watch.wall_s();
  out.cpu_time_s = watch.cpu_s();
}

}  // namespace tcbench
