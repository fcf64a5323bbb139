#pragma once
// What the report is built from and what it collects while it renders: the inputs read from an
// output directory (report_inputs.cpp), and the plots and notes the sections produce. Private.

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

/// The files of an output directory the report reads.
struct ReportInputs {
  std::vector<ResultRecord> results;
  /// DIR/suite.toml as parsed (the copy a sweep keeps), and its text; `suite_problem` says why
  /// it could not be parsed (the text is still echoed).
  std::optional<SuiteSpec> suite;
  std::optional<std::string> suite_text;
  std::string suite_problem;
  std::vector<HorizonRecord> horizon_records;     ///< horizons.csv
  std::map<HorizonKey, HorizonSummary> horizons;  ///< its "converges" rows per terminal and profile
  std::optional<std::vector<CertificateRecord>> certificates;
  std::optional<CsvTable> quadratic_parts;
  std::optional<std::string> notes_text;
  std::optional<Environment> environment;
  std::optional<ShardRecord> shard;  ///< shard.json: which shards of the suite results.csv holds

  /// Labels in suite order (empty without a suite).
  [[nodiscard]] std::vector<std::string> system_labels() const;
  [[nodiscard]] std::vector<std::string> terminal_labels() const;
  /// The summary of (system, terminal, profile), or nullptr.
  [[nodiscard]] const HorizonSummary* horizon(const std::string& system, const std::string& terminal,
                                              const std::string& profile) const;
  /// The certificate of (system, terminal), or nullptr.
  [[nodiscard]] const CertificateRecord* certificate(const std::string& system,
                                                     const std::string& terminal) const;
};

class ReportContext {
 public:
  ReportContext(std::string dir, const ReportOptions& options);

  std::filesystem::path dir;
  const ReportOptions& options;
  ReportInputs in;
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

/// Reads every input of DIR into c.in, noting what is missing.
void load_report_inputs(ReportContext& c);

}  // namespace tcbench::detail
