#pragma once
/// \file compare/directory_comparison.hpp
/// `tcbench compare DIR_A DIR_B` on two output directories (docs/metrics.md): do they hold the same
/// results, e.g. merged shards and one unsharded run? Compared are results.csv (as
/// compare/results_comparison.hpp does; its timings are reported but never fail, since the two ran on
/// other cores or machines), horizons.csv (rows paired by system, terminal, solver_profile, x0_index,
/// goal and method) and certificates.csv (paired by system and terminal), every column whose name does
/// not end in `_s` (the timings: the offline times, and constants that are times) under the
/// tolerances of fields_agree. In certificates.csv a constant column that one file lacks is empty
/// there (a file lists only the constants of the certificates it holds); in the other two files a
/// column of one file only is a difference. A file in one directory only is a difference; in
/// neither, there is nothing to compare.

#include <cstddef>
#include <string>
#include <vector>

#include "compare/compare_settings.hpp"
#include "compare/results_comparison.hpp"

namespace tcbench {

/// One side file of the two directories.
struct TableComparison {
  std::string file;  ///< "horizons.csv", "certificates.csv"
  std::vector<std::string> key_columns;
  std::size_t rows_compared = 0;     ///< keys present in both files
  std::size_t columns_compared = 0;  ///< non-timing columns
  std::vector<ResultDifference> differences;
  /// Columns of today's schema of the file that only the new file has (not compared, not differences).
  std::vector<std::string> added_columns;
};

struct DirectoryComparison {
  ResultsComparison results;
  std::vector<TableComparison> tables;

  [[nodiscard]] std::size_t difference_count() const;
};

/// Throws Error when a directory has no results.csv, a file does not parse, lacks a pairing column or
/// repeats a key. `settings.gate_timings` is ignored (timings never fail).
DirectoryComparison compare_directories(const std::string& base, const std::string& candidate,
                                        CompareSettings settings);

/// Markdown: one verdict line, then per file its summary and differences (at most `max_differences`
/// listed per file) and, for results.csv, the timing table.
std::string render_directory_comparison(const DirectoryComparison& comparison,
                                        const CompareSettings& settings, std::size_t max_differences = 50);

}  // namespace tcbench
