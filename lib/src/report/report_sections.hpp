#pragma once
// The sections of report.md, each rendered from the report's inputs (docs/report.md describes them
// in this order). Private.

#include <map>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "report/report_analysis.hpp"
#include "report/report_context.hpp"

namespace tcbench::detail {

/// Timing columns get a minimum width, so that a changed timing does not re-pad the whole column.
inline constexpr std::size_t kTimeWidth = 10;

/// A fenced block that no run of backticks inside `text` can close.
std::string fenced(const std::string& text, std::string_view info);
/// Inline code, or n/a for empty text.
std::string code_or_na(const std::string& s);
/// Escaped text, or n/a for empty text.
std::string text_or_na(const std::string& s);

std::string environment_section(const ReportContext& c);
std::string suite_section(const ReportContext& c);
/// Everything about one system: strategies, comparisons, certificates, failures, plots, figures.
std::string system_section(ReportContext& c, const std::string& system);
std::string curves_section(ReportContext& c);

// Parts of system_section.
/// The bounds behind the theoretical horizons of a system's terminals (docs/theory.md §8.1): per
/// terminal with a horizon the key "[k]" of its (bound, set), and the legend, which says that rows of
/// different keys are not ranked against each other. Empty when no certificate has a horizon.
struct BoundLegend {
  std::map<std::string, std::string> cell;  ///< terminal -> "[k]"
  std::string text;
};
BoundLegend bound_legend(const ReportContext& c, const std::string& system, const std::vector<Group>& groups);
std::string certificates_section(const ReportContext& c, const std::string& system,
                                 const std::vector<Group>& groups);
std::string quadratic_parts_section(const ReportContext& c, const std::string& system,
                                    const std::vector<Group>& groups);
std::string plots_section(ReportContext& c, const std::string& system, const std::vector<Group>& groups,
                          const std::set<int>& horizons, std::optional<int> n_star, bool with_profile);
std::string figures_section(ReportContext& c, const std::string& system, const std::vector<Group>& groups);

}  // namespace tcbench::detail
