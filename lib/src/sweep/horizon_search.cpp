#include "tcbench/sweep/horizon_search.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "tcbench/error.hpp"

namespace tcbench {

std::string SearchGoal::label() const {
  switch (kind) {
    case Kind::kConverges:
      return "converges";
    case Kind::kCostRatioWithin:
      return fmt::format("cost_ratio_within={:g}", delta);
    case Kind::kMatchesReference:
      return fmt::format("matches {}", reference);
  }
  return "converges";
}

bool meets(const SearchGoal& goal, const LoopOutcome& o) {
  if (!o.converged) return false;
  switch (goal.kind) {
    case SearchGoal::Kind::kConverges:
      return true;
    case SearchGoal::Kind::kCostRatioWithin:
      return o.cost_ratio <= 1.0 + goal.delta;
    case SearchGoal::Kind::kMatchesReference:
      return o.cost_ratio <= goal.reference_ratio;
  }
  return false;
}

GoalVerdict verdict(const SearchGoal& goal, const LoopOutcome& o) {
  if (meets(goal, o)) return GoalVerdict::kMet;
  if (!o.slow) return GoalVerdict::kFailed;
  // A cost it has paid already above the goal's bound only grows with more steps: that fails for good.
  switch (goal.kind) {
    case SearchGoal::Kind::kConverges:
      return GoalVerdict::kSlow;
    case SearchGoal::Kind::kCostRatioWithin:
      return o.partial_cost_ratio > 1.0 + goal.delta ? GoalVerdict::kFailed : GoalVerdict::kSlow;
    case SearchGoal::Kind::kMatchesReference:
      return o.partial_cost_ratio > goal.reference_ratio ? GoalVerdict::kFailed : GoalVerdict::kSlow;
  }
  return GoalVerdict::kSlow;
}

bool slow_below(const std::vector<int>& slow, std::optional<int> found) {
  return std::any_of(slow.begin(), slow.end(), [&](int n) { return !found || n < *found; });
}

std::string to_string(Monotonicity m) {
  switch (m) {
    case Monotonicity::kVerified:
      return "verified";
    case Monotonicity::kViolated:
      return "violated";
    case Monotonicity::kNotChecked:
      return "not_checked";
  }
  return "not_checked";
}

HorizonSearch::HorizonSearch(SearchRange range, SearchGoal goal) : range_(range), goal_(std::move(goal)) {
  if (range_.n_min < 1 || range_.n_max < range_.n_min || range_.verify < 0) {
    throw Error(
        fmt::format("horizon search: need 1 <= n_min <= n_max and verify >= 0, got [{}, {}], verify {}",
                    range_.n_min, range_.n_max, range_.verify));
  }
  probe_ = range_.n_min;
}

std::optional<int> HorizonSearch::next() const {
  if (phase_ == Phase::kDone) return std::nullopt;
  return probe_;
}

void HorizonSearch::record(int n, const LoopOutcome& outcome) {
  if (phase_ == Phase::kDone || n != probe_) {
    throw Error(fmt::format("horizon search: outcome of N = {} recorded, N = {} was asked for", n, probe_));
  }
  result_.visited.push_back(n);
  const GoalVerdict v = verdict(goal_, outcome);
  if (v == GoalVerdict::kSlow) result_.slow.push_back(n);
  if (v != GoalVerdict::kMet && outcome.non_finite_model && !result_.non_finite_at) result_.non_finite_at = n;
  advance(n, v);
  // A horizon asked for again (the window can reach one the doubling phase tested) is answered from
  // what is known: it is neither run nor counted twice.
  while (phase_ != Phase::kDone && known_.contains(probe_)) advance(probe_, known_.at(probe_));
}

void HorizonSearch::advance(int n, GoalVerdict v) {
  known_[n] = v;
  // Below the found N a slow loop has not met the goal within its steps; above it, it has not failed.
  switch (phase_) {
    case Phase::kDoubling:
      after_doubling(n, v == GoalVerdict::kMet);
      break;
    case Phase::kBisection:
      after_bisection(n, v == GoalVerdict::kMet);
      break;
    case Phase::kWindow:
      after_window(n, v);
      break;
    case Phase::kDone:
      break;
  }
}

void HorizonSearch::after_doubling(int n, bool ok) {
  if (ok) {
    pass_ = n;
  } else {
    fail_ = n;
    if (n == range_.n_max) {  // nothing up to n_max meets the goal
      phase_ = Phase::kDone;
      return;
    }
    probe_ = std::min(2 * n, range_.n_max);
    return;
  }
  phase_ = Phase::kBisection;
  after_bisection(n, true);
}

void HorizonSearch::after_bisection(int n, bool ok) {
  if (ok) {
    pass_ = std::min(pass_.value_or(n), n);
  } else {
    fail_ = std::max(fail_.value_or(n), n);
  }
  const int lo = fail_.value_or(range_.n_min - 1);
  if (*pass_ - lo <= 1) {
    result_.found = *pass_;
    start_window();
    return;
  }
  probe_ = lo + (*pass_ - lo) / 2;
}

void HorizonSearch::start_window() {
  const int last = std::min(*result_.found + range_.verify, range_.n_max);
  if (last <= *result_.found) {
    phase_ = Phase::kDone;
    return;
  }
  phase_ = Phase::kWindow;
  probe_ = *result_.found + 1;
}

void HorizonSearch::after_window(int n, GoalVerdict v) {
  if (v == GoalVerdict::kFailed) {
    result_.monotonicity = Monotonicity::kViolated;
    result_.violated_at = n;
    phase_ = Phase::kDone;
    return;
  }
  if (n >= std::min(*result_.found + range_.verify, range_.n_max)) {
    result_.monotonicity = Monotonicity::kVerified;
    phase_ = Phase::kDone;
    return;
  }
  probe_ = n + 1;
}

}  // namespace tcbench
