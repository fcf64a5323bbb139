#include "tcbench/sweep/merge.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <optional>

#include "sweep/output_directory.hpp"
#include "sweep/row_order.hpp"
#include "tcbench/error.hpp"
#include "tcbench/io/csv.hpp"
#include "tcbench/io/file_text.hpp"
#include "tcbench/io/results_schema.hpp"
#include "tcbench/suite/scenario.hpp"
#include "tcbench/suite/suite.hpp"
#include "tcbench/sweep/minimal_horizons.hpp"

namespace tcbench {
namespace fs = std::filesystem;
namespace {

// Rows keyed by `key_columns`; a repeated key must agree on every non-timing column.
struct KeyedRows {
  std::vector<std::string> header;
  std::string header_source;
  std::map<std::string, std::pair<std::vector<std::string>, std::string>> rows;  // key -> (row, source)
  std::size_t duplicates = 0;

  void add(const CsvTable& t, const std::vector<std::string>& key_columns) {
    if (header.empty()) {
      header = t.header;
      header_source = t.source;
    } else if (t.header != header) {
      throw Error(fmt::format("{}: columns differ from {}; were the shards produced by the same tcbench?",
                              t.source, header_source));
    }
    std::vector<std::size_t> key_idx;
    for (const auto& k : key_columns) key_idx.push_back(t.require_column(k));
    for (std::size_t r = 0; r < t.rows.size(); ++r) {
      std::string key;
      for (auto i : key_idx) key += t.rows[r][i] + '\x1f';
      auto [it, inserted] = rows.emplace(key, std::make_pair(t.rows[r], t.location(r)));
      if (inserted) continue;
      for (std::size_t c = 0; c < header.size(); ++c) {
        if (is_timing_column(header[c])) continue;
        if (it->second.first[c] != t.rows[r][c]) {
          throw Error(fmt::format("{}: duplicate of {} with a different '{}' ({} vs {})", t.location(r),
                                  it->second.second, header[c], t.rows[r][c], it->second.first[c]));
        }
      }
      ++duplicates;
    }
  }
};

// The certificates of the inputs, one per (system, terminal). Shards need not have the same
// constant columns (each has the strategies it trained), so rows are joined as records; a repeated
// (system, terminal) must agree on everything but the offline timings.
struct MergedCertificates {
  std::map<std::pair<std::string, std::string>, std::pair<CertificateRecord, std::string>> records;

  // Everything but the timings (offline times, and constants that are times: names ending in _s).
  static std::string content(CertificateRecord c) {
    c.offline_time_s = c.offline_cpu_s = kMissingNumber;
    for (auto& [name, value] : c.constants) {
      if (is_timing_column(name)) value = kMissingNumber;
    }
    return certificates_text({c});
  }

  void add(const CsvTable& t) {
    const std::vector<CertificateRecord> rows = read_certificate_records(t);
    for (std::size_t r = 0; r < rows.size(); ++r) {
      const auto [it, inserted] =
          records.try_emplace({rows[r].system, rows[r].terminal}, rows[r], t.location(r));
      if (!inserted && content(it->second.first) != content(rows[r])) {
        throw Error(fmt::format("{}: certificate of ({}, {}) differs from the one at {}", t.location(r),
                                rows[r].system, rows[r].terminal, it->second.second));
      }
    }
  }

  // In the order an unsharded run writes them: the suite's system order, then its terminal order
  // (label order without a suite).
  [[nodiscard]] std::string text(const std::optional<SuiteSpec>& suite) const {
    std::vector<CertificateRecord> list;
    for (const auto& [key, value] : records) list.push_back(value.first);
    if (suite) {
      const auto index = [](const auto& entries, const std::string& label) {
        const auto it =
            std::find_if(entries.begin(), entries.end(), [&](const auto& e) { return e.label == label; });
        return static_cast<std::size_t>(it - entries.begin());
      };
      const auto rank = [&](const CertificateRecord& c) {
        return std::make_pair(index(suite->systems, c.system), index(suite->terminals, c.terminal));
      };
      std::stable_sort(list.begin(), list.end(),
                       [&](const auto& a, const auto& b) { return rank(a) < rank(b); });
    }
    return certificates_text(list);
  }
};

}  // namespace

MergeSummary merge_outputs(const std::vector<std::string>& inputs, const std::string& out) {
  if (inputs.empty()) throw Error("merge: no input directories");
  KeyedRows results, quadratic_parts;
  MergedCertificates certificates;
  for (const auto& dir : inputs) {
    const fs::path d(dir);
    if (!fs::exists(d / "results.csv")) throw Error(fmt::format("{}: no results.csv here", dir));
    results.add(read_csv_file((d / "results.csv").string()), {std::string(kScenarioIdColumn)});
    if (fs::exists(d / "certificates.csv")) {
      certificates.add(read_csv_file((d / "certificates.csv").string()));
    }
    if (fs::exists(d / "quadratic_parts.csv")) {
      quadratic_parts.add(read_csv_file((d / "quadratic_parts.csv").string()), {"system", "terminal", "row"});
    }
  }
  detail::OutputDirectory out_dir(out);  // locked before anything in it is changed
  std::error_code ec;
  fs::create_directories(fs::path(out) / "trajectories", ec);
  if (ec) throw Error(fmt::format("cannot create output directory {}: {}", out, ec.message()));

  // Order rows as the unsharded run would (sweep/row_order.hpp); without a suite, by id.
  const fs::path first(inputs.front());
  std::optional<SuiteSpec> suite;
  std::vector<Scenario> scenarios;
  if (fs::exists(first / "suite.toml")) {
    suite = parse_suite_file((first / "suite.toml").string(), SuiteOrigin::kOutputCopy);
    scenarios = expand(*suite, /*force=*/true);
  }
  const detail::RowOrder order(scenarios, suite && suite->studies.min_horizon.enabled);
  CsvTable merged{"results.csv", results.header, {}, {}};
  for (auto& [key, value] : results.rows) merged.rows.push_back(value.first);
  const std::vector<ResultRecord> records = read_result_records(merged);
  std::vector<std::size_t> index(records.size());
  for (std::size_t i = 0; i < index.size(); ++i) index[i] = i;
  std::stable_sort(index.begin(), index.end(), [&](std::size_t a, std::size_t b) {
    return std::make_pair(order.rank(records[a]), records[a].scenario_id) <
           std::make_pair(order.rank(records[b]), records[b].scenario_id);
  });
  std::vector<std::vector<std::string>> rows;
  for (const std::size_t i : index) rows.push_back(merged.rows[i]);
  std::string text = csv_line(results.header);
  for (const auto& r : rows) text += csv_line(r);
  write_file_text(fs::path(out) / "results.csv", text);
  if (!certificates.records.empty())
    write_file_text(fs::path(out) / "certificates.csv", certificates.text(suite));
  if (!quadratic_parts.header.empty()) {
    std::string parts = csv_line(quadratic_parts.header);
    for (auto& [key, value] : quadratic_parts.rows) parts += csv_line(value.first);
    write_file_text(fs::path(out) / "quadratic_parts.csv", parts);
  }
  for (const auto& dir : inputs) {
    const fs::path traj = fs::path(dir) / "trajectories";
    if (!fs::exists(traj)) continue;
    for (const auto& entry : fs::directory_iterator(traj)) {
      fs::copy_file(entry.path(), fs::path(out) / "trajectories" / entry.path().filename(),
                    fs::copy_options::overwrite_existing);
    }
    const fs::path curves = fs::path(dir) / "curves";
    if (fs::exists(curves))
      fs::copy(curves, fs::path(out) / "curves",
               fs::copy_options::overwrite_existing | fs::copy_options::recursive);
  }
  for (const char* name : {"suite.toml", "environment.json", "notes.md"}) {
    if (fs::exists(first / name))
      fs::copy_file(first / name, fs::path(out) / name, fs::copy_options::overwrite_existing);
  }
  // The suite's copy reads its terminal files from here (output_copy_terminal_file).
  if (fs::exists(first / "terminal_files"))
    fs::copy(first / "terminal_files", fs::path(out) / "terminal_files",
             fs::copy_options::overwrite_existing | fs::copy_options::recursive);
  write_horizons_csv(out, suite ? &*suite : nullptr, scenarios);
  out_dir.keep();
  return {rows.size(), results.duplicates, out_dir.lock()};
}

}  // namespace tcbench
