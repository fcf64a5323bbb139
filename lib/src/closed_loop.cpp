#include "tcbench/closed_loop.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>

#include "plural.hpp"
#include "tcbench/enum_names.hpp"
#include "tcbench/error.hpp"
#include "tcbench/stopwatch.hpp"

namespace tcbench {

std::optional<std::string> ClosedLoopSettings::validate() const {
  if (steps < 1) return fmt::format("steps must be >= 1, got {}", steps);
  if (!(convergence_tol > 0.0) || !std::isfinite(convergence_tol)) {
    return fmt::format("convergence tolerance must be positive and finite, got {}", convergence_tol);
  }
  if (!(time_limit_s > 0.0)) return fmt::format("time limit must be positive, got {}", time_limit_s);
  return std::nullopt;
}

std::string_view to_string(ClosedLoopStatus status) {
  // In the order of ClosedLoopStatus.
  static constexpr EnumNames<ClosedLoopStatus, 7> kNames{{"converged", "not_converged", "constraint_violated",
                                                          "solver_failed", "stopped", "diverged",
                                                          "time_limit"}};
  static_assert(kNames.names.size() == static_cast<std::size_t>(ClosedLoopStatus::kTimeLimit) + 1);
  return kNames(status);
}

bool is_slow(const TailDecay& tail, int steps) {
  // Within as many steps again: the minimal horizon a search finds would not change if the suite's
  // steps were doubled (docs/metrics.md, "Slow loops").
  return tail.decreasing && tail.more_steps <= steps;
}

namespace {

// One receding-horizon loop in its steps: check the state, solve, pick the input (the plan's or the
// fallback), apply it; then trim and classify.
class LoopRun {
 public:
  LoopRun(const Problem& problem, const TerminalCost& terminal, OcpSolver& solver, int horizon,
          const ClosedLoopSettings& settings)
      : problem_(problem),
        sys_(*problem.system),
        terminal_(terminal),
        solver_(solver),
        horizon_(horizon),
        settings_(settings) {}

  ClosedLoopResult run(const VectorView& x0) {
    const int K = settings_.steps;
    r_.x = Matrix::Zero(sys_.nx(), K + 1);
    r_.u = Matrix::Zero(sys_.nu(), K);
    r_.stage_costs = Vector::Zero(K);
    r_.steps.reserve(static_cast<std::size_t>(K));
    r_.x.col(0) = x0;
    int k = 0;
    for (; k < K; ++k) {
      if (!state_ok(k)) break;
      Vector uk(sys_.nu());
      if (!choose_input(k, uk)) break;
      apply(k, uk);
    }
    finish(k);
    return std::move(r_);
  }

 private:
  // Records the state's checks; false when the loop must stop before solving at k.
  bool state_ok(int k) {
    const Vector xk = r_.x.col(k);
    if (!xk.allFinite()) {
      diverged_ = true;
      note_non_finite_step(k - 1);
      return false;
    }
    // Checked from the second step on, so that a loop always has its first solve on record.
    if (k > 0 && watch_.wall_s() > settings_.time_limit_s) {
      out_of_time_ = true;
      return false;
    }
    note_violation(k, false, sys_.state_box(), xk);
    if (r_.first_converged_step < 0 && xk.norm() < settings_.convergence_tol) r_.first_converged_step = k;
    return true;
  }

  // Solves at x(k) and sets u(k): the plan's first input, else the fallback; false when the loop stops.
  bool choose_input(int k, Vector& uk) {
    const Vector xk = r_.x.col(k);
    OcpSolution sol = solver_.solve(problem_, terminal_, xk, horizon_, have_warm_ ? &warm_ : nullptr);
    StepRecord rec{sol.status,     is_usable(sol.status) ? sol.objective : 0.0,
                   sol.iterations, sol.wall_time_s,
                   sol.cpu_time_s, sol.mumps_wait_s,
                   false};
    if (is_usable(sol.status)) {
      uk = sol.u.col(0);
      if (settings_.warm_start) {
        warm_ = shift_warm_start(sol, sys_);
        have_warm_ = true;
      }
      plan_ = std::move(sol);
      plan_age_ = 0;
      r_.steps.push_back(rec);
      return true;
    }
    ++r_.solver_failures;
    ++plan_age_;
    if (!r_.first_failed_solve) {
      r_.first_failed_solve = FailedSolve{k, sol.status};
      if (sol.non_finite) r_.non_finite = NonFiniteStep{k, true, *sol.non_finite};
    }
    const bool fallback =
        settings_.on_failure == FailurePolicy::kShiftedPlan && plan_ && plan_age_ < plan_->horizon;
    rec.used_fallback = fallback;
    r_.steps.push_back(rec);
    if (!fallback) {
      stopped_ = true;
      return false;
    }
    // The next input of the last usable plan; keep warm-starting from it (shifted again) rather than
    // from a failed iterate.
    uk = plan_->u.col(plan_age_);
    if (settings_.warm_start && have_warm_) {
      OcpSolution shifted = *plan_;
      for (int s = 0; s <= plan_age_; ++s) shifted.iterate = shift_warm_start(shifted, sys_);
      warm_ = shifted.iterate;
    }
    return true;
  }

  void apply(int k, const Vector& uk) {
    r_.u.col(k) = uk;
    note_violation(k, true, sys_.input_box(), uk);
    r_.stage_costs(k) = problem_.cost.value(r_.x.col(k), uk);
    sys_.step(r_.x.col(k), uk, r_.x.col(k + 1));
  }

  // x(k + 1) = f(x(k), u(k)) is not finite: names its component, unless a failed solve named one.
  void note_non_finite_step(int k) {
    if (r_.non_finite || k < 0) return;
    const Vector next = r_.x.col(k + 1);
    int i = 0;
    while (i + 1 < next.size() && std::isfinite(next(i))) ++i;
    NonFiniteValue v;
    v.x = r_.x.col(k);
    v.u = r_.u.col(k);
    v.component = fmt::format("x{}", i + 1);
    v.value = next(i);
    r_.non_finite = NonFiniteStep{k, false, std::move(v)};
  }

  void note_violation(int k, bool input, const Box& box, const Vector& z) {
    const double v = box.violation(z);
    r_.max_constraint_violation = std::max(r_.max_constraint_violation, v);
    if (r_.first_violation || !(v > kConstraintTolerance)) return;
    int worst = 0;
    double amount = 0.0;
    for (int i = 0; i < z.size(); ++i) {
      const double out = std::max({box.lower(i) - z(i), z(i) - box.upper(i), 0.0});
      if (out > amount) {
        amount = out;
        worst = i;
      }
    }
    r_.first_violation = BoxViolation{k, input, worst, amount};
  }

  // Trims to the steps actually taken and classifies the loop.
  void finish(int taken) {
    const int nx = sys_.nx(), nu = sys_.nu();
    r_.steps_run = taken;
    r_.x.conservativeResize(nx, taken + 1);
    r_.u.conservativeResize(nu, taken);
    r_.stage_costs.conservativeResize(taken);
    r_.closed_loop_cost = r_.stage_costs.sum();
    const Vector x_last = r_.x.col(taken);
    if (!x_last.allFinite()) {
      diverged_ = true;
      note_non_finite_step(taken - 1);
    }
    if (!diverged_) {
      note_violation(taken, false, sys_.state_box(), x_last);
      if (r_.first_converged_step < 0 && x_last.norm() < settings_.convergence_tol)
        r_.first_converged_step = taken;
    }
    r_.final_state_norm = diverged_ ? std::numeric_limits<double>::infinity() : x_last.norm();
    const bool constraints_held = r_.max_constraint_violation <= kConstraintTolerance;
    const bool clean =
        !diverged_ && !stopped_ && !out_of_time_ && constraints_held && r_.solver_failures == 0;
    r_.converged = clean && r_.first_converged_step >= 0;
    if (clean && r_.first_converged_step < 0) {
      r_.tail = tail_decay(r_.x, settings_.convergence_tol);
      r_.slow = r_.tail && is_slow(*r_.tail, settings_.steps);
    }
    r_.status = classify(constraints_held);
  }

  [[nodiscard]] ClosedLoopStatus classify(bool constraints_held) const {
    if (diverged_) return ClosedLoopStatus::kDiverged;
    if (stopped_) return ClosedLoopStatus::kStopped;
    if (out_of_time_) return ClosedLoopStatus::kTimeLimit;
    if (!constraints_held) return ClosedLoopStatus::kConstraintViolated;
    if (r_.solver_failures > 0) return ClosedLoopStatus::kSolverFailed;
    return r_.first_converged_step >= 0 ? ClosedLoopStatus::kConverged : ClosedLoopStatus::kNotConverged;
  }

  const Problem& problem_;
  const System& sys_;
  const TerminalCost& terminal_;
  OcpSolver& solver_;
  int horizon_;
  const ClosedLoopSettings& settings_;
  ClosedLoopResult r_;
  std::optional<OcpSolution> plan_;  // last usable solution
  int plan_age_ = 0;                 // steps since `plan_` was computed
  PrimalDual warm_;
  bool have_warm_ = false;
  bool stopped_ = false, diverged_ = false, out_of_time_ = false;
  const Stopwatch watch_;
};

}  // namespace

ClosedLoopResult simulate_closed_loop(const Problem& problem, const TerminalCost& terminal, OcpSolver& solver,
                                      const VectorView& x0, int horizon, const ClosedLoopSettings& settings) {
  if (auto msg = settings.validate()) throw Error("closed loop: " + *msg);
  const System& sys = *problem.system;
  if (x0.size() != sys.nx())
    throw Error(fmt::format("closed loop: x0 has {}, system '{}' has {}",
                            counted(x0.size(), "entry", "entries"), sys.name(),
                            counted(sys.nx(), "state", "states")));
  return LoopRun(problem, terminal, solver, horizon, settings).run(x0);
}

std::string describe_outcome(const ClosedLoopResult& r, const ClosedLoopSettings& settings) {
  if (r.converged) return {};
  std::vector<std::string> parts;
  const bool early = r.steps_run < settings.steps;
  parts.push_back(
      early ? fmt::format("{} after {} of {} steps", to_string(r.status), r.steps_run, settings.steps)
            : fmt::format("{} after {} steps", to_string(r.status), r.steps_run));
  if (const auto& f = r.first_failed_solve) {
    parts.push_back(fmt::format("first failed solve at step {} ({}), {} failed in all", f->step,
                                to_string(f->status), r.solver_failures));
  }
  if (const auto& n = r.non_finite) {
    parts.push_back(fmt::format("{}{} ({} at step {})", kNonFiniteModelMarker, describe(n->value),
                                n->in_solve ? "in the solve" : "in the loop's own step", n->step));
  }
  if (const auto& v = r.first_violation) {
    parts.push_back(fmt::format("{}{} left {} at step {} by {:.3g}", v->input ? "u" : "x", v->component + 1,
                                v->input ? "U" : "X", v->step, v->amount));
  }
  parts.push_back(
      std::isfinite(r.final_state_norm)
          ? fmt::format("final ||x|| = {:.3g} (tolerance {:g})", r.final_state_norm, settings.convergence_tol)
          : std::string("final state not finite"));
  return fmt::format("{}", fmt::join(parts, "; "));
}

double quantile(std::vector<double> values, double q) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const double pos = q * static_cast<double>(values.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  const auto hi = std::min(lo + 1, values.size() - 1);
  const double frac = pos - static_cast<double>(lo);
  return values[lo] + frac * (values[hi] - values[lo]);
}

SolveTimeSummary summarize_solves(const std::vector<StepRecord>& steps) {
  std::vector<double> wall, cpu, iters;
  for (const auto& s : steps) {
    wall.push_back(s.wall_time_s);
    cpu.push_back(s.cpu_time_s);
    iters.push_back(s.iterations);
  }
  return {quantile(wall, 0.5), quantile(wall, 0.95), quantile(cpu, 0.5), quantile(iters, 0.5)};
}

}  // namespace tcbench
