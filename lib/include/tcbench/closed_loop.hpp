#pragma once
/// \file closed_loop.hpp
/// Receding-horizon simulation on the nominal model: at every step solve the OCP from the current
/// state, apply the first input, shift the solution as the next warm start.

#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "tcbench/ocp/ocp_solver.hpp"
#include "tcbench/tail_decay.hpp"

namespace tcbench {

/// What the loop does when a solve fails (status not usable).
enum class FailurePolicy {
  kShiftedPlan,  ///< apply the next input of the last usable plan (documented fallback); stop if none is left
  kStop,         ///< stop the simulation at the failed step
};

struct ClosedLoopSettings {
  int steps = 150;
  /// Converged once ||x(k)||_2 < convergence_tol.
  double convergence_tol = 1e-3;
  bool warm_start = true;
  FailurePolicy on_failure = FailurePolicy::kShiftedPlan;
  /// Wall-clock budget of the whole loop in seconds: once spent, the loop stops before its next
  /// step with status kTimeLimit (checked from step 1 on: the first step always runs). A resource limit, not
  /// part of the experiment: it does not enter scenario ids. Infinity (the default) means no limit.
  double time_limit_s = std::numeric_limits<double>::infinity();
  // The loop always runs `steps` steps unless it stops on failure, so that closed-loop costs are
  // comparable across strategies and horizons.

  [[nodiscard]] std::optional<std::string> validate() const;
};

enum class ClosedLoopStatus {
  kConverged,           ///< ||x|| < tol reached, constraints held, no solver failure
  kNotConverged,        ///< ran all steps without reaching the tolerance
  kConstraintViolated,  ///< a state or input left its box
  kSolverFailed,        ///< at least one solve failed (the run may still have converged on the fallback)
  kStopped,             ///< stopped early: failure with no plan left, or policy kStop
  kDiverged,            ///< the state became non-finite (left the model's domain)
  kTimeLimit,           ///< stopped early because ClosedLoopSettings::time_limit_s was spent
};
std::string_view to_string(ClosedLoopStatus status);

struct StepRecord {
  SolveStatus status = SolveStatus::kInvalidInput;
  double objective = 0.0;  ///< optimal value V_N(x(k)) of the step's OCP (0 when the solve failed)
  int iterations = 0;
  double wall_time_s = 0.0;
  double cpu_time_s = 0.0;
  double mumps_wait_s = 0.0;
  bool used_fallback = false;
};

/// Where a box was first left by more than the loop's tolerance.
struct BoxViolation {
  int step = -1;        ///< k of x(k) or u(k)
  bool input = false;   ///< u(k) left U (else x(k) left X)
  int component = -1;   ///< 0-based index of the worst component at that step
  double amount = 0.0;  ///< by how much it lay outside
};

/// The first solve that failed (its status was not usable).
struct FailedSolve {
  int step = -1;
  SolveStatus status = SolveStatus::kInvalidInput;
};

/// A non-finite value of the model behind a loop's failure (tcbench/non_finite.hpp): the first one its
/// first failed solve met, or the one its own step x(k + 1) = f(x(k), u(k)) gave.
struct NonFiniteStep {
  int step = -1;
  bool in_solve = true;  ///< met by the OCP solve at `step` (else the loop's step from x(step))
  NonFiniteValue value;
};

struct ClosedLoopResult {
  ClosedLoopStatus status = ClosedLoopStatus::kNotConverged;
  Matrix x;            ///< nx x (K+1), states x(0..K)
  Matrix u;            ///< nu x K, applied inputs
  Vector stage_costs;  ///< l(x(k), u(k)), size K
  std::vector<StepRecord> steps;
  double closed_loop_cost = 0.0;  ///< sum_{k<K} l(x(k), u(k))
  int first_converged_step = -1;  ///< first k with ||x(k)|| < tol, -1 if none
  double final_state_norm = 0.0;
  double max_constraint_violation = 0.0;
  int solver_failures = 0;
  /// true when ||x|| < tol was reached, every constraint held and no solve failed.
  bool converged = false;
  /// Steps actually taken (u.cols()): fewer than the settings' steps when the loop stopped early.
  int steps_run = 0;
  std::optional<FailedSolve> first_failed_solve;
  std::optional<BoxViolation> first_violation;
  /// How ||x|| fell at the end of a loop that ran all its steps cleanly without reaching the
  /// tolerance (kNotConverged); empty otherwise.
  std::optional<TailDecay> tail;
  /// Slow rather than not converging (is_slow(*tail, steps)): still falling geometrically at the end,
  /// fast enough to reach the tolerance within as many steps again. A verdict beside the status, which
  /// stays kNotConverged: within its steps the loop did not converge.
  bool slow = false;
  std::optional<NonFiniteStep> non_finite;
};

/// Whether a loop whose tail is `tail`, after `steps` steps, is slow rather than not converging: it
/// decreases geometrically and would reach the tolerance within another `steps` steps.
[[nodiscard]] bool is_slow(const TailDecay& tail, int steps);

/// Tolerance on the boxes: Ipopt's bound_relax_factor lets iterates sit about 1e-8 outside them.
inline constexpr double kConstraintTolerance = 1e-6;

/// Why a loop did not converge, in one line: the status with the step it stopped at, the first failed
/// solve and its status, the non-finite model value behind it (kNonFiniteModelMarker, then which
/// function, where, which component), the first box left (which state or input component, at which
/// step, by how much) and the final ||x|| against the tolerance. Empty for a converged loop.
std::string describe_outcome(const ClosedLoopResult& result, const ClosedLoopSettings& settings);

/// Runs the loop. Never throws on numerical trouble; x0 of the wrong size throws tcbench::Error.
ClosedLoopResult simulate_closed_loop(const Problem& problem, const TerminalCost& terminal, OcpSolver& solver,
                                      const VectorView& x0, int horizon, const ClosedLoopSettings& settings);

/// Summary statistics over the per-step solve records (successful and failed solves alike).
struct SolveTimeSummary {
  double wall_median_s = 0.0;
  double wall_p95_s = 0.0;
  double cpu_median_s = 0.0;
  double iterations_median = 0.0;
};
SolveTimeSummary summarize_solves(const std::vector<StepRecord>& steps);

/// Quantile by linear interpolation between order statistics (q in [0, 1]); 0 for an empty input.
double quantile(std::vector<double> values, double q);

}  // namespace tcbench
