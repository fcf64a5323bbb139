#pragma once
/// \file report/markdown.hpp
/// Aligned GitHub-flavoured Markdown tables, and the number formats of the report.
///
/// Every column is padded to its widest cell (counted in Unicode code points), so that a table
/// reads well as plain text and two reports of the same inputs are byte-identical; a column's
/// `min_width` keeps its width stable when its values vary from run to run (timings), so that a
/// changed timing changes only its own line in a diff.
///
/// Number formats (format_cell): every kind uses fmt's general format "{:.Pg}" with a fixed number
/// P of significant digits, so the text depends on the value only:
///   * NumberKind::kInteger — counts and horizons: exact integer text when the value is integral
///     (and below 1e15 in magnitude), else 6 significant digits;
///   * NumberKind::kRatio — cost ratios, conservatism: kRatioDigits (4) significant digits;
///   * NumberKind::kValue — costs, certificate constants: kValueDigits (6) significant digits;
///   * NumberKind::kTime — timings (the caller chooses the unit): kTimeDigits (3) significant digits.
/// A missing value (nullopt or NaN) is kNotAvailable.

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace tcbench {

inline constexpr int kRatioDigits = 4;
inline constexpr int kValueDigits = 6;
inline constexpr int kTimeDigits = 3;
/// The text of a missing value in a report.
inline constexpr std::string_view kNotAvailable = "n/a";

enum class NumberKind { kInteger, kRatio, kValue, kTime };

/// The value formatted as documented above; kNotAvailable for nullopt and NaN.
std::string format_cell(std::optional<double> value, NumberKind kind);

enum class Align { kLeft, kRight };

struct MarkdownColumn {
  std::string header;
  Align align = Align::kLeft;
  std::size_t min_width = 0;  ///< in code points; the delimiter row is at least 3 wide anyway
};

/// Columns with these headers, right-aligned (numbers) except the ones listed in `left` (text).
std::vector<MarkdownColumn> numeric_columns(const std::vector<std::string>& headers,
                                            const std::vector<std::string>& left);

class MarkdownTable {
 public:
  explicit MarkdownTable(std::vector<MarkdownColumn> columns);

  /// Appends a row. Cells are Markdown text; render() replaces line breaks by spaces and escapes
  /// every `|` that is not already escaped. Throws Error when the number of cells differs from the
  /// number of columns.
  void add_row(std::vector<std::string> cells);

  [[nodiscard]] std::size_t rows() const { return rows_.size(); }
  [[nodiscard]] std::size_t columns() const { return columns_.size(); }

  /// The table: header, delimiter row (`---`, `---:` for right-aligned columns) and rows, each line
  /// "| cell | cell |" with cells padded to the column width, each line ending in "\n".
  [[nodiscard]] std::string render() const;

 private:
  std::vector<MarkdownColumn> columns_;
  std::vector<std::vector<std::string>> rows_;
};

/// Number of Unicode code points of UTF-8 text (bytes that are not continuation bytes).
std::size_t display_width(std::string_view text);

/// Plain text made safe as Markdown inline text: `\`, `` ` ``, `*`, `_`, `[`, `]`, `<`, `>`, `|`
/// and `#` are backslash-escaped, line breaks become spaces.
std::string markdown_escape(std::string_view text);

/// Text as an inline code span (`text`), using a longer backtick run when the text contains
/// backticks; line breaks become spaces. Empty text gives "".
std::string markdown_code(std::string_view text);

}  // namespace tcbench
