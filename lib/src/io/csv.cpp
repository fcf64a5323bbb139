#include "tcbench/io/csv.hpp"

#include <fmt/format.h>

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>
#include <utility>

#include "one_line.hpp"
#include "tcbench/error.hpp"

namespace tcbench {
namespace {

[[noreturn]] void fail(const std::string& source, std::size_t line, const std::string& what) {
  // `what` may quote a field, and a quoted field may hold line breaks: escaped to keep one line.
  throw Error(fmt::format("{}:{}: {}", source, line, one_line(what)));
}

bool is_continuation(unsigned char c) { return c >= 0x80 && c <= 0xBF; }

// Rejects NUL, control characters other than TAB/LF/CR, DEL and malformed UTF-8.
void validate_bytes(std::string_view text, const std::string& source) {
  std::size_t line = 1;
  std::size_t i = 0;
  const std::size_t n = text.size();
  while (i < n) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c < 0x80) {
      if (c == '\n') {
        ++line;
      } else if (c == 0) {
        fail(source, line, "NUL byte (binary data?)");
      } else if ((c < 0x20 && c != '\t' && c != '\r') || c == 0x7F) {
        fail(source, line, fmt::format("control character 0x{:02X}", c));
      }
      ++i;
      continue;
    }
    std::size_t length = 0;
    unsigned char lo = 0x80;  // allowed range of the second byte
    unsigned char hi = 0xBF;
    if (c >= 0xC2 && c <= 0xDF) {
      length = 2;
    } else if (c >= 0xE0 && c <= 0xEF) {
      length = 3;
      if (c == 0xE0) lo = 0xA0;  // overlong
      if (c == 0xED) hi = 0x9F;  // surrogates
    } else if (c >= 0xF0 && c <= 0xF4) {
      length = 4;
      if (c == 0xF0) lo = 0x90;  // overlong
      if (c == 0xF4) hi = 0x8F;  // above U+10FFFF
    } else {
      fail(source, line, fmt::format("invalid UTF-8 byte 0x{:02X}", c));
    }
    for (std::size_t k = 1; k < length; ++k) {
      if (i + k >= n) fail(source, line, fmt::format("invalid UTF-8 byte 0x{:02X} (truncated sequence)", c));
      const auto d = static_cast<unsigned char>(text[i + k]);
      const bool ok = k == 1 ? (d >= lo && d <= hi) : is_continuation(d);
      if (!ok) {
        // A LF here is not part of the sequence; the line is still the lead byte's.
        fail(source, line, fmt::format("invalid UTF-8 byte 0x{:02X}", d));
      }
    }
    i += length;
  }
}

class Parser {
 public:
  Parser(std::string_view text, const std::string& source) : text_(text), source_(source) {}

  /// Parses one record starting at pos_ (pos_ < size). Leaves pos_ after its terminator.
  std::vector<std::string> record() {
    std::vector<std::string> fields;
    while (true) {
      fields.push_back(field(fields.size() + 1));
      if (pos_ >= text_.size()) return fields;
      const char c = text_[pos_];
      if (c == ',') {
        ++pos_;
        continue;
      }
      // field() stops only at ',', '\n', "\r\n" or the end.
      if (c == '\r') ++pos_;
      ++pos_;  // '\n'
      ++line_;
      return fields;
    }
  }

  [[nodiscard]] bool done() const { return pos_ >= text_.size(); }
  [[nodiscard]] std::size_t line() const { return line_; }

 private:
  // Reads one field; stops at (without consuming) ',', '\n', "\r\n" or the end.
  std::string field(std::size_t index) {
    std::string out;
    const std::size_t n = text_.size();
    if (pos_ < n && text_[pos_] == '"') {
      const std::size_t open_line = line_;
      ++pos_;
      while (true) {
        if (pos_ >= n) fail(source_, open_line, "unterminated quoted field");
        const char c = text_[pos_];
        if (c == '"') {
          if (pos_ + 1 < n && text_[pos_ + 1] == '"') {
            out.push_back('"');
            pos_ += 2;
            continue;
          }
          ++pos_;
          break;
        }
        if (c == '\n') ++line_;
        out.push_back(c);
        ++pos_;
      }
      if (pos_ < n) {
        const char c = text_[pos_];
        const bool terminator =
            c == ',' || c == '\n' || (c == '\r' && pos_ + 1 < n && text_[pos_ + 1] == '\n');
        if (!terminator) {
          if (c == '\r') fail(source_, line_, "carriage return not followed by line feed");
          fail(source_, line_, fmt::format("unexpected character '{}' after closing quote", printable(c)));
        }
      }
      return out;
    }
    while (pos_ < n) {
      const char c = text_[pos_];
      if (c == ',' || c == '\n') break;
      if (c == '\r') {
        if (pos_ + 1 < n && text_[pos_ + 1] == '\n') break;
        fail(source_, line_, "carriage return not followed by line feed");
      }
      if (c == '"') fail(source_, line_, fmt::format("quote inside unquoted field {}", index));
      out.push_back(c);
      ++pos_;
    }
    return out;
  }

  static std::string printable(char c) {
    const auto u = static_cast<unsigned char>(c);
    if (u >= 0x20 && u < 0x7F) return std::string(1, c);
    return fmt::format("\\x{:02X}", u);
  }

  std::string_view text_;
  const std::string& source_;
  std::size_t pos_ = 0;
  std::size_t line_ = 1;
};

}  // namespace

std::optional<std::size_t> CsvTable::column(std::string_view name) const {
  for (std::size_t i = 0; i < header.size(); ++i) {
    if (header[i] == name) return i;
  }
  return std::nullopt;
}

std::size_t CsvTable::require_column(std::string_view name) const {
  if (const auto i = column(name)) return *i;
  throw Error(fmt::format("{}:1: missing column '{}'", source, name));
}

std::string CsvTable::location(std::size_t row) const {
  if (row < row_lines.size()) return fmt::format("{}:{}", source, row_lines[row]);
  return source;
}

CsvTable read_csv_string(std::string_view text, std::string source_name) {
  CsvTable table;
  table.source = std::move(source_name);
  const std::string& source = table.source;
  constexpr std::string_view kBom = "\xEF\xBB\xBF";
  if (text.substr(0, kBom.size()) == kBom) text.remove_prefix(kBom.size());
  if (text.empty()) fail(source, 1, "empty file: no header row");
  validate_bytes(text, source);

  Parser parser(text, source);
  table.header = parser.record();
  // A first name that still starts with U+FEFF would lose it when written back and read again (the
  // reader takes a leading one for a byte-order mark): a doubly encoded file, refused.
  if (table.header[0].starts_with(kBom))
    fail(source, 1, "column name starts with a byte-order mark (column 1)");
  for (std::size_t i = 0; i < table.header.size(); ++i) {
    if (table.header[i].empty()) fail(source, 1, fmt::format("empty column name (column {})", i + 1));
    for (std::size_t j = 0; j < i; ++j) {
      if (table.header[j] == table.header[i]) {
        fail(source, 1,
             fmt::format("duplicate column name '{}' (columns {} and {})", table.header[i], j + 1, i + 1));
      }
    }
  }
  while (!parser.done()) {
    const std::size_t line = parser.line();
    std::vector<std::string> row = parser.record();
    if (row.size() != table.header.size()) {
      fail(source, line,
           fmt::format("row has {} field{}, header has {}", row.size(), row.size() == 1 ? "" : "s",
                       table.header.size()));
    }
    table.rows.push_back(std::move(row));
    table.row_lines.push_back(line);
  }
  return table;
}

CsvTable read_csv_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(fmt::format("{}: cannot read file ({})", path, std::strerror(errno)));
  std::ostringstream buffer;
  buffer << in.rdbuf();
  if (in.bad()) throw Error(fmt::format("{}: cannot read file (read error)", path));
  return read_csv_string(buffer.str(), path);
}

std::string csv_escape(std::string_view field) {
  if (field.find_first_of(",\"\r\n") == std::string_view::npos) return std::string(field);
  std::string out;
  out.reserve(field.size() + 2);
  out.push_back('"');
  for (const char c : field) {
    if (c == '"') out.push_back('"');
    out.push_back(c);
  }
  out.push_back('"');
  return out;
}

std::string csv_line(const std::vector<std::string>& fields) {
  std::string out;
  for (std::size_t i = 0; i < fields.size(); ++i) {
    if (i > 0) out.push_back(',');
    out += csv_escape(fields[i]);
  }
  out.push_back('\n');
  return out;
}

std::string csv_text(const CsvTable& table) {
  std::string text = csv_line(table.header);
  for (const auto& row : table.rows) text += csv_line(row);
  return text;
}

std::string format_number(double value) { return fmt::format("{}", value); }

std::string format_number_or_empty(double value) {
  return std::isfinite(value) ? format_number(value) : std::string();
}

std::optional<double> parse_number(std::string_view field) {
  if (field.empty()) return std::nullopt;
  double value = 0.0;
  const char* first = field.data();
  const char* last = first + field.size();
  const auto [ptr, ec] = std::from_chars(first, last, value);
  if (ec != std::errc() || ptr != last) return std::nullopt;
  return value;
}

}  // namespace tcbench
