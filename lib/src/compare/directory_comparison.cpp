#include "compare/directory_comparison.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <optional>

#include "tcbench/error.hpp"
#include "tcbench/io/csv.hpp"
#include "tcbench/io/results_schema.hpp"
#include "tcbench/terminal/state_box_check.hpp"

namespace tcbench {
namespace fs = std::filesystem;
namespace {

// The non-timing columns of either file, base's first. A column only the new file has that `schema`
// (today's columns of the file) declares was added after the base was written: named, not compared.
// Another column of one file only is compared as empty in the other with `absent_is_empty` (a
// certificate constant no strategy of that file has), else it is a difference and not compared.
std::vector<std::string> compared_columns(const CsvTable& base, const CsvTable& candidate,
                                          bool absent_is_empty, const std::vector<std::string>& schema,
                                          TableComparison& out) {
  std::vector<std::string> names;
  const auto consider = [&](const CsvTable& from, const CsvTable& other, bool from_base) {
    for (const auto& name : from.header) {
      if (is_timing_column(name) || std::find(names.begin(), names.end(), name) != names.end()) continue;
      if (other.column(name)) {
        names.push_back(name);
      } else if (!from_base && std::find(schema.begin(), schema.end(), name) != schema.end()) {
        out.added_columns.push_back(name);
      } else if (absent_is_empty) {
        names.push_back(name);
      } else {
        out.differences.push_back(
            {"", name, from_base ? "(column)" : "", from_base ? "" : "(column)", from.source});
      }
    }
  };
  consider(base, candidate, true);
  consider(candidate, base, false);
  return names;
}

std::string field(const CsvTable& t, std::size_t row, const std::string& column) {
  const auto c = t.column(column);
  return c ? t.rows[row][*c] : std::string();
}

TableComparison compare_table(const CsvTable& base, const CsvTable& candidate,
                              std::vector<std::string> key_columns, bool absent_is_empty,
                              const std::vector<std::string>& schema, const CompareSettings& settings) {
  TableComparison out;
  out.key_columns = std::move(key_columns);
  const auto base_rows = rows_by_key(base, out.key_columns),
             new_rows = rows_by_key(candidate, out.key_columns);
  const std::vector<std::string> columns = compared_columns(base, candidate, absent_is_empty, schema, out);
  out.columns_compared = columns.size();
  pair_rows(
      base, candidate, base_rows, new_rows, out.rows_compared, out.differences,
      [&](const std::string& key, std::size_t b, std::size_t n) {
        for (const auto& name : columns) {
          const std::string x = field(base, b, name), y = field(candidate, n, name);
          if (!fields_agree(x, y, settings.rtol, settings.atol))
            out.differences.push_back({key, name, x, y, base.location(b) + " vs " + candidate.location(n)});
        }
      });
  return out;
}

// DIR/NAME when it exists.
std::optional<CsvTable> table_in(const std::string& dir, const char* name) {
  const fs::path path = fs::path(dir) / name;
  if (!fs::exists(path)) return std::nullopt;
  return read_csv_file(path.string());
}

TableComparison compare_side_file(const std::string& base, const std::string& candidate, const char* name,
                                  std::vector<std::string> key_columns, bool absent_is_empty,
                                  const std::vector<std::string>& schema, const CompareSettings& settings) {
  const auto a = table_in(base, name), b = table_in(candidate, name);
  TableComparison out;
  if (a && b) out = compare_table(*a, *b, std::move(key_columns), absent_is_empty, schema, settings);
  out.file = name;
  if (a.has_value() != b.has_value()) {
    out.key_columns = std::move(key_columns);
    out.differences.push_back(
        {"", "", a ? "(file)" : "", b ? "(file)" : "", (fs::path(a ? base : candidate) / name).string()});
  }
  return out;
}

}  // namespace

std::size_t DirectoryComparison::difference_count() const {
  std::size_t n = results.differences.size();
  for (const auto& t : tables) n += t.differences.size();
  return n;
}

DirectoryComparison compare_directories(const std::string& base, const std::string& candidate,
                                        CompareSettings settings) {
  settings.gate_timings = false;
  for (const auto& dir : {base, candidate}) {
    if (!fs::exists(fs::path(dir) / "results.csv")) throw Error(fmt::format("{}: no results.csv here", dir));
  }
  DirectoryComparison out;
  out.results = compare_results(read_csv_file((fs::path(base) / "results.csv").string()),
                                read_csv_file((fs::path(candidate) / "results.csv").string()), settings);
  out.tables.push_back(compare_side_file(
      base, candidate, "horizons.csv", {"system", "terminal", "solver_profile", "x0_index", "goal", "method"},
      /*absent_is_empty=*/false, horizons_header(), settings));
  // certificates.csv declares its fixed columns and the constants every certificate gets; the other
  // constants are the strategies' own, and one that only some file has is compared as empty.
  std::vector<std::string> certificate_schema = certificate_fixed_columns();
  certificate_schema.insert(certificate_schema.end(), kCommonCertificateConstants.begin(),
                            kCommonCertificateConstants.end());
  out.tables.push_back(compare_side_file(base, candidate, "certificates.csv", {"system", "terminal"},
                                         /*absent_is_empty=*/true, certificate_schema, settings));
  return out;
}

std::string render_directory_comparison(const DirectoryComparison& c, const CompareSettings& settings,
                                        std::size_t max_differences) {
  CompareSettings shown = settings;
  shown.gate_timings = false;
  const std::size_t n = c.difference_count();
  std::string out = fmt::format(
      "**{}**: results.csv, horizons.csv and certificates.csv {} (rtol {:g}, atol {:g}; timing columns "
      "aside)\n\n",
      n == 0 ? "PASS" : "FAIL",
      n == 0 ? std::string("agree") : fmt::format("differ in {} place{}", n, n == 1 ? "" : "s"),
      settings.rtol, settings.atol);
  out += "### results.csv\n\n" + render_results_comparison(c.results, shown, max_differences) + "\n";
  for (const auto& t : c.tables) {
    out += fmt::format("### {}\n\n**{}**: {} rows in both files, {} columns compared: {} difference{}\n\n",
                       t.file, t.differences.empty() ? "PASS" : "FAIL", t.rows_compared, t.columns_compared,
                       t.differences.size(), t.differences.size() == 1 ? "" : "s");
    if (!t.added_columns.empty()) {
      out += fmt::format(
          "Columns only the new file has, added to {} after the base was written (not compared): "
          "{}.\n\n",
          t.file, fmt::join(t.added_columns, ", "));
    }
    if (!t.differences.empty())
      out += render_differences(t.differences, fmt::format("{}", fmt::join(t.key_columns, "/")),
                                max_differences) +
             "\n";
  }
  return out;
}

}  // namespace tcbench
