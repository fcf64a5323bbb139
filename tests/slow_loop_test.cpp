// A closed loop that is still falling geometrically when its steps run out is `slow`, told apart from
// one that does not converge (it stalls away from 0) by the verdict `slow` beside the status: tail_decay.hpp
// on synthetic tails, closed loops of test plants of both kinds, and the minimal-horizon search and the
// grid's reading, which never mark a slow loop as a violation of monotonicity (†) and say when more steps
// could lower an answer.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <vector>

#include "tcbench/closed_loop.hpp"
#include "tcbench/io/results_schema.hpp"
#include "tcbench/ocp/ipopt_solver.hpp"
#include "tcbench/sweep/horizon_search.hpp"
#include "tcbench/sweep/minimal_horizons.hpp"
#include "tcbench/systems/autodiff_system.hpp"
#include "tcbench/terminal/terminal_cost.hpp"

namespace tcbench {
namespace {

// States x(0..K) of a 2-state loop with ||x(k)|| = norm(k), alternating between the axes so that the
// states turn as a spiral's would.
Matrix states_with_norms(int K, const auto& norm) {
  Matrix x = Matrix::Zero(2, K + 1);
  for (int k = 0; k <= K; ++k) x(k % 2, k) = norm(k);
  return x;
}

TEST(TailDecay, AGeometricTailIsDecreasingAndSaysHowManyMoreStepsItNeeds) {
  // 0.97^150 = 0.0104: above 1e-3, and 0.97^n falls by another factor 10.4 in 77 steps.
  const auto t = tail_decay(states_with_norms(150, [](int k) { return std::pow(0.97, k); }), 1e-3);
  ASSERT_TRUE(t);
  EXPECT_EQ(t->segment, 12);
  EXPECT_TRUE(t->decreasing);
  EXPECT_NEAR(t->rate, 0.97, 1e-12);
  EXPECT_EQ(t->more_steps, 77);
  EXPECT_TRUE(is_slow(*t, 150));
  // At 0.995 per step it would need 468 more: not within another 150 steps.
  const auto slower = tail_decay(states_with_norms(150, [](int k) { return std::pow(0.995, k); }), 1e-3);
  ASSERT_TRUE(slower);
  EXPECT_TRUE(slower->decreasing);
  EXPECT_FALSE(is_slow(*slower, 150));
}

TEST(TailDecay, ASpiralIsJudgedByItsEnvelope) {
  // ||x|| oscillates by a factor 2 around a geometric envelope: the peaks fall geometrically.
  const auto t = tail_decay(
      states_with_norms(150, [](int k) { return std::pow(0.97, k) * (1.5 + 0.5 * std::cos(0.9 * k)); }),
      1e-3);
  ASSERT_TRUE(t);
  EXPECT_TRUE(t->decreasing);
  EXPECT_TRUE(is_slow(*t, 150));
}

TEST(TailDecay, ALoopSettlingAwayFromZeroIsNotDecreasing) {
  // 2e-3 + 0.9^k falls ever more slowly towards 2e-3, above the tolerance.
  const auto stall = tail_decay(states_with_norms(150, [](int k) { return 2e-3 + std::pow(0.9, k); }), 1e-3);
  ASSERT_TRUE(stall);
  EXPECT_FALSE(stall->decreasing);
  EXPECT_EQ(stall->more_steps, -1);
  EXPECT_FALSE(is_slow(*stall, 150));
  // Constant and growing tails are not decreasing either.
  EXPECT_FALSE(tail_decay(states_with_norms(150, [](int) { return 0.5; }), 1e-3)->decreasing);
  EXPECT_FALSE(
      tail_decay(states_with_norms(150, [](int k) { return 1e-3 * std::pow(1.01, k); }), 1e-3)->decreasing);
  // Too short to judge (segments of fewer than kMinTailSegment steps), or not finite.
  EXPECT_FALSE(tail_decay(states_with_norms(35, [](int k) { return std::pow(0.97, k); }), 1e-3));
  Matrix bad = states_with_norms(150, [](int k) { return std::pow(0.97, k); });
  bad(0, 10) = std::nan("");
  EXPECT_FALSE(tail_decay(bad, 1e-3));
}

// x+ = diag(a, 0.5) x + [0.01; 1] u with Q = I, R = 0.1 in |x| <= 3, |u| <= 2: x1 is barely
// controllable, so it decays at about a per step whatever the horizon.
struct WeakFirstState {
  double a;
  template <class T>
  void operator()(const Eigen::Matrix<T, 2, 1>& x, const Eigen::Matrix<T, 1, 1>& u,
                  Eigen::Matrix<T, 2, 1>& out) const {
    out(0) = T(a) * x(0) + T(0.01) * u(0);
    out(1) = T(0.5) * x(1) + u(0);
  }
};

Problem weak_first_state(double a) {
  return {make_autodiff_system<2, 1>("weak-first-state", WeakFirstState{a}, Box::uniform(2, -3.0, 3.0),
                                     Box::uniform(1, -2.0, 2.0)),
          StageCost(Matrix::Identity(2, 2), 0.1 * Matrix::Identity(1, 1))};
}

Vector x0() {
  Vector x(2);
  x << 1.0, 0.0;
  return x;
}

ClosedLoopResult loop(const Problem& p, int steps, int horizon = 5) {
  IpoptOcpSolver solver;
  const ZeroTerminalCost none;
  ClosedLoopSettings settings;
  settings.steps = steps;
  return simulate_closed_loop(p, none, solver, x0(), horizon, settings);
}

TEST(SlowLoop, StillFallingAtTheLastStepIsSlowAndConvergesWithTwiceTheSteps) {
  const Problem p = weak_first_state(0.97);
  const ClosedLoopResult r = loop(p, 150);
  // Within its steps it did not converge: the status says that, the verdict `slow` tells it apart.
  EXPECT_EQ(r.status, ClosedLoopStatus::kNotConverged);
  EXPECT_TRUE(r.slow);
  EXPECT_FALSE(r.converged);
  EXPECT_GT(r.final_state_norm, 1e-3);
  ASSERT_TRUE(r.tail);
  EXPECT_TRUE(r.tail->decreasing);
  EXPECT_LE(r.tail->more_steps, 150);
  EXPECT_NEAR(r.tail->rate, 0.97, 1e-3);
  // What it promised: with twice the steps it converges.
  const ClosedLoopResult twice = loop(p, 300);
  EXPECT_EQ(twice.status, ClosedLoopStatus::kConverged);
  EXPECT_FALSE(twice.slow);
}

TEST(SlowLoop, ALoopThatStallsIsNotConverged) {
  // a = 1: x1 is an integrator that the weak input moves only slowly (u is costly): ||x|| creeps
  // towards 0 ever more slowly, not geometrically.
  const ClosedLoopResult r = loop(weak_first_state(1.0), 150);
  EXPECT_EQ(r.status, ClosedLoopStatus::kNotConverged) << describe_outcome(r, ClosedLoopSettings{});
  EXPECT_FALSE(r.slow);
  ASSERT_TRUE(r.tail);
  EXPECT_FALSE(is_slow(*r.tail, 150));
}

LoopOutcome met() { return {true, 1.0}; }
LoopOutcome failed() { return {}; }
LoopOutcome slow(double partial_ratio = 0.9) {
  LoopOutcome o;
  o.slow = true;
  o.partial_cost_ratio = partial_ratio;
  return o;
}

TEST(SlowLoop, TheSearchDoesNotMarkASlowLoopAboveTheAnswerAsAViolation) {
  // The observed case: converged from N = 3 except at N = 5, whose loop was still falling at the end.
  const auto outcome = [](int n) { return n == 5 ? slow() : n >= 3 ? met() : failed(); };
  const SearchResult r = run_search({1, 60, 3}, {}, outcome);
  ASSERT_TRUE(r.found);
  EXPECT_EQ(*r.found, 3);
  EXPECT_EQ(r.monotonicity, Monotonicity::kVerified);
  EXPECT_FALSE(r.violated_at);
  EXPECT_EQ(r.slow, (std::vector<int>{5}));
  EXPECT_FALSE(slow_below(r.slow, r.found));
  // A loop that really fails there is still a violation.
  const SearchResult v = run_search({1, 60, 3}, {}, [](int n) {
    return n == 5 ? failed() : n >= 3 ? met() : failed();
  });
  EXPECT_EQ(v.monotonicity, Monotonicity::kViolated);
  EXPECT_EQ(v.violated_at, 5);
}

TEST(SlowLoop, ASlowLoopBelowTheAnswerLeavesItOpenToMoreSteps) {
  // Slow at 4, converged from 5: the answer is 5 within the steps, and more steps could lower it.
  const auto outcome = [](int n) { return n == 4 ? slow() : n >= 5 ? met() : failed(); };
  const SearchResult r = run_search({1, 60, 3}, {}, outcome);
  EXPECT_EQ(r.found, 5);
  EXPECT_EQ(r.slow, (std::vector<int>{4}));
  EXPECT_TRUE(slow_below(r.slow, r.found));
  EXPECT_TRUE(slow_below({7}, std::nullopt));
}

TEST(SlowLoop, ACostGoalAlreadyExceededIsFailedForGood) {
  SearchGoal within;
  within.kind = SearchGoal::Kind::kCostRatioWithin;
  within.delta = 0.05;
  EXPECT_EQ(verdict(within, slow(0.9)), GoalVerdict::kSlow);
  // Stage costs are >= 0: a cost already 1.2 V_inf ends above 1.05 V_inf whatever the steps.
  EXPECT_EQ(verdict(within, slow(1.2)), GoalVerdict::kFailed);
  EXPECT_EQ(verdict(SearchGoal{}, slow(1.2)), GoalVerdict::kSlow);
  EXPECT_EQ(verdict(SearchGoal{}, failed()), GoalVerdict::kFailed);
  EXPECT_EQ(verdict(SearchGoal{}, met()), GoalVerdict::kMet);
}

ResultRecord grid_row(int horizon, ScenarioStatus status, bool slow = false) {
  ResultRecord r;
  r.system = "s";
  r.terminal = "none";
  r.strategy = "none";
  r.solver_profile = "default";
  r.horizon = horizon;
  r.status = status;
  r.converged = status == ScenarioStatus::kConverged;
  r.cost_ratio = r.converged ? 1.0 : ResultRecord::kNotAvailable;
  r.slow = slow;
  return r;
}

TEST(SlowLoop, TheGridReadsASlowLoopAsNeitherConvergedNorFailed) {
  // Converged at 3, 4, 6, slow at 5: minimal horizon 3 and monotone (a failure at 5 would be †).
  std::vector<ResultRecord> rows;
  for (int n : {1, 2}) rows.push_back(grid_row(n, ScenarioStatus::kNotConverged));
  for (int n : {3, 4, 6}) rows.push_back(grid_row(n, ScenarioStatus::kConverged));
  rows.push_back(grid_row(5, ScenarioStatus::kNotConverged, /*slow=*/true));
  const auto h = grid_minimal_horizons(rows, {});
  ASSERT_EQ(h.size(), 1u);
  EXPECT_EQ(h[0].min_horizon, 3);
  EXPECT_EQ(h[0].bound, "exact");
  EXPECT_EQ(h[0].monotonicity, "verified");
  EXPECT_FALSE(h[0].steps_limited);
  // Slow at 2, below the answer: more steps could lower it.
  rows[1] = grid_row(2, ScenarioStatus::kNotConverged, /*slow=*/true);
  const auto open = grid_minimal_horizons(rows, {});
  EXPECT_EQ(open[0].min_horizon, 3);
  EXPECT_EQ(open[0].bound, "exact");
  EXPECT_TRUE(open[0].steps_limited);
  // The same rows without the verdict (slow read as failed): N = 5 breaks monotonicity.
  rows[1] = grid_row(2, ScenarioStatus::kNotConverged);
  rows.back() = grid_row(5, ScenarioStatus::kNotConverged);
  const auto plain = grid_minimal_horizons(rows, {});
  EXPECT_EQ(plain[0].min_horizon, 6);
}

}  // namespace
}  // namespace tcbench
