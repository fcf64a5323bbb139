#pragma once
// results.csv of an output directory while a sweep writes it: appended row by row from any thread,
// each row on disk before the next one starts; the ids already there for --resume, and the rows it
// removes to run them again; the final order.

#include <cstdio>
#include <mutex>
#include <set>
#include <string>
#include <vector>

#include "sweep/row_order.hpp"
#include "tcbench/io/results_schema.hpp"
#include "tcbench/suite/scenario.hpp"

namespace tcbench::detail {

class ResultsFile {
 public:
  /// Opens `path` for appending; a new or empty file gets `header` first. Throws tcbench::IoError.
  ResultsFile(const std::string& path, const std::vector<std::string>& header);
  ~ResultsFile();
  ResultsFile(const ResultsFile&) = delete;
  ResultsFile& operator=(const ResultsFile&) = delete;

  /// Thread-safe; the row is flushed and synced before this returns. Throws tcbench::IoError when it
  /// cannot be (then and for every later row: the rows before it stay intact, a partial one is what
  /// --resume drops).
  void append(const std::vector<std::string>& fields);

 private:
  std::FILE* file_ = nullptr;
  std::string path_;
  int failed_ = 0;  ///< errno of the first failed write, 0 while none failed
  std::mutex mutex_;
};

/// The rows already in `path`, for --resume, after checking that the file belongs to this suite
/// (same header, every row known to `order`). A last row cut off by a crash (no final line feed) was
/// never finished: it is dropped (dropped_partial_rows = 1), everything before it is kept. Throws,
/// touching nothing, when the file is malformed elsewhere, has another header or holds scenarios
/// the suite does not have.
std::vector<ResultRecord> resumable_rows(const std::string& path, const std::vector<std::string>& header,
                                         const RowOrder& order, std::size_t& dropped_partial_rows);

/// How many finished rows `path` holds on disk (complete lines after the header; 0 when it is missing
/// or unreadable): what a sweep stopped by a failing disk has saved for --resume.
std::size_t saved_rows(const std::string& path) noexcept;

/// Rewrites `path` without the rows whose scenario id is in `ids`, every other line byte for byte as
/// it was, in one rename (replace_file_text): whenever the process dies, `path` is either the old file
/// or the new one. Throws tcbench::IoError when it cannot be written (`path` is then untouched).
void remove_rows(const std::string& path, const std::set<std::string>& ids);

/// Rewrites `path` with its rows in the order of `order`, unknown rows last in file order.
void sort_results(const std::string& path, const RowOrder& order);

}  // namespace tcbench::detail
