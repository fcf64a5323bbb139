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

// The OCP back end of a row, shown where some row of the system was not solved by the default one.
bool shows_backend(const std::vector<Group>& groups) {
  for (const auto& g : groups) {
    for (const ResultRecord* r : g.rows) {
      if (!r->backend.empty() && r->backend != to_string(kDefaultOcpBackend)) return true;
    }
  }
  return false;
}

std::vector<MarkdownColumn> strategy_columns(bool with_profile, bool with_backend,
                                             const std::optional<Comparison>& cmp) {
  std::vector<MarkdownColumn> columns{{"terminal"}, {"strategy"}};
  if (with_profile) columns.push_back({"solver profile"});
  if (with_backend) columns.push_back({"back end"});
  const std::string ratio_header = cmp ? fmt::format("cost ratio (N = {})", cmp->horizon) : "cost ratio";
  const std::string converged_header = cmp ? fmt::format("converged (N = {})", cmp->horizon) : "converged";
  for (const auto& col : std::vector<MarkdownColumn>{{"theoretical N", Align::kRight},
                                                     {"bound"},
                                                     {"empirical N", Align::kRight},
                                                     {"conservatism", Align::kRight},
                                                     {ratio_header, Align::kRight},
                                                     {converged_header, Align::kRight},
                                                     {"solve median (ms)", Align::kRight, kTimeWidth},
                                                     {"solve p95 (ms)", Align::kRight, kTimeWidth}}) {
    columns.push_back(col);
  }
  return columns;
}

// The cost-ratio cell: the median over the compared initial states, "(k/n)" when they are a subset.
std::string compared_ratio_cell(const Group& g, const Comparison& cmp) {
  std::vector<double> ratios;
  std::size_t tested = 0, converged = 0;
  for (const ResultRecord* r : g.rows) {
    if (r->horizon != cmp.horizon) continue;
    ++tested;
    if (!is_converged(r)) continue;
    ++converged;
    if (cmp.initial_states.count(r->x0_index) > 0) ratios.push_back(r->cost_ratio);
  }
  if (tested == 0) return "not run";
  if (converged == 0) return fmt::format("none of {}", tested);
  std::string cell = format_cell(as_optional(median(ratios)), NumberKind::kRatio);
  if (ratios.size() < tested) cell += fmt::format(" ({}/{})", ratios.size(), tested);
  return cell;
}

std::vector<std::string> strategy_row(const Group& g, const HorizonSummary* h, const BoundLegend& bounds,
                                      bool with_profile, bool with_backend,
                                      const std::optional<Comparison>& cmp) {
  std::vector<std::string> row{markdown_code(g.terminal), code_or_na(g.strategy)};
  if (with_profile) row.push_back(code_or_na(g.profile));
  if (with_backend)
    row.push_back(g.rows.empty() ? std::string(kNotAvailable) : code_or_na(g.rows[0]->backend));
  row.push_back(format_cell(h ? as_optional(h->theoretical) : std::nullopt, NumberKind::kInteger));
  const auto key = bounds.cell.find(g.terminal);
  row.push_back(key == bounds.cell.end() ? std::string(kNotAvailable) : key->second);
  row.push_back(h && !h->cell.empty() ? h->cell : "n/a");
  row.push_back(format_cell(h ? as_optional(h->conservatism) : std::nullopt, NumberKind::kRatio));
  row.push_back(cmp && !g.rows.empty() ? compared_ratio_cell(g, *cmp) : "n/a");
  std::vector<double> medians, p95s;
  std::size_t converged = 0, total = 0;
  for (const ResultRecord* r : g.rows) {
    medians.push_back(r->solve_time_median_s * 1e3);
    p95s.push_back(r->solve_time_p95_s * 1e3);
    if (cmp && r->horizon != cmp->horizon) continue;
    ++total;
    converged += is_converged(r) ? 1 : 0;
  }
  row.push_back(fmt::format("{}/{}", converged, total));
  row.push_back(format_cell(as_optional(median(medians)), NumberKind::kTime));
  row.push_back(format_cell(as_optional(median(p95s)), NumberKind::kTime));
  return row;
}

std::string empirical_n_note(const ReportContext& c, const std::string& system,
                             const std::vector<Group>& groups) {
  bool searched = false, non_monotone = false, steps_limited = false, model_not_finite = false;
  for (const auto& g : groups) {
    const HorizonSummary* h = c.in.horizon(system, g.terminal, g.profile);
    if (h == nullptr) continue;
    searched = searched || h->method == "search";
    non_monotone = non_monotone || h->non_monotone > 0;
    steps_limited = steps_limited || h->steps_limited > 0;
    model_not_finite = model_not_finite || h->model_not_finite;
  }
  std::string out = searched
                        ? "Empirical N: the largest over the initial states of the smallest N that the "
                          "minimal-horizon search found converging (horizons.csv); "
                        : "Empirical N: the largest over the initial states of the smallest tested N from "
                          "which every larger tested N converges; ";
  out +=
      "`≤ N`: the smallest tested horizon already converges, so the minimum may lie below; `> N`: some "
      "initial state did not converge at any horizon up to N";
  if (non_monotone) out += "; `†`: from some initial state a larger horizon failed again (not monotone in N)";
  out += steps_and_model_notes(steps_limited, model_not_finite);
  return out + ". Conservatism: theoretical / empirical. ";
}

std::string strategies_table(const ReportContext& c, const std::string& system,
                             const std::vector<Group>& groups, bool with_profile,
                             const std::optional<Comparison>& cmp) {
  const bool with_backend = shows_backend(groups);
  MarkdownTable table(strategy_columns(with_profile, with_backend, cmp));
  const BoundLegend bounds = bound_legend(c, system, groups);
  for (const auto& g : groups)
    table.add_row(strategy_row(g, c.in.horizon(system, g.terminal, g.profile), bounds, with_profile,
                               with_backend, cmp));
  std::string out = "### Strategies\n\n" + table.render() + "\n";
  if (cmp && cmp->everything_converged) {
    out += fmt::format(
        "Cost ratio: median over initial states of closed-loop cost / V_inf at N = {}, the largest tested "
        "horizon at which every terminal converged from every initial state. ",
        cmp->horizon);
  } else if (cmp) {
    out += fmt::format(
        "Cost ratio at N = {}: no tested horizon has every terminal converging from every initial state, so "
        "the ratios are medians over the {} initial state{} from which every terminal that converged at all "
        "at N = {} converged (`(k/n)`: k of the n initial states tested); `none of n`: the terminal "
        "converged from none. ",
        cmp->horizon, cmp->initial_states.size(), cmp->initial_states.size() == 1 ? "" : "s", cmp->horizon);
  } else {
    out +=
        "Cost ratio: not compared, because no tested horizon has a converged initial state common to the "
        "terminals (see the table below for the ratio at each horizon). ";
  }
  return out + empirical_n_note(c, system, groups) + bounds.text +
         "Solve times: median over the terminal's grid scenarios of each scenario's per-step median and "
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

// The searches' answer to a horizon match: per terminal, the smallest N that is at least as good as
// the reference from every initial state.
std::string searched_match_table(const ReportContext& c, const std::string& system,
                                 const HorizonMatchSpec& spec, const std::vector<Group>& groups) {
  const auto summaries = summarize_horizons(c.in.horizon_rows(),
                                            fmt::format("matches {} at N = {}", spec.terminal, spec.horizon));
  MarkdownTable table(
      {{"terminal"}, {"smallest N (search)", Align::kRight}, {"closed loops", Align::kRight}});
  const std::string profile = first_profile(groups);
  std::size_t rows = 0;
  bool steps_limited = false, model_not_finite = false;
  for (const auto& label : spec.terminals) {
    const auto it = summaries.find({system, label, profile});
    if (it == summaries.end()) continue;
    table.add_row({markdown_code(label), it->second.cell, fmt::format("{}", it->second.closed_loops)});
    steps_limited = steps_limited || it->second.steps_limited > 0;
    model_not_finite = model_not_finite || it->second.model_not_finite;
    ++rows;
  }
  if (rows == 0) return {};
  return "Searched: the smallest N from which the terminal converges with a cost ratio no larger than the "
         "reference's from every initial state (the largest over the initial states of each one's smallest "
         "N; `> N`: not reached up to N; `†`: not monotone in N" +
         steps_and_model_notes(steps_limited, model_not_finite) + ").\n\n" + table.render() + "\n";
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
    out += searched_match_table(c, system, spec, groups);
    out += "On the grid:\n\n" + horizon_match_table(m) + "\n";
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

// What the searches' failed closed loops amount to (they are part of how a search works: each
// failure below the found N is what makes it the minimum).
std::string search_failures_line(const std::vector<Group>& groups) {
  std::size_t failed = 0, total = 0;
  for (const auto& g : groups) {
    for (const ResultRecord* r : g.search_rows) {
      ++total;
      failed += is_converged(r) ? 0 : 1;
    }
  }
  if (total == 0) return {};
  return fmt::format(
      "The minimal-horizon searches ran {} further closed loop{}, {} of which did not converge (rows with "
      "origin `search` in results.csv, each with its message).\n\n",
      total, total == 1 ? "" : "s", failed);
}

std::string failures_section(const ReportContext& c, const std::vector<Group>& groups, bool with_profile) {
  std::string out = "### Failures\n\n";
  const std::vector<const ResultRecord*> failures = failures_of(c, groups);
  if (failures.empty()) {
    const bool any =
        std::any_of(groups.begin(), groups.end(), [](const Group& g) { return !g.rows.empty(); });
    return out +
           (any ? "None: every grid scenario converged.\n\n" : "No grid scenarios for this system.\n\n") +
           search_failures_line(groups);
  }
  const bool with_backend = shows_backend(groups);
  std::vector<MarkdownColumn> columns{{"scenario"}, {"terminal"}};
  if (with_profile) columns.push_back({"solver profile"});
  if (with_backend) columns.push_back({"back end"});
  for (const auto& col : std::vector<MarkdownColumn>{{"N", Align::kRight},
                                                     {"x0", Align::kRight},
                                                     {"status"},
                                                     {"steps run", Align::kRight},
                                                     {"message"}}) {
    columns.push_back(col);
  }
  MarkdownTable table(columns);
  for (const ResultRecord* r : failures) {
    std::vector<std::string> row{markdown_code(r->scenario_id), markdown_code(r->terminal)};
    if (with_profile) row.push_back(code_or_na(r->solver_profile));
    if (with_backend) row.push_back(code_or_na(r->backend));
    row.push_back(fmt::format("{}", r->horizon));
    row.push_back(fmt::format("{}", r->x0_index));
    // A slow loop is told apart in its status cell: it would converge with more steps.
    row.push_back(markdown_code(to_string(r->status)) +
                  (r->slow ? fmt::format(", slow (about {} more steps)", r->more_steps.value_or(0)) : ""));
    row.push_back(fmt::format("{}/{}", r->steps_run, r->steps));
    row.push_back(markdown_escape(r->message));
    table.add_row(std::move(row));
  }
  return out +
         fmt::format("{} grid scenario{} did not converge:\n\n", failures.size(),
                     failures.size() == 1 ? "" : "s") +
         table.render() + "\n" + search_failures_line(groups);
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
  const std::optional<Comparison> cmp = comparison_horizon(groups, horizons);
  const std::optional<int> n_star = cmp ? std::optional<int>(cmp->horizon) : std::nullopt;
  std::string out = fmt::format("## System {}\n\n", markdown_code(system));
  out += strategies_table(c, system, groups, with_profile, cmp);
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
