#pragma once
/// \file report/plots.hpp
/// SVG plots rendered by gnuplot. A Figure (panels of x–y series) is written as a data file
/// DIR/plots/NAME.dat and a script DIR/plots/NAME.gp (both plain text, re-runnable by hand:
/// `cd DIR/plots && gnuplot NAME.gp`), then gnuplot renders DIR/plots/NAME.svg.
///
/// Nothing here throws for a missing or failing gnuplot: render() returns a PlotResult that says
/// whether the SVG was rendered, skipped (gnuplot not found, or nothing to plot) or failed (with
/// gnuplot's message). The figure builders below throw tcbench::Error only for malformed input
/// tables (a missing column, a field that is not a number), naming FILE:LINE.
///
/// The data file holds one block per plotted series (gnuplot `index`), every value printed with
/// round-trip precision; a NaN y is a gap in the line. Scripts use the `svg` terminal without
/// enhanced text (labels are printed literally) and contain no date, so the same figure gives the
/// same script and data file.

#include <optional>
#include <string>
#include <vector>

#include "tcbench/box.hpp"
#include "tcbench/io/csv.hpp"

namespace tcbench {

enum class PlotStyle { kLines, kLinesPoints, kPoints, kSteps };

/// One line of a panel. x and y have equal length; a NaN y (or x) leaves a gap.
struct Series {
  std::string title;
  std::vector<double> x;
  std::vector<double> y;
};

struct Panel {
  std::string title;
  std::string xlabel;
  std::string ylabel;
  bool log_y = false;
  PlotStyle style = PlotStyle::kLinesPoints;
  std::vector<Series> series;
  /// When non-empty, x is categorical: series use x = 0, 1, ... and the tics show these labels.
  std::vector<std::string> x_categories;
  bool key = true;  ///< show the legend
  /// Legend inside the top right corner, or below the panel (when the data fill the corners).
  enum class KeyPlace { kInside, kBelow } key_place = KeyPlace::kInside;
};

struct Figure {
  std::string name;   ///< file stem: plots/NAME.svg; characters outside [A-Za-z0-9_.-] become '_'
  std::string title;  ///< overall title (a single panel shows it instead of the panel's own title)
  std::vector<Panel> panels;
  int width = 800;         ///< SVG size in pixels
  int panel_height = 420;  ///< height of each panel (panels are stacked vertically)
};

enum class PlotStatus { kRendered, kSkipped, kFailed };

struct PlotResult {
  PlotStatus status = PlotStatus::kSkipped;
  std::string file;     ///< "NAME.svg", relative to the plots directory (set for every status)
  std::string message;  ///< why it was skipped or failed; gnuplot's warnings when rendered
};

/// The plot renderer. Construction checks once whether `program` can be run (`command -v PROGRAM`).
class Gnuplot {
 public:
  explicit Gnuplot(std::string program = "gnuplot");

  [[nodiscard]] bool available() const { return available_; }
  [[nodiscard]] const std::string& program() const { return program_; }

  /// Writes PLOTS_DIR/NAME.dat and NAME.gp (creating PLOTS_DIR) and, when gnuplot is available,
  /// runs it in PLOTS_DIR to produce NAME.svg. A figure without a single finite point is skipped
  /// ("no data") without writing anything.
  [[nodiscard]] PlotResult render(const Figure& figure, const std::string& plots_dir) const;

 private:
  std::string program_;
  bool available_ = false;
};

/// True when every finite y of the series is > 0 and max/min >= 100: a log axis reads better.
bool wants_log_scale(const std::vector<Series>& series);

/// The file stem `name` with characters outside [A-Za-z0-9_.-] replaced by '_' ("." and ".."
/// become "_" and "__").
std::string plot_file_stem(const std::string& name);

// --- Figures of the report -------------------------------------------------------------------

Figure cost_ratio_figure(const std::string& name, const std::string& system,
                         std::vector<Series> per_terminal);

struct MinHorizonEntry {
  std::string terminal;
  std::optional<double> theoretical;
  std::optional<double> empirical;
};

/// Theoretical against empirical minimal horizon, one category per terminal, points on a log axis.
Figure min_horizon_figure(const std::string& name, const std::string& system,
                          const std::vector<MinHorizonEntry>& entries);

/// A closed loop read from trajectories/<scenario_id>.csv (columns k, x1..xn, u1..um, stage_cost),
/// with the legend label of its line.
struct LabeledTrajectory {
  std::string label;
  CsvTable table;
};

enum class TrajectoryPart { kStates, kInputs };

/// One panel per state (x1, x2, ...) or per input (u1, ...) against k, one line per trajectory
/// (inputs drawn as steps, zero-order hold: u(k) is held until k+1, also for the last input before
/// the row of the final state, whose u fields are empty). Columns are recognised by name: `k`, then `x<i>` or
/// `u<i>` ordered by i. With `bounds` (the system's X or U), each panel also draws its component's
/// finite bounds as horizontal lines (the series `bounds`) over the plotted steps. Throws Error when a table
/// lacks `k` or holds a non-number.
Figure trajectory_figure(const std::string& name, const std::string& title,
                         const std::vector<LabeledTrajectory>& trajectories, TrajectoryPart part,
                         const Box* bounds = nullptr);

/// A generic x–y plot of columns of one table (e.g. the seed's Fig. 1: N_vbar against c, one series
/// per reading). Empty fields are gaps. Log y axis when wants_log_scale. Throws Error for a missing
/// column or a non-number.
Figure curve_figure(const std::string& name, const std::string& title, const CsvTable& table,
                    const std::string& x_column, const std::vector<std::string>& y_columns);

}  // namespace tcbench
