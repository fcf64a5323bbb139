// The plots of a system (cost ratio, minimal horizons, trajectories), the [[report.trajectories]]
// figures and the curves.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "io/table_columns.hpp"
#include "report/report_sections.hpp"
#include "tcbench/error.hpp"
#include "tcbench/io/csv.hpp"
#include "tcbench/report/markdown.hpp"
#include "tcbench/systems/catalog.hpp"

namespace tcbench::detail {
namespace fs = std::filesystem;
namespace {

// The states plot and the inputs plot of `trajectories`, named PREFIX{states,inputs}SUFFIX.
std::string state_and_input_plots(ReportContext& c, const std::vector<LabeledTrajectory>& trajectories,
                                  const std::string& prefix, const std::string& suffix,
                                  const std::string& system, const std::string& where) {
  std::string out;
  // The boxes X and U of the system as the suite defines it, drawn into the panels.
  std::optional<Problem> problem;
  if (c.in.suite) {
    for (const auto& sys : c.in.suite->systems) {
      if (sys.label != system) continue;
      try {
        problem = make_problem(sys.name, sys.resolved_params);
      } catch (const Error& e) {
        c.note(fmt::format("{}: box bounds not drawn: {}", system, e.what()));
      }
    }
  }
  for (const auto part : {TrajectoryPart::kStates, TrajectoryPart::kInputs}) {
    const std::string what = part == TrajectoryPart::kStates ? "states" : "inputs";
    const std::string name = prefix + what + suffix;
    const std::string title = fmt::format("{}: closed-loop {}, {}", system, what, where);
    const Box* bounds = !problem                          ? nullptr
                        : part == TrajectoryPart::kStates ? &problem->system->state_box()
                                                          : &problem->system->input_box();
    try {
      out += c.plot(trajectory_figure(name, title, trajectories, part, bounds), title);
    } catch (const Error& e) {
      c.note(fmt::format("{} not plotted: {}", title, e.what()));
      out += c.failed_plot(plot_file_stem(name) + ".svg", title, e.what());
    }
  }
  return out;
}

std::string missing_list(const std::vector<std::string>& missing) {
  std::string list;
  for (const auto& m : missing) list += (list.empty() ? "" : ", ") + markdown_code(m);
  return list;
}

std::string cost_ratio_plot(ReportContext& c, const std::string& system, const std::vector<Group>& groups,
                            const std::set<int>& horizons, bool with_profile) {
  std::vector<Series> series;
  for (const auto& g : groups) {
    if (g.rows.empty()) continue;
    Series s;
    s.title = group_label(g, with_profile);
    bool subset = false;  // some plotted point is a median over fewer initial states than were run
    for (const int n : horizons) {
      std::vector<double> ratios;
      std::size_t run = 0;
      for (const ResultRecord* r : g.rows) {
        if (r->horizon != n) continue;
        ++run;
        if (r->status == ScenarioStatus::kConverged) ratios.push_back(r->cost_ratio);
      }
      subset = subset || (!ratios.empty() && ratios.size() < run);
      s.x.push_back(n);
      s.y.push_back(median(ratios));
    }
    if (subset) s.title += " *";
    series.push_back(std::move(s));
  }
  if (series.empty()) return {};
  return c.plot(cost_ratio_figure("cost-ratio_" + system, system, std::move(series)),
                fmt::format("{}: cost ratio against horizon", system)) +
         "Closed-loop cost / V_inf − 1 on a log axis, median over the converged initial states at each "
         "horizon; `*` in the legend: at some horizon the curve covers only a subset of the initial states "
         "(the table above says which).\n\n";
}

std::string min_horizon_plot(ReportContext& c, const std::string& system, const std::vector<Group>& groups) {
  std::vector<MinHorizonEntry> entries;
  std::set<std::string> seen;
  for (const auto& g : groups) {
    const HorizonSummary* h = c.in.horizon(system, g.terminal, g.profile);
    if (h == nullptr || !seen.insert(g.terminal).second) continue;
    entries.push_back({g.terminal, as_optional(h->theoretical), as_optional(h->empirical)});
  }
  if (entries.empty()) return {};
  return c.plot(min_horizon_figure("min-horizon_" + system, system, entries),
                fmt::format("{}: theoretical and empirical minimal horizons", system));
}

// The trajectory file of a scenario, read, or nothing (noted) when it is missing or unreadable.
std::optional<CsvTable> trajectory_of(ReportContext& c, const ResultRecord& r, const std::string& label,
                                      std::string* problems) {
  const fs::path file = c.dir / "trajectories" / (r.scenario_id + ".csv");
  if (!fs::exists(file)) return std::nullopt;
  try {
    return read_csv_file(file.string());
  } catch (const Error& e) {
    c.note(fmt::format("trajectory of {} not plotted: {}", label, e.what()));
    if (problems != nullptr) *problems += problems->empty() ? e.what() : std::string("; ") + e.what();
    return std::nullopt;
  }
}

// The first solver profile's closed loops of every terminal at N and x0 (the options' or the
// comparison horizon).
std::string trajectory_plots(ReportContext& c, const std::string& system, const std::vector<Group>& groups,
                             const std::set<int>& horizons, std::optional<int> n_star) {
  if (horizons.empty()) return {};
  const int n =
      c.options.trajectory_horizon > 0 ? c.options.trajectory_horizon : n_star.value_or(*horizons.rbegin());
  const std::size_t x0 = c.options.trajectory_x0_index;
  const std::string profile = first_profile(groups);
  std::vector<LabeledTrajectory> trajectories;
  std::vector<std::string> missing;
  std::string problems;
  for (const auto& g : groups) {
    if (g.rows.empty() || g.profile != profile) continue;
    const ResultRecord* chosen = nullptr;
    for (const ResultRecord* r : g.rows) {
      if (r->horizon == n && r->x0_index == x0 && (chosen == nullptr || r->scenario_id < chosen->scenario_id))
        chosen = r;
    }
    if (chosen == nullptr || !fs::exists(c.dir / "trajectories" / (chosen->scenario_id + ".csv"))) {
      missing.push_back(g.terminal);
      continue;
    }
    if (auto t = trajectory_of(c, *chosen, g.terminal, &problems))
      trajectories.push_back({g.terminal, std::move(*t)});
  }
  std::string out;
  const std::string where = fmt::format("N = {}, initial state {}", n, x0);
  if (!missing.empty()) {
    out += fmt::format("No trajectory file at {} for: {}.\n\n", where, missing_list(missing));
    c.note(fmt::format("{}: no trajectory file at {} for {} terminal(s).", system, where, missing.size()));
  }
  if (trajectories.empty()) {
    if (!problems.empty()) {
      out += c.failed_plot(plot_file_stem("states_" + system) + ".svg",
                           fmt::format("{}: closed-loop trajectories", system), problems);
    }
    return out;
  }
  return out + state_and_input_plots(c, trajectories, "", "_" + system, system, where);
}

}  // namespace

std::string plots_section(ReportContext& c, const std::string& system, const std::vector<Group>& groups,
                          const std::set<int>& horizons, std::optional<int> n_star, bool with_profile) {
  if (!c.options.plots) return {};
  std::string out = "### Plots\n\n";
  out += cost_ratio_plot(c, system, groups, horizons, with_profile);
  out += min_horizon_plot(c, system, groups);
  // A system with [[report.trajectories]] figures shows those instead of the default selection.
  const bool has_figures =
      c.in.suite &&
      std::any_of(c.in.suite->report.trajectories.begin(), c.in.suite->report.trajectories.end(),
                  [&](const TrajectoryFigureSpec& f) { return f.system == system; });
  if (!has_figures) out += trajectory_plots(c, system, groups, horizons, n_star);
  return out;
}

namespace {

// The closed loop a figure shows for `label`: at its horizon and x0, the first profile by name.
const ResultRecord* figure_row(const TrajectoryFigureSpec& f, const std::vector<Group>& groups,
                               const std::string& label) {
  const ResultRecord* chosen = nullptr;
  for (const auto& g : groups) {
    if (g.terminal != label) continue;
    for (const ResultRecord* r : g.rows) {
      if (r->horizon == f.horizon && r->x0_index == f.x0_index &&
          (chosen == nullptr || r->solver_profile < chosen->solver_profile))
        chosen = r;
    }
  }
  return chosen;
}

std::string figure(ReportContext& c, const TrajectoryFigureSpec& f, const std::string& system,
                   const std::vector<Group>& groups) {
  const std::string where = fmt::format("N = {}, initial state {}", f.horizon, f.x0_index);
  std::string out = fmt::format("### Figure {}\n\n", markdown_code(f.label));
  if (!f.title.empty()) out += markdown_escape(f.title) + "\n\n";
  std::vector<LabeledTrajectory> trajectories;
  std::vector<std::string> missing;
  MarkdownTable table({{"terminal"}, {"status"}, {"cost ratio", Align::kRight}, {"scenario"}});
  for (const auto& label : f.terminals) {
    const ResultRecord* chosen = figure_row(f, groups, label);
    if (chosen == nullptr || !fs::exists(c.dir / "trajectories" / (chosen->scenario_id + ".csv"))) {
      missing.push_back(label);
      continue;
    }
    table.add_row({markdown_code(label), markdown_code(to_string(chosen->status)),
                   format_cell(as_optional(chosen->cost_ratio), NumberKind::kValue),
                   markdown_code(chosen->scenario_id)});
    if (auto t = trajectory_of(c, *chosen, label, nullptr)) trajectories.push_back({label, std::move(*t)});
  }
  if (table.rows() > 0) out += table.render() + "\n";
  if (!missing.empty()) {
    out += fmt::format("No trajectory file at {} for: {}.\n\n", where, missing_list(missing));
    c.note(fmt::format("figure {}: no trajectory file for {} terminal(s).", f.label, missing.size()));
  }
  if (trajectories.empty()) return out;
  return out + state_and_input_plots(c, trajectories, "figure-" + f.label + "_", "", system, where);
}

}  // namespace

std::string figures_section(ReportContext& c, const std::string& system, const std::vector<Group>& groups) {
  if (!c.in.suite) return {};
  std::string out;
  for (const auto& f : c.in.suite->report.trajectories) {
    if (f.system == system) out += figure(c, f, system, groups);
  }
  return out;
}

namespace {

// The points of a curve table: all of them when there are few, else the first, the last and every
// row where some series changes (the curves are step functions of integer horizons).
std::string curve_table(const CsvTable& t, const std::vector<std::vector<double>>& values) {
  constexpr std::size_t kAllRows = 20;
  std::vector<MarkdownColumn> columns;
  for (const auto& h : t.header) columns.push_back({markdown_code(h), Align::kRight});
  MarkdownTable table(columns);
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    bool show = t.rows.size() <= kAllRows || r == 0 || r + 1 == t.rows.size();
    for (std::size_t col = 1; !show && col < t.header.size(); ++col)
      show = t.rows[r][col] != t.rows[r - 1][col];
    if (!show) continue;
    std::vector<std::string> row;
    for (const double v : values[r]) row.push_back(format_cell(as_optional(v), NumberKind::kValue));
    table.add_row(std::move(row));
  }
  std::string out = table.render() + "\n";
  if (t.rows.size() > kAllRows) out += "Rows where a series changes, and the first and last row.\n\n";
  return out;
}

// Every field of a curve table as a number (empty: NaN).
std::vector<std::vector<double>> curve_values(const CsvTable& t) {
  std::vector<std::vector<double>> values(t.rows.size());
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    for (std::size_t col = 0; col < t.header.size(); ++col) {
      double v = kMissingNumber;
      parse_field(t.rows[r][col], {t.location(r), t.header[col]}, v);
      values[r].push_back(v);
    }
  }
  return values;
}

std::string curve(ReportContext& c, const fs::path& file) {
  const std::string stem = file.stem().string();
  std::string out = fmt::format("### {}\n\n", markdown_code(stem));
  try {
    const CsvTable t = read_csv_file(file.string());
    if (t.header.size() < 2)
      throw Error(fmt::format("{}:1: a curve table needs an x column and a y column", t.source));
    const auto values = curve_values(t);
    const std::vector<std::string> ys(t.header.begin() + 1, t.header.end());
    std::string list;
    for (const auto& y : ys) list += (list.empty() ? "" : ", ") + markdown_code(y);
    double lo = std::numeric_limits<double>::infinity();
    double hi = -lo;
    for (const auto& row : values) {
      if (std::isnan(row[0])) continue;
      lo = std::min(lo, row[0]);
      hi = std::max(hi, row[0]);
    }
    out += fmt::format("curves/{}.csv: {} point{}", stem, t.rows.size(), t.rows.size() == 1 ? "" : "s");
    if (lo <= hi) {
      out += fmt::format(", {} from {} to {}", markdown_code(t.header[0]),
                         format_cell(lo, NumberKind::kValue), format_cell(hi, NumberKind::kValue));
    }
    out += fmt::format("; series {}.\n\n", list);
    out += curve_table(t, values);
    out += c.plot(curve_figure("curve_" + stem, stem, t, t.header[0], ys), fmt::format("curve {}", stem));
  } catch (const Error& e) {
    c.note(fmt::format("curve {} not plotted: {}", stem, e.what()));
    out += fmt::format("Not plotted: {}\n\n", markdown_escape(e.what()));
    out += c.failed_plot(plot_file_stem("curve_" + stem) + ".svg", fmt::format("curve {}", stem), e.what());
  }
  return out;
}

}  // namespace

std::string curves_section(ReportContext& c) {
  const fs::path dir = c.dir / "curves";
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return {};
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    if (entry.is_regular_file(ec) && entry.path().extension() == ".csv") files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  if (files.empty()) return {};
  std::string out = "## Curves\n\n";
  for (const auto& file : files) out += curve(c, file);
  return out;
}

}  // namespace tcbench::detail
