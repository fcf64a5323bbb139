#pragma once
// What the report computes from the rows before it renders them: the groups of a system (one per
// terminal and solver profile), the comparison horizon, horizon matches and the seed's Theorem 5
// performance bound. Pure functions of the inputs. Private.

#include <cstddef>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "report/report_context.hpp"

namespace tcbench::detail {

/// The rows of one terminal and solver profile on one system.
struct Group {
  std::string terminal;
  std::string profile;
  std::string strategy;
  std::vector<const ResultRecord*> rows;         ///< the grid's closed loops
  std::vector<const ResultRecord*> search_rows;  ///< the minimal-horizon searches' (origin search)
};

/// Median of the non-NaN values; NaN when there are none.
double median(std::vector<double> v);
std::optional<double> as_optional(double v);
std::optional<double> as_optional(std::optional<int> v);

/// Every system label of any input, in suite order, then by name.
std::vector<std::string> report_systems(const ReportData& in);
/// The groups of `system`: terminals in `terminal_order` (every terminal of any input, a terminal
/// without rows as one empty group), each split by solver profile (default first).
std::vector<Group> groups_of(const ReportData& in, const Order& terminal_order, const std::string& system);
/// "terminal (profile)" when several profiles are shown, else "terminal".
std::string group_label(const Group& g, bool with_profile);
/// The first solver profile with rows.
std::string first_profile(const std::vector<Group>& groups);
/// The horizon the strategies table compares cost ratios at, and the initial states it compares on.
struct Comparison {
  int horizon = 0;
  std::set<std::size_t> initial_states;  ///< converged for every strategy that converged at all there
  bool everything_converged = false;     ///< every terminal from every initial state
};
/// The largest tested N at which every group with rows converged from every initial state; failing
/// that, the largest N whose common set is largest (a strategy that converged from none there does
/// not count: it is marked, not allowed to blank the others).
std::optional<Comparison> comparison_horizon(const std::vector<Group>& groups, const std::set<int>& horizons);

/// A [[report.horizon_match]]: for each compared terminal, the smallest tested N at which it does at
/// least as well as the reference closed loop from every initial state (converged, cost ratio no
/// larger than the reference's at the same x0), and the smallest N from which every larger one does.
struct HorizonMatchRow {
  std::string terminal;
  std::map<int, bool> matches;  ///< tested N -> matches from every initial state
  std::map<int, double> worst;  ///< tested N -> largest cost ratio
  std::optional<int> first;
  std::optional<int> from_on;
};
struct HorizonMatch {
  bool reference_converged = false;     ///< from every initial state it ran
  std::map<std::size_t, double> ratio;  ///< x0 -> cost ratio of the reference
  double worst = 0.0;                   ///< largest reference ratio
  std::vector<HorizonMatchRow> rows;
};
HorizonMatch match_horizons(const HorizonMatchSpec& spec, const std::vector<Group>& groups);

/// The seed's Theorem 5 bound J_cl <= V_inf / alpha, alpha = c_V / (1 + c_e) (theory §5.1), at the
/// tested horizons of a group whose certificate has c_e, c_delta, gamma, epsilon and vbar.
struct BoundRow {
  int horizon = 0;
  double alpha = 0.0;
  bool applies_a = false;  ///< N > N_vbar in reading A
  bool applies_b = false;
  double worst_ratio = 0.0;  ///< over the converged initial states (-inf: none)
  std::size_t converged = 0, total = 0, inside_vbar = 0;
};
struct PerformanceBound {
  std::vector<BoundRow> rows;  ///< horizons where alpha > 0 or the theorem applies
  std::size_t tested = 0;
  std::size_t skipped = 0;  ///< tested horizons with alpha <= 0 where it does not apply
};
std::optional<PerformanceBound> performance_bound(const CertificateRecord& certificate, const Group& group);

}  // namespace tcbench::detail
