#pragma once
/// \file report/report_inputs.hpp
/// What a report is made from: the tables and records of a sweep's output directory. A sweep hands
/// them over in memory (SweepSummary::report), each as its file holds it; read_report_inputs reads them
/// from a directory whose files are the input (merged shards, an earlier run's directory). Both
/// give this one structure, so the report has one input and one way of rendering it.

#include <optional>
#include <string>
#include <vector>

#include "tcbench/io/csv.hpp"
#include "tcbench/io/results_schema.hpp"
#include "tcbench/report/environment.hpp"
#include "tcbench/suite/suite.hpp"
#include "tcbench/sweep/shard_record.hpp"

namespace tcbench {

/// The files of an output directory the report reads; an optional one is nullopt when it is absent.
struct ReportInputs {
  std::vector<ResultRecord> results;  ///< results.csv (required)
  /// suite.toml as parsed (the copy a sweep keeps), and its text; `suite_problem` says why it could
  /// not be parsed (the text is still echoed).
  std::optional<SuiteSpec> suite;
  std::optional<std::string> suite_text;
  std::string suite_problem;
  std::optional<std::vector<HorizonRecord>> horizon_records;   ///< horizons.csv
  std::optional<std::vector<CertificateRecord>> certificates;  ///< certificates.csv
  std::optional<CsvTable> quadratic_parts;                     ///< quadratic_parts.csv
  std::optional<std::string> notes_text;                       ///< notes.md
  std::optional<Environment> environment;                      ///< environment.json
  std::optional<ShardRecord> shard;  ///< shard.json: which shards of the suite results.csv holds
  std::string shard_problem;         ///< why shard.json could not be read (the results still count)

  /// Labels in suite order (empty without a suite).
  [[nodiscard]] std::vector<std::string> system_labels() const;
  [[nodiscard]] std::vector<std::string> terminal_labels() const;
  /// The certificate of (system, terminal), or nullptr.
  [[nodiscard]] const CertificateRecord* certificate(const std::string& system,
                                                     const std::string& terminal) const;
};

/// Reads the inputs of the output directory DIR. Throws tcbench::Error for a missing or malformed
/// results.csv, a malformed optional table or environment.json, or a missing required column, naming
/// FILE:LINE; a suite.toml that does not parse, or a shard.json that cannot be read, is only noted
/// (suite_problem, shard_problem).
ReportInputs read_report_inputs(const std::string& dir);

}  // namespace tcbench
