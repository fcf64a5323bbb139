#include "sweep/results_file.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <filesystem>

#include "io/stored_record.hpp"
#include "tcbench/error.hpp"
#include "tcbench/io/csv.hpp"
#include "tcbench/io/file_text.hpp"
#include "tcbench/io/io_error.hpp"
#include "tcbench/io/results_schema.hpp"

namespace tcbench::detail {
namespace fs = std::filesystem;

ResultsFile::ResultsFile(const std::string& path, const std::vector<std::string>& header,
                         std::vector<StoredRow> kept)
    : rows_(std::move(kept)) {
  const bool fresh = !fs::exists(path) || fs::file_size(path) == 0;
  file_ = std::fopen(path.c_str(), "a");
  if (file_ == nullptr) throw IoError(path, "cannot open for writing", errno);
  path_ = path;
  header_ = header;
  if (fresh) append(header);
}

ResultsFile::~ResultsFile() {
  if (file_ != nullptr) std::fclose(file_);
}

void ResultsFile::append(const std::vector<std::string>& fields) {
  const std::lock_guard<std::mutex> lock(mutex_);
  write_line(csv_line(fields));
}

void ResultsFile::append(const ResultRecord& row, int max_nx) {
  std::vector<std::string> fields = result_fields(row, max_nx);
  const std::lock_guard<std::mutex> lock(mutex_);
  write_line(csv_line(fields));
  // As the file holds it, not read back: the record in memory is the one a reader of the file gets.
  rows_.push_back({std::move(fields), stored_result(row, max_nx)});
}

void ResultsFile::write_line(const std::string& line) {
  // After a failed write stdio may still hold part of a row; another row behind it would be garbled.
  if (failed_ != 0) throw IoError(path_, "cannot write file", failed_);
  // On disk before the next scenario starts: a crash or kill loses at most the rows in flight. Every
  // step is checked: a full disk may show at the write, the flush or only the sync.
  if (std::fputs(line.c_str(), file_) < 0 || std::fflush(file_) != 0 || ::fsync(::fileno(file_)) != 0) {
    failed_ = errno;
    throw IoError(path_, "cannot write file", failed_);
  }
}

std::vector<ResultRecord> ResultsFile::records() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  std::vector<ResultRecord> out;
  out.reserve(rows_.size());
  for (const auto& r : rows_) out.push_back(r.record);
  return out;
}

void ResultsFile::sort(const RowOrder& order) {
  const std::lock_guard<std::mutex> lock(mutex_);
  std::stable_sort(rows_.begin(), rows_.end(), [&](const StoredRow& a, const StoredRow& b) {
    return order.rank(a.record) < order.rank(b.record);
  });
  std::string text = csv_line(header_);
  for (const auto& r : rows_) text += csv_line(r.fields);
  replace_file_text(path_, text);
}

namespace {

// The length of `text` up to its last complete line (0 when not even one line is complete).
std::size_t complete_lines(const std::string& text) {
  if (text.empty() || text.back() == '\n') return text.size();
  const auto last_lf = text.rfind('\n');
  return last_lf == std::string::npos ? 0 : last_lf + 1;
}

void check_rows(const CsvTable& t, const std::vector<ResultRecord>& rows, const RowOrder& order) {
  for (std::size_t r = 0; r < rows.size(); ++r) {
    if (!order.knows(rows[r])) {
      throw Error(
          fmt::format("{}: scenario {} is not in this suite (the suite changed or the directory "
                      "belongs to another one); choose another --out",
                      t.location(r), rows[r].scenario_id));
    }
  }
}

}  // namespace

std::vector<StoredRow> resumable_rows(const std::string& path, const std::vector<std::string>& header,
                                      const RowOrder& order, std::size_t& dropped_partial_rows) {
  if (!fs::exists(path)) return {};
  const auto text = read_file_text(path);
  if (!text) throw Error(fmt::format("{}: cannot read file", path));
  const std::size_t keep = complete_lines(*text);
  if (keep == 0) {  // not even a complete header: start afresh
    if (!text->empty()) {
      dropped_partial_rows = 1;
      fs::resize_file(path, 0);
    }
    return {};
  }
  const CsvTable t = read_csv_string(std::string_view(*text).substr(0, keep), path);
  if (t.header != header) {
    throw Error(
        fmt::format("{}: its columns differ from this suite's results (written by another suite or "
                    "tcbench version?); choose another --out",
                    path));
  }
  std::vector<ResultRecord> records = read_result_records(t);
  check_rows(t, records, order);
  if (keep < text->size()) {
    dropped_partial_rows = 1;
    fs::resize_file(path, keep);
  }
  std::vector<StoredRow> rows;
  for (std::size_t r = 0; r < records.size(); ++r) rows.push_back({t.rows[r], std::move(records[r])});
  return rows;
}

std::size_t saved_rows(const std::string& path) noexcept {
  try {
    const auto text = read_file_text(path);
    if (!text) return 0;
    return read_csv_string(std::string_view(*text).substr(0, complete_lines(*text)), path).rows.size();
  } catch (const std::exception&) {
    return 0;  // malformed (or out of memory): nothing we could vouch for
  }
}

void remove_rows(const std::string& path, const std::set<std::string>& ids) {
  const auto text = read_file_text(path);
  if (!text) throw Error(fmt::format("{}: cannot read file", path));
  const CsvTable t = read_csv_string(*text, path);
  const std::size_t id = t.require_column(kScenarioIdColumn);
  // Cut the text itself rather than write the parsed fields again: what stays is the very bytes.
  std::vector<std::size_t> line_start{0};  // offset of line L (1-based) at line_start[L - 1]
  for (std::size_t i = 0; i < text->size(); ++i) {
    if ((*text)[i] == '\n') line_start.push_back(i + 1);
  }
  const auto row_start = [&](std::size_t r) {
    return r < t.rows.size() ? line_start[t.row_lines[r] - 1] : text->size();
  };
  std::string kept = text->substr(0, row_start(0));  // the header (and a byte-order mark)
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    if (!ids.contains(t.rows[r][id])) kept.append(*text, row_start(r), row_start(r + 1) - row_start(r));
  }
  replace_file_text(path, kept);
}

}  // namespace tcbench::detail
