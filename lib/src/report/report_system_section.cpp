// One system's section: the strategies table, cost ratios by horizon, horizon matches, the
// Theorem 5 bound and the failures; certificates and plots come from their own files.
#include <fmt/format.h>

#include <algorithm>
#include <tuple>

#include "report/report_sections.hpp"
#include "tcbench/ocp/ocp_backend.hpp"
#include "tcbench/report/markdown.hpp"

namespace tcbench::detail {
namespace {

bool is_converged(const ResultRecord* r) { return r->status == ScenarioStatus::kConverged; }

// The OCP back end of a row, shown where some row of the system was not solved by Ipopt.
bool shows_backend(const std::vector<Group>& groups) {
  for (const auto& g : groups) {
    for (const ResultRecord* r : g.rows) {
      if (!r->backend.empty() && r->backend != to_string(OcpBackend::kIpopt)) return true;
    }
  }
  return false;
}

std::vector<MarkdownColumn> strategy_columns(bool with_profile, bool with_backend,
                                             std::optional<int> n_star) {
  std::vector<MarkdownColumn> columns{{"terminal"}, {"strategy"}};
  if (with_profile) columns.push_back({"solver profile"});
  if (with_backend) columns.push_back({"back end"});
  const std::string ratio_header = n_star ? fmt::format("cost ratio (N = {})", *n_star) : "cost ratio";
  for (const auto& col : std::vector<MarkdownColumn>{{"theoretical N", Align::kRight},
                                                     {"empirical N", Align::kRight},
                                                     {"raw N", Align::kRight},
                                                     {"conservatism", Align::kRight},
                                                     {ratio_header, Align::kRight},
                                                     {"converged", Align::kRight},
                                                     {"solve median (ms)", Align::kRight, kTimeWidth},
                                                     {"solve p95 (ms)", Align::kRight, kTimeWidth}}) {
    columns.push_back(col);
  }
  return columns;
}

std::vector<std::string> strategy_row(const Group& g, const HorizonRecord* h, bool with_profile,
                                      bool with_backend, std::optional<int> n_star) {
  std::vector<std::string> row{markdown_code(g.terminal), code_or_na(g.strategy)};
  if (with_profile) row.push_back(code_or_na(g.profile));
  if (with_backend)
    row.push_back(g.rows.empty() ? std::string(kNotAvailable) : code_or_na(g.rows[0]->backend));
  row.push_back(format_cell(h ? as_optional(h->theoretical_horizon) : std::nullopt, NumberKind::kInteger));
  row.push_back(format_cell(h ? as_optional(h->empirical_min_horizon) : std::nullopt, NumberKind::kInteger));
  row.push_back(format_cell(h ? as_optional(h->raw_min_horizon) : std::nullopt, NumberKind::kInteger));
  row.push_back(format_cell(h ? as_optional(h->conservatism) : std::nullopt, NumberKind::kRatio));
  std::vector<double> ratios, medians, p95s;
  std::size_t converged = 0;
  for (const ResultRecord* r : g.rows) {
    if (n_star && r->horizon == *n_star) ratios.push_back(r->cost_ratio);
    medians.push_back(r->solve_time_median_s * 1e3);
    p95s.push_back(r->solve_time_p95_s * 1e3);
    converged += is_converged(r) ? 1 : 0;
  }
  row.push_back(format_cell(as_optional(median(ratios)), NumberKind::kRatio));
  row.push_back(fmt::format("{}/{}", converged, g.rows.size()));
  row.push_back(format_cell(as_optional(median(medians)), NumberKind::kTime));
  row.push_back(format_cell(as_optional(median(p95s)), NumberKind::kTime));
  return row;
}

std::string strategies_table(const ReportContext& c, const std::string& system,
                             const std::vector<Group>& groups, bool with_profile, std::optional<int> n_star) {
  const bool with_backend = shows_backend(groups);
  MarkdownTable table(strategy_columns(with_profile, with_backend, n_star));
  for (const auto& g : groups) {
    const auto h = c.in.horizons.find({system, g.terminal});
    table.add_row(
        strategy_row(g, h == c.in.horizons.end() ? nullptr : &h->second, with_profile, with_backend, n_star));
  }
  std::string out = "### Strategies\n\n" + table.render() + "\n";
  if (n_star) {
    out += fmt::format(
        "Cost ratio: median over initial states of closed-loop cost / V_inf at N = {}, the largest tested "
        "horizon at which every terminal converged from every initial state. ",
        *n_star);
  } else {
    out +=
        "Cost ratio: not compared, because no tested horizon has every terminal converging from every "
        "initial state (see the plot for the ratio at each horizon). ";
  }
  return out +
         "Empirical N: smallest tested N from which every larger tested N converges from every initial "
         "state; "
         "raw N: smallest tested N that converges from every initial state; conservatism: theoretical / "
         "empirical. Solve times: median over the row's scenarios of each scenario's per-step median and "
         "95th percentile.\n\n";
}

// The median ratio of `g` over the initial states that converged at n, with "(k/n)" for a subset.
std::string ratio_cell(const Group& g, int n) {
  std::vector<double> ratios;
  std::size_t total = 0;
  for (const ResultRecord* r : g.rows) {
    if (r->horizon != n) continue;
    ++total;
    if (is_converged(r)) ratios.push_back(r->cost_ratio);
  }
  if (total == 0) return {};
  if (ratios.empty()) return fmt::format("none of {}", total);
  // Six digits: near N = 60 the strategies differ in the fourth decimal.
  std::string cell = format_cell(as_optional(median(ratios)), NumberKind::kValue);
  if (ratios.size() < total) cell += fmt::format(" ({}/{})", ratios.size(), total);
  return cell;
}

std::string ratio_by_horizon_section(const std::vector<Group>& groups, const std::set<int>& horizons,
                                     bool with_profile) {
  if (horizons.size() < 2) return {};
  std::vector<const Group*> shown;
  for (const auto& g : groups) {
    if (!g.rows.empty()) shown.push_back(&g);
  }
  if (shown.empty()) return {};
  std::vector<MarkdownColumn> columns{{"N", Align::kRight}};
  for (const Group* g : shown)
    columns.push_back({markdown_code(group_label(*g, with_profile)), Align::kRight});
  MarkdownTable table(columns);
  for (const int n : horizons) {
    std::vector<std::string> row{fmt::format("{}", n)};
    for (const Group* g : shown) row.push_back(ratio_cell(*g, n));
    table.add_row(std::move(row));
  }
  return "### Cost ratio by horizon\n\n" + table.render() +
         "\nMedian of closed-loop cost / V_inf over the initial states that converged at that horizon (6 "
         "significant digits); "
         "`(k/n)`: only k of the n initial states converged; `none of n`: none did; empty: not run.\n\n";
}

std::string horizon_match_table(const HorizonMatch& m) {
  MarkdownTable table({{"terminal"},
                       {"first N", Align::kRight},
                       {"from N on", Align::kRight},
                       {"max ratio at first N", Align::kRight},
                       {"horizons tested"}});
  for (const auto& row : m.rows) {
    const std::string tested = row.matches.empty()
                                   ? "none"
                                   : fmt::format("{}..{} ({})", row.matches.begin()->first,
                                                 row.matches.rbegin()->first, row.matches.size());
    table.add_row({markdown_code(row.terminal), row.first ? fmt::format("{}", *row.first) : "none",
                   row.from_on ? fmt::format("{}", *row.from_on) : "none",
                   row.first ? format_cell(row.worst.at(*row.first), NumberKind::kValue) : "n/a", tested});
  }
  return table.render();
}

std::string horizon_match_section(const ReportContext& c, const std::string& system,
                                  const std::vector<Group>& groups) {
  if (!c.in.suite) return {};
  std::string out;
  for (const auto& spec : c.in.suite->report.horizon_matches) {
    if (spec.system != system) continue;
    out += fmt::format("#### {} at N = {}\n\n", markdown_code(spec.terminal), spec.horizon);
    const HorizonMatch m = match_horizons(spec, groups);
    if (!m.reference_converged) {
      out += "The reference closed loop did not converge from every initial state: nothing to match.\n\n";
      continue;
    }
    out += fmt::format(
        "Reference: cost ratio at most {} over the {} initial states. A terminal matches at N when it "
        "converges from every initial state with a cost ratio no larger than the reference's at the same "
        "initial state; `from N on`: every larger tested horizon matches too.\n\n",
        format_cell(m.worst, NumberKind::kValue), m.ratio.size());
    out += horizon_match_table(m) + "\n";
  }
  if (out.empty()) return {};
  return "### Horizon needed to match a reference closed loop\n\n" + out;
}

std::string bound_table(const PerformanceBound& bound) {
  MarkdownTable table({{"N", Align::kRight},
                       {"alpha", Align::kRight},
                       {"bound V_inf/alpha", Align::kRight},
                       {"N > N_vbar (B)"},
                       {"N > N_vbar (A)"},
                       {"measured max ratio", Align::kRight},
                       {"converged", Align::kRight},
                       {"x0 with V_inf <= vbar", Align::kRight}});
  for (const auto& r : bound.rows) {
    table.add_row({fmt::format("{}", r.horizon), format_cell(r.alpha, NumberKind::kRatio),
                   r.alpha > 0.0 ? format_cell(1.0 / r.alpha, NumberKind::kRatio) : "none (alpha <= 0)",
                   r.applies_b ? "yes" : "no", r.applies_a ? "yes" : "no",
                   r.converged > 0 ? format_cell(r.worst_ratio, NumberKind::kValue) : "n/a",
                   fmt::format("{}/{}", r.converged, r.total), fmt::format("{}/{}", r.inside_vbar, r.total)});
  }
  return table.render();
}

std::string performance_bound_section(const ReportContext& c, const std::string& system,
                                      const std::vector<Group>& groups) {
  if (!c.in.certificates) return {};
  std::string out;
  for (const auto& g : groups) {
    if (g.rows.empty()) continue;
    const CertificateRecord* cert = c.in.certificate(system, g.terminal);
    if (cert == nullptr) continue;
    const auto bound = performance_bound(*cert, g);
    if (!bound) continue;
    out += fmt::format("#### {}\n\n", markdown_code(g.terminal));
    if (bound->rows.empty()) {
      out += fmt::format("alpha <= 0 at every tested horizon ({} tested), so the bound gives nothing.\n\n",
                         bound->tested);
      continue;
    }
    out += bound_table(*bound) + "\n";
    if (bound->skipped > 0)
      out += fmt::format("{} tested horizon{} with alpha <= 0 and N <= N_vbar not listed.\n\n",
                         bound->skipped, bound->skipped == 1 ? "" : "s");
  }
  if (out.empty()) return {};
  return "### Performance bound of the seed's Theorem 5\n\n"
         "alpha = c_V / (1 + c_e), c_V = 1 - c_N rho_gamma^(N - N_0) gamma (docs/theory.md §5.1; the seed "
         "prints "
         "the "
         "reciprocal). The theorem states closed-loop cost <= V_inf / alpha only for N > N_vbar and "
         "initial "
         "states with V_N(x0) <= vbar; the last column uses V_inf(x0) <= vbar as the available proxy.\n\n" +
         out;
}

std::vector<const ResultRecord*> failures_of(const ReportContext& c, const std::vector<Group>& groups) {
  std::vector<const ResultRecord*> failures;
  for (const auto& g : groups) {
    for (const ResultRecord* r : g.rows) {
      if (!is_converged(r)) failures.push_back(r);
    }
  }
  const auto key = [&](const ResultRecord* r) {
    return std::make_tuple(c.terminal_order.rank(r->terminal), r->terminal,
                           profile_order().rank(r->solver_profile), r->solver_profile, r->horizon,
                           r->x0_index, r->scenario_id);
  };
  std::sort(failures.begin(), failures.end(), [&](auto* a, auto* b) { return key(a) < key(b); });
  return failures;
}

std::string failures_section(const ReportContext& c, const std::vector<Group>& groups, bool with_profile) {
  std::string out = "### Failures\n\n";
  const std::vector<const ResultRecord*> failures = failures_of(c, groups);
  if (failures.empty()) {
    const bool any =
        std::any_of(groups.begin(), groups.end(), [](const Group& g) { return !g.rows.empty(); });
    return out + (any ? "None: every scenario converged.\n\n" : "No scenarios for this system.\n\n");
  }
  const bool with_backend = shows_backend(groups);
  std::vector<MarkdownColumn> columns{{"scenario"}, {"terminal"}};
  if (with_profile) columns.push_back({"solver profile"});
  if (with_backend) columns.push_back({"back end"});
  for (const auto& col :
       std::vector<MarkdownColumn>{{"N", Align::kRight}, {"x0", Align::kRight}, {"status"}, {"message"}}) {
    columns.push_back(col);
  }
  MarkdownTable table(columns);
  for (const ResultRecord* r : failures) {
    std::vector<std::string> row{markdown_code(r->scenario_id), markdown_code(r->terminal)};
    if (with_profile) row.push_back(code_or_na(r->solver_profile));
    if (with_backend) row.push_back(code_or_na(r->backend));
    row.push_back(fmt::format("{}", r->horizon));
    row.push_back(fmt::format("{}", r->x0_index));
    row.push_back(markdown_code(to_string(r->status)));
    row.push_back(markdown_escape(r->message));
    table.add_row(std::move(row));
  }
  return out +
         fmt::format("{} scenario{} did not converge:\n\n", failures.size(),
                     failures.size() == 1 ? "" : "s") +
         table.render() + "\n";
}

}  // namespace

std::string system_section(ReportContext& c, const std::string& system) {
  const std::vector<Group> groups = groups_of(c.in, c.terminal_order, system);
  std::set<int> horizons;
  std::set<std::string> profiles;
  for (const auto& g : groups) {
    for (const ResultRecord* r : g.rows) horizons.insert(r->horizon);
    if (!g.rows.empty()) profiles.insert(g.profile);
  }
  const bool with_profile = profiles.size() > 1;
  const std::optional<int> n_star = comparison_horizon(groups, horizons);
  std::string out = fmt::format("## System {}\n\n", markdown_code(system));
  out += strategies_table(c, system, groups, with_profile, n_star);
  out += ratio_by_horizon_section(groups, horizons, with_profile);
  out += horizon_match_section(c, system, groups);
  out += performance_bound_section(c, system, groups);
  out += certificates_section(c, system, groups);
  out += quadratic_parts_section(c, system, groups);
  out += failures_section(c, groups, with_profile);
  out += plots_section(c, system, groups, horizons, n_star, with_profile);
  out += figures_section(c, system, groups);
  return out;
}

}  // namespace tcbench::detail
