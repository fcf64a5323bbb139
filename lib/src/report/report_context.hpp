#pragma once
// What the report is built from and what it collects while it renders: its inputs
// (tcbench/report/report_inputs.hpp, read or handed over), and the plots and notes the sections
// produce. Private.

#include <filesystem>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "report/report_horizons.hpp"
#include "tcbench/io/csv.hpp"
#include "tcbench/io/results_schema.hpp"
#include "tcbench/report/environment.hpp"
#include "tcbench/report/plots.hpp"
#include "tcbench/report/report.hpp"
#include "tcbench/report/report_inputs.hpp"
#include "tcbench/suite/suite.hpp"
#include "tcbench/sweep/shard_record.hpp"

namespace tcbench::detail {

using SystemTerminal = std::pair<std::string, std::string>;

// Names in the preferred order first (e.g. suite order), then the others by name.
class Order {
 public:
  explicit Order(std::vector<std::string> preferred) : preferred_(std::move(preferred)) {}
  void sort(std::vector<std::string>& names) const;
  [[nodiscard]] std::size_t rank(const std::string& name) const;

 private:
  std::vector<std::string> preferred_;
};

/// The order of solver profiles: "default" first, then by name.
const Order& profile_order();

/// The report's inputs with what the sections look up in them: the "converges" rows of horizons.csv
/// summarised per terminal and profile.
struct ReportData : ReportInputs {
  explicit ReportData(ReportInputs inputs);

  std::map<HorizonKey, HorizonSummary> horizons;

  /// horizons.csv's rows (none when it is absent).
  [[nodiscard]] const std::vector<HorizonRecord>& horizon_rows() const;
  /// The summary of (system, terminal, profile), or nullptr.
  [[nodiscard]] const HorizonSummary* horizon(const std::string& system, const std::string& terminal,
                                              const std::string& profile) const;
};

class ReportContext {
 public:
  /// Notes what `inputs` lack (an absent optional file, a suite copy that does not parse).
  ReportContext(std::string dir, const ReportOptions& options, ReportInputs inputs);

  std::filesystem::path dir;
  const ReportOptions& options;
  ReportData in;
  Order terminal_order{{}};
  std::vector<PlotResult> plots;
  std::vector<std::string> notes;

  void note(std::string text) { notes.push_back(std::move(text)); }
  /// Renders a figure (when plots are on) and returns the Markdown that shows it.
  std::string plot(const Figure& figure, const std::string& alt);
  /// A failed plot that never reached gnuplot (e.g. an unreadable input file).
  std::string failed_plot(const std::string& file, const std::string& alt, const std::string& message);
  [[nodiscard]] bool gnuplot_available() const { return gnuplot_.available(); }

 private:
  Gnuplot gnuplot_;
};

}  // namespace tcbench::detail
