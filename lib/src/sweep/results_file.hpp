#pragma once
// results.csv of an output directory while a sweep writes it: appended row by row from any thread,
// each row on disk before the next one starts, and kept in memory as the file holds it (what the
// sweep hands on to horizons.csv and the report without reading the file back); the rows already
// there for --resume, and the rows it removes to run them again; the final order.

#include <cstdio>
#include <mutex>
#include <set>
#include <string>
#include <vector>

#include "sweep/row_order.hpp"
#include "tcbench/io/results_schema.hpp"
#include "tcbench/suite/scenario.hpp"

namespace tcbench::detail {

/// A row of results.csv: its fields as the file holds them, and the record they read back as.
struct StoredRow {
  std::vector<std::string> fields;
  ResultRecord record;
};

class ResultsFile {
 public:
  /// Opens `path` for appending; a new or empty file gets `header` first. `kept` are the rows the file
  /// holds already (--resume), kept before any appended one. Throws tcbench::IoError.
  ResultsFile(const std::string& path, const std::vector<std::string>& header,
              std::vector<StoredRow> kept = {});
  ~ResultsFile();
  ResultsFile(const ResultsFile&) = delete;
  ResultsFile& operator=(const ResultsFile&) = delete;

  /// Thread-safe; the row is flushed and synced before this returns. Throws tcbench::IoError when it
  /// cannot be (then and for every later row: the rows before it stay intact, a partial one is what
  /// --resume drops).
  void append(const std::vector<std::string>& fields);
  /// Appends `row` (result_fields(row, max_nx)) as above and, once it is on disk, keeps it as the
  /// file holds it (stored_result), in the file's order whatever appends at the same time.
  void append(const ResultRecord& row, int max_nx);
  /// The records kept, in file order: the file's rows when every row went in as `kept` or as a record.
  [[nodiscard]] std::vector<ResultRecord> records() const;
  /// Rewrites the file with the kept rows in the order of `order`, unknown rows last in file order,
  /// each row's fields as they were, in one rename (replace_file_text). Throws tcbench::IoError.
  void sort(const RowOrder& order);

 private:
  std::FILE* file_ = nullptr;
  std::string path_;
  std::vector<std::string> header_;
  int failed_ = 0;  ///< errno of the first failed write, 0 while none failed
  std::vector<StoredRow> rows_;
  void write_line(const std::string& line);  ///< with mutex_ held
  mutable std::mutex mutex_;
};

/// The rows already in `path`, for --resume, after checking that the file belongs to this suite
/// (same header, every row known to `order`). A last row cut off by a crash (no final line feed) was
/// never finished: it is dropped (dropped_partial_rows = 1), everything before it is kept. Throws,
/// touching nothing, when the file is malformed elsewhere, has another header or holds scenarios
/// the suite does not have.
std::vector<StoredRow> resumable_rows(const std::string& path, const std::vector<std::string>& header,
                                      const RowOrder& order, std::size_t& dropped_partial_rows);

/// How many finished rows `path` holds on disk (complete lines after the header; 0 when it is missing
/// or unreadable): what a sweep stopped by a failing disk has saved for --resume.
std::size_t saved_rows(const std::string& path) noexcept;

/// Rewrites `path` without the rows whose scenario id is in `ids`, every other line byte for byte as
/// it was, in one rename (replace_file_text): whenever the process dies, `path` is either the old file
/// or the new one. Throws tcbench::IoError when it cannot be written (`path` is then untouched).
void remove_rows(const std::string& path, const std::set<std::string>& ids);

}  // namespace tcbench::detail
