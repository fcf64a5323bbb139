// The gnuplot renderer: a Figure becomes NAME.dat (one block per series) and NAME.gp, which gnuplot
// turns into NAME.svg.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string_view>
#include <utility>

#include "io/process.hpp"
#include "tcbench/error.hpp"
#include "tcbench/io/file_text.hpp"
#include "tcbench/report/plots.hpp"

namespace tcbench {
namespace {

namespace fs = std::filesystem;

// A gnuplot single-quoted string (only '' is special inside); line breaks become spaces.
std::string gp_string(std::string_view s) {
  std::string out = "'";
  for (const char c : s) {
    if (c == '\'') {
      out += "''";
    } else if (c == '\n' || c == '\r') {
      out.push_back(' ');
    } else {
      out.push_back(c);
    }
  }
  out.push_back('\'');
  return out;
}

std::string gp_number(double v) { return fmt::format("{}", v); }

bool finite_point(double x, double y) { return std::isfinite(x) && std::isfinite(y); }

std::size_t finite_points(const Series& s) {
  std::size_t count = 0;
  const std::size_t n = std::min(s.x.size(), s.y.size());
  for (std::size_t i = 0; i < n; ++i) count += finite_point(s.x[i], s.y[i]) ? 1 : 0;
  return count;
}

const char* style_text(PlotStyle style) {
  switch (style) {
    case PlotStyle::kLines:
      return "lines";
    case PlotStyle::kLinesPoints:
      return "linespoints";
    case PlotStyle::kPoints:
      return "points";
    case PlotStyle::kSteps:
      return "steps";
  }
  return "lines";
}

std::string trimmed_message(const std::string& text) {
  std::string s = text;
  while (!s.empty() && (s.back() == '\n' || s.back() == '\r' || s.back() == ' ')) s.pop_back();
  constexpr std::size_t kMax = 600;
  if (s.size() > kMax) s = s.substr(0, kMax) + " ...";
  for (char& c : s) {
    if (c == '\n' || c == '\r') c = ' ';
  }
  return s;
}

struct PlotFiles {
  std::string data;    // NAME.dat
  std::string script;  // NAME.gp
};

// One series as a data block: NaN points become a single blank line (a gap in the line).
std::string series_block(const Series& s) {
  bool gap = true;  // no blank line at the start of a block or twice in a row
  const std::size_t n = std::min(s.x.size(), s.y.size());
  std::string body;
  for (std::size_t i = 0; i < n; ++i) {
    if (!finite_point(s.x[i], s.y[i])) {
      if (!gap) body += "\n";
      gap = true;
      continue;
    }
    body += fmt::format("{} {}\n", gp_number(s.x[i]), gp_number(s.y[i]));
    gap = false;
  }
  while (body.size() >= 2 && body[body.size() - 1] == '\n' && body[body.size() - 2] == '\n') body.pop_back();
  return body;
}

// The settings of one panel: title, labels, scales, key and x axis.
std::string panel_settings(const Figure& figure, const Panel& p) {
  std::string title = p.title;
  if (figure.panels.size() == 1 && !figure.title.empty()) title = figure.title;
  std::string script = fmt::format("set title {}\n", gp_string(title));
  // On a category axis the names say what the axis is, and a title there collides with rotated
  // tick labels and a key below: it is left out.
  script += p.x_categories.empty() ? fmt::format("set xlabel {}\n", gp_string(p.xlabel)) : "unset xlabel\n";
  script += fmt::format("set ylabel {}\n", gp_string(p.ylabel));
  script += p.log_y ? "set logscale y\n" : "unset logscale y\n";
  // A little room above and below, so that lines along the extremes do not hide in the border.
  // Axes end at the data (autoscale fix): gnuplot otherwise extends them to the next major tic, e.g.
  // to -50 for data that starts at -21.
  script += "set autoscale fix\n";
  script += p.x_categories.empty() ? "set offsets graph 0.02, graph 0.02, graph 0.05, graph 0.05\n"
                                   : "set offsets 0, 0, graph 0.05, graph 0.05\n";
  if (!p.key) {
    script += "unset key\n";
  } else if (p.key_place == Panel::KeyPlace::kBelow || !p.x_categories.empty()) {
    // Category names run long: the key goes beside the plot, never under the tick labels.
    script += p.x_categories.empty() ? "set key below horizontal box\n"
                                     : "set key outside right top vertical box\n";
  } else {
    script += "set key top right vertical box\n";
  }
  if (p.x_categories.empty()) return script + "set xtics autofreq\nset autoscale xfix\n";
  std::string tics;
  for (std::size_t i = 0; i < p.x_categories.size(); ++i) {
    if (i > 0) tics += ", ";
    tics += fmt::format("{} {}", gp_string(p.x_categories[i]), i);
  }
  // Rotated, so that neighbouring names (avi-seed2, avi-seed3, ...) do not run together.
  script += fmt::format("set xtics rotate by -35 left ({})\n", tics);
  return script +
         fmt::format("set xrange [-0.5:{}]\n", gp_number(static_cast<double>(p.x_categories.size()) - 0.5));
}

// The data blocks of a panel's non-empty series (numbered on from `block`) and its plot command.
std::string panel_plot(const Panel& p, const std::string& data_file, int& block, std::string& data) {
  std::vector<std::string> clauses;
  for (const auto& s : p.series) {
    if (finite_points(s) == 0) continue;
    if (block > 0) data += "\n\n";
    data += fmt::format("# series {}: {}\n", block, s.title) + series_block(s);
    clauses.push_back(fmt::format("{} index {} using 1:2 with {}{} title {}", data_file, block,
                                  style_text(p.style), p.style == PlotStyle::kPoints ? " pointsize 1.5" : "",
                                  gp_string(s.title)));
    ++block;
  }
  if (clauses.empty())
    return "set label 1 'no data' at graph 0.5,0.5 center\nplot [0:1] [0:1] NaN notitle\nunset label 1\n";
  std::string script = "plot ";
  for (std::size_t i = 0; i < clauses.size(); ++i) {
    script += clauses[i];
    script += i + 1 < clauses.size() ? ", \\\n     " : "\n";
  }
  return script;
}

PlotFiles plot_files(const Figure& figure, const std::string& stem, const std::string& svg) {
  PlotFiles f;
  f.data = fmt::format("# {} (tcbench report data; one block per series)\n", stem);
  const int panels = static_cast<int>(figure.panels.size());
  f.script = fmt::format("# tcbench report plot; render with: gnuplot {}.gp\n", stem);
  f.script += fmt::format("set terminal svg size {},{} noenhanced font 'sans,12' background rgb 'white'\n",
                          figure.width, std::max(1, panels) * figure.panel_height);
  f.script += fmt::format("set output {}\n", gp_string(svg));
  f.script += "set encoding utf8\nset grid\n";
  if (panels > 1)
    f.script += fmt::format("set multiplot layout {},1 title {}\n", panels, gp_string(figure.title));
  int block = 0;
  const std::string data_file = gp_string(stem + ".dat");
  for (const auto& p : figure.panels)
    f.script += panel_settings(figure, p) + panel_plot(p, data_file, block, f.data);
  if (panels > 1) f.script += "unset multiplot\n";
  f.script += "unset output\n";
  return f;
}

PlotResult run_gnuplot(const std::string& program, const std::string& plots_dir, const std::string& stem,
                       const std::string& svg_file) {
  const fs::path svg = fs::path(plots_dir) / svg_file;
  std::error_code ec;
  fs::remove(svg, ec);
  // The message is for a human: the first 64 KiB of gnuplot's output are plenty.
  const CommandResult run = run_command(
      fmt::format("cd {} && {} {}", shell_quote(plots_dir), shell_quote(program), shell_quote(stem + ".gp")),
      CapturedOutput::kStdoutAndStderr, 65536);
  if (run.exit_status != 0) {
    return {
        PlotStatus::kFailed, svg_file,
        fmt::format("{} exited with status {}: {}", program, run.exit_status, trimmed_message(run.output))};
  }
  if (!fs::is_regular_file(svg, ec) || fs::file_size(svg, ec) == 0) {
    return {PlotStatus::kFailed, svg_file,
            fmt::format("{} produced no {}: {}", program, svg_file, trimmed_message(run.output))};
  }
  return {PlotStatus::kRendered, svg_file, trimmed_message(run.output)};
}

}  // namespace

std::string plot_file_stem(const std::string& name) {
  std::string out = name;
  for (char& c : out) {
    const bool ok = (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' ||
                    c == '-' || c == '.';
    if (!ok) c = '_';
  }
  if (out.empty() || out == ".") return "_";
  if (out == "..") return "__";
  return out;
}

Gnuplot::Gnuplot(std::string program) : program_(std::move(program)) {
  if (program_.empty()) return;
  available_ = run_command("command -v " + shell_quote(program_), CapturedOutput::kStdout).succeeded();
}

PlotResult Gnuplot::render(const Figure& figure, const std::string& plots_dir) const {
  const std::string stem = plot_file_stem(figure.name);
  PlotResult result{PlotStatus::kSkipped, stem + ".svg", {}};
  std::size_t total = 0;
  for (const auto& p : figure.panels) {
    for (const auto& s : p.series) total += finite_points(s);
  }
  if (total == 0) {
    result.message = "no data to plot";
    return result;
  }
  const PlotFiles files = plot_files(figure, stem, result.file);
  const fs::path dir(plots_dir);
  try {
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (ec) throw Error(fmt::format("cannot create {}: {}", plots_dir, ec.message()));
    write_file_text(dir / (stem + ".dat"), files.data);
    write_file_text(dir / (stem + ".gp"), files.script);
  } catch (const Error& e) {
    return {PlotStatus::kFailed, result.file, e.what()};
  }
  if (!available_) {
    result.message = fmt::format("gnuplot not found ({})", program_.empty() ? "no program given" : program_);
    return result;
  }
  return run_gnuplot(program_, plots_dir, stem, result.file);
}

}  // namespace tcbench
