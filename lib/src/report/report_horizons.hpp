#pragma once
// The empirical minimal horizon of a terminal as the report states it: horizons.csv has one row per
// initial state (and goal); the report needs one number per (system, terminal, solver profile) and the
// words that qualify it. Private.

#include <map>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

#include "tcbench/io/results_schema.hpp"

namespace tcbench::detail {

/// system, terminal, solver profile
using HorizonKey = std::tuple<std::string, std::string, std::string>;

struct HorizonSummary {
  std::string strategy;
  std::string method;  ///< "search" or "grid" (the rows' method)
  std::optional<int> theoretical;
  /// The smallest N that works from every initial state (the largest of the per-state minima); empty
  /// when some initial state never converged in the range, or a search is incomplete.
  std::optional<int> empirical;
  /// The table cell: "7", "≤ 5" (the smallest tested horizon already converges), "> 40" (nothing up to
  /// 40 converged from some initial state), "n/a" (a search ran in another shard), "> 40 (non-finite model)"
  /// (nothing converged and loops failed on a non-finite model value), with "†" when a search found the goal
  /// not monotone in N from some initial state and "‡" when more closed-loop steps could lower it (a slower
  /// loop below).
  std::string cell;
  double conservatism = kMissingNumber;  ///< theoretical / empirical
  std::size_t initial_states = 0;
  std::size_t non_monotone = 0;  ///< initial states whose verification window found a failure
  std::size_t steps_limited =
      0;  ///< initial states whose answer more steps could change (HorizonRecord::steps_limited)
  bool model_not_finite = false;  ///< nothing converged and loops failed on the model (kModelNotFiniteBound)
  int closed_loops = 0;           ///< closed loops the searches spent (search method)
};

/// What "‡" and "(non-finite model)" mean, for the ones a table shows ("; `‡`: ..."; empty for none).
std::string steps_and_model_notes(bool steps_limited, bool model_not_finite);

/// The rows of horizons.csv with `goal` summarised per (system, terminal, solver profile).
std::map<HorizonKey, HorizonSummary> summarize_horizons(const std::vector<HorizonRecord>& records,
                                                        const std::string& goal = "converges");

}  // namespace tcbench::detail
