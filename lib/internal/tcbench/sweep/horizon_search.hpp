#pragma once
/// \file sweep/horizon_search.hpp
/// The search for an empirical minimal horizon: the smallest N in [n_min, n_max] whose closed loop
/// from one initial state meets a goal (it converges; or also its cost is within 1 + delta of
/// V_inf; or it is at least as good as a reference closed loop). A doubling phase (n_min, 2 n_min,
/// 4 n_min, ..., n_max) brackets the first success, bisection narrows the bracket to one step, and a
/// verification window tests the `verify` horizons above the found N: if one of them fails, the goal
/// is not monotone in N there, and the result says so instead of hiding it.
///
/// A slow loop (closed_loop.hpp: still falling geometrically when its steps ran out) neither meets
/// the goal nor fails it for good: the doubling phase and the bisection count it as not meeting the
/// goal within the loop's steps (the found N is the smallest that does), the window does not count it
/// as a violation, and the result lists it, so that its reader knows the found N could be lower with
/// more steps. A loop that failed on a non-finite value of the model is counted as failing, as before
/// (at another horizon the loop may stay where the model is finite), and noted: a search that finds
/// nothing then says that the model, not only the horizon, is in question.
///
/// The search is a pure state machine over outcomes: `next()` names the horizon it needs, `record()`
/// gives it that horizon's outcome. The same sequence of outcomes gives the same sequence of
/// horizons, so a sweep can run it, resume it, and rebuild its result from results.csv alone.

#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace tcbench {

/// What a closed loop must achieve.
struct SearchGoal {
  enum class Kind {
    kConverges,        ///< it converges
    kCostRatioWithin,  ///< it converges with closed-loop cost <= (1 + delta) V_inf
    kMatchesReference  ///< it converges with cost ratio <= the reference loop's (horizon matches)
  };
  Kind kind = Kind::kConverges;
  double delta = 0.0;                                                 ///< kCostRatioWithin
  double reference_ratio = std::numeric_limits<double>::quiet_NaN();  ///< kMatchesReference
  std::string reference;                                              ///< e.g. "avi at N = 10"

  /// "converges", "cost_ratio_within=0.001", "matches avi at N = 10".
  [[nodiscard]] std::string label() const;
};

/// What the search needs of one closed loop.
struct LoopOutcome {
  bool converged = false;
  double cost_ratio = std::numeric_limits<double>::quiet_NaN();  ///< NaN unless converged
  bool slow = false;  ///< status `slow`: it would converge with more steps
  /// A slow loop's cost over its steps / V_inf: a lower bound of the ratio it would end with (stage
  /// costs are >= 0, more steps only add to it); NaN when unknown.
  double partial_cost_ratio = std::numeric_limits<double>::quiet_NaN();
  bool non_finite_model = false;  ///< it failed on a non-finite value of the model (non_finite.hpp)
};

[[nodiscard]] bool meets(const SearchGoal& goal, const LoopOutcome& outcome);

/// What a loop says about a goal: it meets it, fails it (more steps would not change that), or is
/// slow and would decide it only with more steps. A slow loop whose partial cost ratio already
/// exceeds a cost goal fails it.
enum class GoalVerdict { kMet, kFailed, kSlow };
[[nodiscard]] GoalVerdict verdict(const SearchGoal& goal, const LoopOutcome& outcome);

struct SearchRange {
  int n_min = 1;
  int n_max = 100;
  int verify = 3;  ///< horizons above the found N that must meet the goal too
};

enum class Monotonicity {
  kVerified,    ///< every horizon of the verification window met the goal
  kViolated,    ///< one did not: the goal is not monotone in N there
  kNotChecked,  ///< no window (the found N is n_max, verify = 0, or nothing was found)
};
std::string to_string(Monotonicity m);

struct SearchResult {
  std::optional<int> found;  ///< the smallest N found; empty: no N <= n_max meets the goal
  std::vector<int> visited;  ///< every horizon evaluated, in order, each once (the closed loops spent)
  Monotonicity monotonicity = Monotonicity::kNotChecked;
  std::optional<int> violated_at;  ///< the first window horizon that failed
  std::vector<int> slow;           ///< the visited horizons whose loops were slow, in order
  /// The first visited horizon whose loop failed on a non-finite model value.
  std::optional<int> non_finite_at;
};

/// Whether a slow loop lies below the found N (anywhere, when nothing was found): then more steps
/// could lower the answer (or give one).
[[nodiscard]] bool slow_below(const std::vector<int>& slow, std::optional<int> found);

class HorizonSearch {
 public:
  /// Throws tcbench::Error unless 1 <= n_min <= n_max and verify >= 0.
  HorizonSearch(SearchRange range, SearchGoal goal);

  /// The horizon whose outcome is needed next; nothing once the search is done.
  [[nodiscard]] std::optional<int> next() const;
  /// The outcome of horizon `n`, which must be next().
  void record(int n, const LoopOutcome& outcome);
  [[nodiscard]] bool done() const { return !next(); }
  [[nodiscard]] const SearchResult& result() const { return result_; }
  [[nodiscard]] const SearchGoal& goal() const { return goal_; }
  [[nodiscard]] const SearchRange& range() const { return range_; }

 private:
  enum class Phase { kDoubling, kBisection, kWindow, kDone };
  void advance(int n, GoalVerdict v);
  void after_doubling(int n, bool ok);
  void after_bisection(int n, bool ok);
  void after_window(int n, GoalVerdict v);
  void start_window();

  SearchRange range_;
  SearchGoal goal_;
  Phase phase_ = Phase::kDoubling;
  int probe_ = 0;                     // the horizon next() returns
  std::optional<int> fail_;           // largest horizon known to fail (bisection's lower end)
  std::optional<int> pass_;           // smallest horizon known to pass (bisection's upper end)
  std::map<int, GoalVerdict> known_;  // horizon -> what its loop said about the goal
  SearchResult result_;
};

/// Runs a search to its end, asking `outcome(n)` for every horizon it needs.
template <class Outcome>
SearchResult run_search(SearchRange range, SearchGoal goal, const Outcome& outcome) {
  HorizonSearch search(range, std::move(goal));
  while (const auto n = search.next()) search.record(*n, outcome(*n));
  return search.result();
}

}  // namespace tcbench
