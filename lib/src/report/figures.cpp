// The report's figures as data: cost ratio against horizon, minimal horizons, closed-loop
// trajectories, curves.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "tcbench/error.hpp"
#include "tcbench/report/plots.hpp"

namespace tcbench {
namespace {

// Index of a component column "x3" -> 3 for prefix 'x'; 0 when the name is not of that form.
int component_index(const std::string& name, char prefix) {
  if (name.size() < 2 || name[0] != prefix) return 0;
  int v = 0;
  for (std::size_t i = 1; i < name.size(); ++i) {
    if (name[i] < '0' || name[i] > '9' || v > 100000) return 0;
    v = v * 10 + (name[i] - '0');
  }
  return v;
}

double number_at(const CsvTable& t, std::size_t row, std::size_t column) {
  const std::string& field = t.rows[row][column];
  if (field.empty()) return std::numeric_limits<double>::quiet_NaN();
  const auto v = parse_number(field);
  if (!v)
    throw Error(fmt::format("{}: '{}' is not a number: '{}'", t.location(row), t.header[column], field));
  return *v;
}

Panel axes(std::string xlabel, std::string ylabel, PlotStyle style) {
  Panel p;
  p.xlabel = std::move(xlabel);
  p.ylabel = std::move(ylabel);
  p.style = style;
  return p;
}

Figure single_panel(std::string name, std::string title, Panel panel) {
  Figure f;
  f.name = std::move(name);
  f.title = std::move(title);
  f.panels.push_back(std::move(panel));
  return f;
}

}  // namespace

bool wants_log_scale(const std::vector<Series>& series) {
  double lo = std::numeric_limits<double>::infinity();
  double hi = 0.0;
  bool any = false;
  for (const auto& s : series) {
    const std::size_t n = std::min(s.x.size(), s.y.size());
    for (std::size_t i = 0; i < n; ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      if (s.y[i] <= 0.0) return false;
      any = true;
      lo = std::min(lo, s.y[i]);
      hi = std::max(hi, s.y[i]);
    }
  }
  return any && hi / lo >= 100.0;
}

Figure cost_ratio_figure(const std::string& name, const std::string& system,
                         std::vector<Series> per_terminal) {
  // Every strategy with a terminal cost sits within 1e-5..1e-2 of 1: on a linear axis of the ratio
  // they are one line. The excess ratio - 1 on a log axis shows the differences the tables report.
  Panel p = axes("horizon N", "closed-loop cost / V_inf - 1", PlotStyle::kLinesPoints);
  for (auto& s : per_terminal) {
    for (double& y : s.y) y = y - 1.0 > 0.0 ? y - 1.0 : std::numeric_limits<double>::quiet_NaN();
  }
  p.log_y = true;
  p.series = std::move(per_terminal);
  return single_panel(
      name, fmt::format("{}: cost ratio against horizon (median over initial states)", system), std::move(p));
}

Figure min_horizon_figure(const std::string& name, const std::string& system,
                          const std::vector<MinHorizonEntry>& entries) {
  Panel p = axes("terminal", "minimal horizon N", PlotStyle::kPoints);
  p.log_y = true;
  p.key_place = Panel::KeyPlace::kBelow;
  Series theoretical{"theoretical (certificate)", {}, {}};
  Series empirical{"empirical", {}, {}};
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const auto& e = entries[i];
    p.x_categories.push_back(e.terminal);
    const auto x = static_cast<double>(i);
    theoretical.x.push_back(x);
    theoretical.y.push_back(e.theoretical.value_or(nan));
    empirical.x.push_back(x);
    empirical.y.push_back(e.empirical.value_or(nan));
  }
  p.series = {std::move(theoretical), std::move(empirical)};
  return single_panel(name, fmt::format("{}: minimal horizons", system), std::move(p));
}

namespace {

// The finite bounds of component `i` (0-based) of `box` as one series: two horizontal segments over
// [k_first, k_last], a gap between them; empty when both bounds are infinite.
Series bound_series(const Box& box, int i, double k_first, double k_last) {
  Series s;
  s.title = "bounds";
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (const double b : {box.lower(i), box.upper(i)}) {
    if (!std::isfinite(b)) continue;
    if (!s.x.empty()) {
      s.x.push_back(k_last);
      s.y.push_back(nan);
    }
    s.x.insert(s.x.end(), {k_first, k_last});
    s.y.insert(s.y.end(), {b, b});
  }
  return s;
}

// The indices of the components (x1, x2, ... or u1, ...) present in any table, ascending.
std::vector<int> present_components(const std::vector<LabeledTrajectory>& trajectories, char prefix) {
  std::vector<int> components;
  for (const auto& t : trajectories) {
    (void)t.table.require_column("k");
    for (const auto& h : t.table.header) {
      const int i = component_index(h, prefix);
      if (i > 0 && std::find(components.begin(), components.end(), i) == components.end())
        components.push_back(i);
    }
  }
  std::sort(components.begin(), components.end());
  return components;
}

// One trajectory's `column` over k; NaN where the table lacks it.
Series trajectory_series(const LabeledTrajectory& t, const std::string& column, TrajectoryPart part) {
  Series s;
  s.title = t.label;
  const std::size_t k = t.table.require_column("k");
  const auto col = t.table.column(column);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (std::size_t r = 0; r < t.table.rows.size(); ++r) {
    const double kr = number_at(t.table, r, k);
    const double v = col ? number_at(t.table, r, *col) : nan;
    if (part == TrajectoryPart::kInputs && std::isnan(v) && !s.y.empty() && !std::isnan(s.y.back())) {
      // Hold the previous input until this k, then leave a gap.
      const double held = s.y.back();
      s.x.push_back(kr);
      s.y.push_back(held);
    }
    s.x.push_back(kr);
    s.y.push_back(v);
  }
  return s;
}

}  // namespace

Figure trajectory_figure(const std::string& name, const std::string& title,
                         const std::vector<LabeledTrajectory>& trajectories, TrajectoryPart part,
                         const Box* bounds) {
  const char prefix = part == TrajectoryPart::kStates ? 'x' : 'u';
  const std::vector<int> components = present_components(trajectories, prefix);
  Figure f;
  f.name = name;
  f.title = title;
  f.panel_height = components.size() > 2 ? 260 : 360;
  for (std::size_t c = 0; c < components.size(); ++c) {
    const std::string column = fmt::format("{}{}", prefix, components[c]);
    Panel p;
    p.title = column;
    p.xlabel = "k";
    p.ylabel = column;
    p.style = part == TrajectoryPart::kStates ? PlotStyle::kLines : PlotStyle::kSteps;
    p.key = c == 0;
    for (const auto& t : trajectories) p.series.push_back(trajectory_series(t, column, part));
    const int index = components[c] - 1;
    if (bounds != nullptr && index < bounds->dim()) {
      double k_first = std::numeric_limits<double>::infinity(), k_last = -k_first;
      for (const auto& series : p.series) {
        for (const double k : series.x) {
          k_first = std::min(k_first, k);
          k_last = std::max(k_last, k);
        }
      }
      Series b = bound_series(*bounds, index, k_first, k_last);
      if (!b.x.empty() && k_first <= k_last) p.series.push_back(std::move(b));
    }
    f.panels.push_back(std::move(p));
  }
  return f;
}

Figure curve_figure(const std::string& name, const std::string& title, const CsvTable& table,
                    const std::string& x_column, const std::vector<std::string>& y_columns) {
  const std::size_t xc = table.require_column(x_column);
  Panel p =
      axes(x_column, y_columns.size() == 1 ? y_columns.front() : std::string(), PlotStyle::kLinesPoints);
  for (const auto& y : y_columns) {
    const std::size_t yc = table.require_column(y);
    Series s;
    s.title = y;
    for (std::size_t r = 0; r < table.rows.size(); ++r) {
      s.x.push_back(number_at(table, r, xc));
      s.y.push_back(number_at(table, r, yc));
    }
    p.series.push_back(std::move(s));
  }
  p.log_y = wants_log_scale(p.series);
  return single_panel(name, title, std::move(p));
}

}  // namespace tcbench
