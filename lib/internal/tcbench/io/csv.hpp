#pragma once
/// \file io/csv.hpp
/// CSV files as docs/metrics.md specifies them: a header row, comma separated, RFC 4180 quoting
/// (fields containing `,`, `"`, CR or LF are quoted, quotes doubled), `.` as decimal separator,
/// numbers with round-trip precision, an empty field meaning "not available".
///
/// Reading. read_csv_string() accepts exactly RFC 4180 with these tolerances: records may end in LF
/// or CRLF (mixed is fine), the last record may lack a line terminator, and one UTF-8 byte-order
/// mark at the very start is skipped. Inside a quoted field every byte is kept as written (a CRLF
/// inside quotes stays CRLF). A line terminator ends a record; the final one does not start a new,
/// empty record, so "a\n\n" is a header `a` and one row with one empty field.
///
/// Everything else is an error: tcbench::Error with what() exactly "SOURCE:LINE: what is wrong",
/// LINE being the 1-based physical line (LF-counted) of the problem, on one line (control characters
/// in quoted text escaped, lib/src/one_line.hpp):
///   * "empty file: no header row"                     (no bytes, or only a byte-order mark)
///   * "NUL byte (binary data?)", "control character 0xNN", "invalid UTF-8 byte 0xNN"
///                                                     (any byte other than TAB, LF, CR below 0x20,
///                                                     DEL, or malformed UTF-8, anywhere)
///   * "unterminated quoted field"                     (LINE: where the quote opened)
///   * "unexpected character 'c' after closing quote"  (e.g. `"ab"c`)
///   * "quote inside unquoted field N"                 (e.g. `ab"c`; fields count from 1)
///   * "carriage return not followed by line feed"     (a bare CR outside quotes)
///   * "empty column name (column N)", "duplicate column name 'x' (columns I and J)"   (header only)
///   * "column name starts with a byte-order mark (column 1)"   (a second BOM, or a quoted one)
///   * "row has N fields, header has M"                (LINE: where the record starts)
/// The reader is a single forward pass without recursion: it terminates on every input in time
/// linear in its size and never reads out of bounds.

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace tcbench {

/// A parsed CSV file: the header and the rows, every row with exactly header.size() fields.
struct CsvTable {
  std::string source;               ///< the name used in messages (file path or given name)
  std::vector<std::string> header;  ///< column names, non-empty and distinct
  std::vector<std::vector<std::string>> rows;
  /// 1-based line on which each row starts (row_lines.size() == rows.size() for parsed tables;
  /// may be empty for tables built by hand).
  std::vector<std::size_t> row_lines;

  /// Index of the column `name`, or nullopt.
  [[nodiscard]] std::optional<std::size_t> column(std::string_view name) const;
  /// Index of the column `name`; throws Error "SOURCE:1: missing column 'name'".
  [[nodiscard]] std::size_t require_column(std::string_view name) const;
  /// "SOURCE:LINE" of row `row` (just "SOURCE" when its line is unknown), for messages.
  [[nodiscard]] std::string location(std::size_t row) const;
};

/// Parses CSV text; messages name it `source_name`. Throws Error as documented above.
CsvTable read_csv_string(std::string_view text, std::string source_name);

/// Reads and parses a file; messages name it `path`. An unreadable file throws
/// Error "PATH: cannot read file (REASON)".
CsvTable read_csv_file(const std::string& path);

/// The field as it must appear in a CSV line: unchanged, or quoted with inner quotes doubled when
/// it contains `,`, `"`, CR or LF.
std::string csv_escape(std::string_view field);

/// One CSV record: the escaped fields joined by `,`, terminated by "\n". A record always has at
/// least one field, so an empty vector gives the same line as {""}.
std::string csv_line(const std::vector<std::string>& fields);

/// The whole table as CSV text: its header line, then one line per row (csv_line).
std::string csv_text(const CsvTable& table);

/// Shortest text that parses back to exactly `value` (fmt "{}": 0.1 -> "0.1", 1.0 -> "1",
/// 1e-05 -> "1e-05"); "inf", "-inf" and "nan" for non-finite values. A NaN that means "not
/// available" should be written as an empty field instead: that is the caller's decision (see
/// format_number_or_empty).
std::string format_number(double value);

/// format_number(value), except "" for NaN and the infinities: the CSV convention for "not
/// available" (no column of tcbench's tables holds an infinity).
std::string format_number_or_empty(double value);

/// The number in `field` if the whole field is one (std::from_chars syntax: no leading `+` or
/// whitespace; "inf" and "nan" accepted); nullopt otherwise, including for an empty field.
std::optional<double> parse_number(std::string_view field);

}  // namespace tcbench
