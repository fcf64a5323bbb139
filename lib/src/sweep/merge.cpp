#include "tcbench/sweep/merge.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <set>

#include "sweep/merge_inputs.hpp"
#include "sweep/output_directory.hpp"
#include "sweep/row_order.hpp"
#include "tcbench/error.hpp"
#include "tcbench/io/csv.hpp"
#include "tcbench/io/file_text.hpp"
#include "tcbench/io/results_schema.hpp"
#include "tcbench/suite/scenario.hpp"
#include "tcbench/suite/suite.hpp"
#include "tcbench/sweep/minimal_horizons.hpp"
#include "tcbench/sweep/shard_record.hpp"

namespace tcbench {
namespace fs = std::filesystem;
namespace {

using detail::CheckedInputs;
using detail::MergedSuite;

// Rows keyed by `key_columns`, with the union of the inputs' columns (in the order they first appear):
// shards of one suite need not write the same columns (each has what its own rows have). A repeated
// key must agree on every non-timing column both rows have.
struct JoinedRows {
  struct Row {
    std::map<std::string, std::string> fields;  // the columns its file has
    std::string where;
  };
  std::vector<std::string> header;
  std::map<std::string, Row> rows;
  std::size_t duplicates = 0;

  void add(const CsvTable& t, const std::vector<std::string>& key_columns) {
    for (const auto& name : t.header) {
      if (std::find(header.begin(), header.end(), name) == header.end()) header.push_back(name);
    }
    std::vector<std::size_t> key_at;
    for (const auto& k : key_columns) key_at.push_back(t.require_column(k));
    for (std::size_t r = 0; r < t.rows.size(); ++r) {
      std::string key;
      for (const auto i : key_at) key += t.rows[r][i] + '\x1f';
      Row row{{}, t.location(r)};
      for (std::size_t c = 0; c < t.header.size(); ++c) row.fields.emplace(t.header[c], t.rows[r][c]);
      const auto it = rows.find(key);
      if (it == rows.end()) {
        rows.emplace(key, std::move(row));
        continue;
      }
      join(it->second, row);
      ++duplicates;
    }
  }

  // `kept` gains the columns only `row` has, once they agree on those both have.
  static void join(Row& kept, const Row& row) {
    for (const auto& [name, value] : row.fields) {
      const auto other = kept.fields.find(name);
      if (other == kept.fields.end() || other->second == value || is_timing_column(name)) continue;
      throw Error(fmt::format("{}: duplicate of {} with a different '{}' ({} vs {})", row.where, kept.where,
                              name, value, other->second));
    }
    for (const auto& [name, value] : row.fields) kept.fields.emplace(name, value);
  }

  // Every row in header order; a column its file lacked is empty ("not available").
  [[nodiscard]] CsvTable table(std::string source) const {
    CsvTable t{std::move(source), header, {}, {}};
    for (const auto& [key, row] : rows) {
      std::vector<std::string> fields;
      for (const auto& name : header) {
        const auto it = row.fields.find(name);
        fields.push_back(it == row.fields.end() ? std::string() : it->second);
      }
      t.rows.push_back(std::move(fields));
    }
    return t;
  }
};

// Where (system, terminal) stands in the suite: an unsharded run trains, and so lists, in this order.
std::pair<std::size_t, std::size_t> suite_rank(const SuiteSpec& spec, const std::string& system,
                                               const std::string& terminal) {
  const auto index = [](const auto& entries, const std::string& label) {
    const auto it =
        std::find_if(entries.begin(), entries.end(), [&](const auto& e) { return e.label == label; });
    return static_cast<std::size_t>(it - entries.begin());
  };
  return {index(spec.systems, system), index(spec.terminals, terminal)};
}

// The certificates of the inputs, one per (system, terminal), joined as records: a shard's file has
// a column for every constant of the certificates it trained, so a constant a certificate lacks is an
// empty field there and no column at all in a shard that trained nothing with it; both read as absent.
// A repeated (system, terminal) must agree on everything but the timings.
struct MergedCertificates {
  std::map<std::pair<std::string, std::string>, std::pair<CertificateRecord, std::string>> records;

  // Everything but the timings (offline times, and constants that are times: names ending in _s). By
  // name: a shard's columns stand in the order its certificates first named them.
  static std::string content(CertificateRecord c) {
    c.offline_time_s = c.offline_cpu_s = kMissingNumber;
    std::erase_if(c.constants, [](const auto& k) { return is_timing_column(k.first); });
    std::sort(c.constants.begin(), c.constants.end());
    return certificates_text({c});
  }

  void add(const CsvTable& t) {
    std::vector<CertificateRecord> rows = read_certificate_records(t);
    for (std::size_t r = 0; r < rows.size(); ++r) {
      std::erase_if(rows[r].constants, [](const auto& k) { return std::isnan(k.second); });
      const auto [it, inserted] =
          records.try_emplace({rows[r].system, rows[r].terminal}, rows[r], t.location(r));
      if (!inserted && content(it->second.first) != content(rows[r])) {
        throw Error(fmt::format("{}: certificate of ({}, {}) differs from the one at {}", t.location(r),
                                rows[r].system, rows[r].terminal, it->second.second));
      }
    }
  }

  [[nodiscard]] std::string text(const SuiteSpec& spec) const {
    std::vector<CertificateRecord> list;
    for (const auto& [key, value] : records) list.push_back(value.first);
    std::stable_sort(list.begin(), list.end(), [&](const auto& a, const auto& b) {
      return suite_rank(spec, a.system, a.terminal) < suite_rank(spec, b.system, b.terminal);
    });
    return certificates_text(list);
  }
};

// The tables joined from every input.
struct JoinedTables {
  JoinedRows results, quadratic_parts;
  MergedCertificates certificates;
};

JoinedTables join_tables(const CheckedInputs& checked) {
  JoinedTables t;
  for (const auto& in : checked.inputs) {
    const fs::path d(in.dir);
    t.results.add(in.results, {std::string(kScenarioIdColumn)});
    if (fs::exists(d / "certificates.csv"))
      t.certificates.add(read_csv_file((d / "certificates.csv").string()));
    if (fs::exists(d / "quadratic_parts.csv")) {
      t.quadratic_parts.add(read_csv_file((d / "quadratic_parts.csv").string()),
                            {"system", "terminal", "row"});
    }
  }
  return t;
}

// In the order the unsharded run writes them (sweep/row_order.hpp). Returns the number of rows.
std::size_t write_results(const fs::path& out, const JoinedRows& results, const MergedSuite& suite) {
  const detail::RowOrder order(suite.scenarios, !suite.searches.empty());
  const CsvTable merged = results.table("results.csv");
  const std::vector<ResultRecord> records = read_result_records(merged);
  std::vector<std::size_t> index(records.size());
  for (std::size_t i = 0; i < index.size(); ++i) index[i] = i;
  std::stable_sort(index.begin(), index.end(), [&](std::size_t a, std::size_t b) {
    return std::make_pair(order.rank(records[a]), records[a].scenario_id) <
           std::make_pair(order.rank(records[b]), records[b].scenario_id);
  });
  std::string text = csv_line(merged.header);
  for (const std::size_t i : index) text += csv_line(merged.rows[i]);
  write_file_text(out / "results.csv", text);
  return records.size();
}

// Per trained terminal in suite order, its rows in order (as the unsharded run writes them).
void write_quadratic_parts(const fs::path& out, const JoinedRows& parts, const SuiteSpec& spec) {
  CsvTable t = parts.table("quadratic_parts.csv");
  const std::size_t system = t.require_column("system"), terminal = t.require_column("terminal"),
                    row = t.require_column("row");
  const auto rank = [&](const std::vector<std::string>& r) {
    return std::make_pair(suite_rank(spec, r[system], r[terminal]), parse_number(r[row]).value_or(0.0));
  };
  std::stable_sort(t.rows.begin(), t.rows.end(),
                   [&](const auto& a, const auto& b) { return rank(a) < rank(b); });
  std::string text = csv_line(t.header);
  for (const auto& r : t.rows) text += csv_line(r);
  write_file_text(out / "quadratic_parts.csv", text);
}

// The files under SUB of every input, each name once (the first input's). With `compare`, a file of
// that name in a later input must hold the same bytes (curves: computed from the certificates, which
// agree). Trajectories are not compared: they hold the solve times.
void copy_files_once(const CheckedInputs& checked, const fs::path& out, const char* sub, bool compare) {
  std::map<std::string, fs::path> copied;
  for (const auto& in : checked.inputs) {
    const fs::path from = fs::path(in.dir) / sub;
    if (!fs::is_directory(from)) continue;
    for (const auto& entry : fs::recursive_directory_iterator(from)) {
      if (!entry.is_regular_file()) continue;
      const std::string name = fs::relative(entry.path(), from).string();
      const auto [it, first] = copied.try_emplace(name, entry.path());
      if (!first) {
        if (compare && read_file_text(entry.path()) != read_file_text(it->second)) {
          throw Error(fmt::format("{} differs from {}", entry.path().string(), it->second.string()));
        }
        continue;
      }
      fs::create_directories((out / sub / name).parent_path());
      fs::copy_file(entry.path(), out / sub / name, fs::copy_options::overwrite_existing);
    }
  }
}

// The merged directory must not be one of its inputs (its files would be replaced while read).
void check_output_apart(const std::vector<std::string>& inputs, const std::string& out) {
  std::error_code ec;
  for (const auto& in : inputs) {
    if (fs::exists(out) && fs::equivalent(in, out, ec)) {
      throw Error(fmt::format("--out {} is also an input; merge into another directory", out));
    }
  }
}

}  // namespace

MergeSummary merge_outputs(const std::vector<std::string>& inputs, const std::string& out,
                           const MergeOptions& options) {
  if (inputs.empty()) throw Error("merge: no input directories");
  check_output_apart(inputs, out);
  const CheckedInputs checked = detail::check_merge_inputs(inputs, options.allow_partial);
  const JoinedTables tables = join_tables(checked);
  detail::OutputDirectory out_dir(out);  // locked before anything in it is changed
  const fs::path o(out);
  std::error_code ec;
  fs::create_directories(o / "trajectories", ec);
  if (ec) throw Error(fmt::format("cannot create output directory {}: {}", out, ec.message()));
  const MergedSuite& suite = *checked.suite;
  const std::size_t rows = write_results(o, tables.results, suite);
  if (!tables.certificates.records.empty())
    write_file_text(o / "certificates.csv", tables.certificates.text(suite.spec));
  if (!tables.quadratic_parts.header.empty()) write_quadratic_parts(o, tables.quadratic_parts, suite.spec);
  copy_files_once(checked, o, "trajectories", /*compare=*/false);
  copy_files_once(checked, o, "curves", /*compare=*/true);
  // The suite's copy reads its terminal files from here (output_copy_terminal_file); the digest has
  // their numbers, so every input's are the same.
  copy_files_once(checked, o, "terminal_files", /*compare=*/false);
  const fs::path source(checked.inputs[checked.suite_source].dir);
  for (const char* name : {"suite.toml", "environment.json", "notes.md"}) {
    if (fs::exists(source / name))
      fs::copy_file(source / name, o / name, fs::copy_options::overwrite_existing);
  }
  write_horizons_csv(out, &suite.spec, suite.scenarios);
  write_shard_record(out, checked.record);
  out_dir.keep();
  return {rows, tables.results.duplicates, checked.gaps, out_dir.lock()};
}

}  // namespace tcbench
