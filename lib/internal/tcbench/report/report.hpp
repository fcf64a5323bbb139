#pragma once
/// \file report/report.hpp
/// The Markdown report of a sweep, made from what its output directory holds alone (so that
/// `tcbench merge` can rebuild it from merged shards): DIR/results.csv (required),
/// certificates.csv, horizons.csv, suite.toml, environment.json, trajectories/<scenario_id>.csv and
/// curves/*.csv (all optional). The tables come as ReportInputs (report/report_inputs.hpp): handed
/// over by the sweep that wrote them, or read from DIR. Writes DIR/report.md and
/// DIR/plots/*.{dat,gp,svg}. The sections and plots are described in docs/report.md.
///
/// Deterministic: the report depends on the contents of those files only, not on the row order of
/// the CSV files (systems and terminals follow suite.toml, then name order; rows are sorted), nor on
/// the directory's path. Timings appear only in columns or rows of their own (solve times,
/// offline times), so two reports of the same suite differ only there.
///
/// Errors: a missing or malformed results.csv, a malformed certificates.csv, horizons.csv,
/// environment.json, or a missing required column throws tcbench::Error naming FILE:LINE. An
/// unreadable trajectory or curve file only fails its plot (see ReportResult::plots). A missing or
/// failing gnuplot never throws: the plots are reported as skipped or failed, and the report says so.

#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "tcbench/report/plots.hpp"
#include "tcbench/report/report_inputs.hpp"

namespace tcbench {

struct ReportOptions {
  /// Render plots; when false nothing is written to DIR/plots/ and the report says plots are off.
  bool plots = true;
  /// The gnuplot program (a name looked up in PATH, or a path).
  std::string gnuplot = "gnuplot";
  /// Report title; empty: the suite's [suite] name from suite.toml, else the directory's name.
  std::string title;
  /// Horizon of the trajectory plots; 0: the system's comparison horizon (see docs/report.md), or
  /// its largest tested horizon when there is none.
  int trajectory_horizon = 0;
  /// Initial state (x0_index) of the trajectory plots.
  std::size_t trajectory_x0_index = 0;
};

struct ReportResult {
  std::string report_path;  ///< DIR/report.md
  std::size_t scenarios = 0;
  std::size_t failures = 0;  ///< rows of results.csv whose status is not `converged`
  /// (status, count) for every ScenarioStatus, in the order of kScenarioStatuses.
  std::vector<std::pair<std::string, std::size_t>> status_counts;
  /// Every plot the report refers to, in report order (empty when options.plots is false).
  std::vector<PlotResult> plots;
  /// What was missing or could not be used (an absent optional file, a trajectory not found, ...),
  /// one sentence each; the report states the same.
  std::vector<std::string> notes;
};

/// Reads DIR (read_report_inputs), writes DIR/report.md (replacing it) and the plots. See the file
/// comment for errors.
ReportResult write_report(const std::string& dir, const ReportOptions& options = {});

/// The same report from inputs already in memory (a sweep's SweepSummary::report) instead of DIR's
/// tables: DIR is where report.md and the plots go, and where the trajectory and curve files are read.
/// Given the inputs read_report_inputs(DIR) would read, it writes the same report.
ReportResult write_report(const std::string& dir, ReportInputs inputs, const ReportOptions& options = {});

}  // namespace tcbench
