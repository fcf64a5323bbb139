#include "tcbench/sweep/merge.hpp"

#include <fmt/format.h>

#include <filesystem>
#include <fstream>
#include <map>

#include "tcbench/error.hpp"
#include "tcbench/report/csv.hpp"
#include "tcbench/sweep/scenario.hpp"
#include "tcbench/sweep/suite.hpp"
#include "tcbench/sweep/sweeper.hpp"

namespace tcbench {
namespace fs = std::filesystem;
namespace {

bool is_timing_column(const std::string& name) { return name.size() > 2 && name.ends_with("_s"); }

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

void write_file(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw Error(fmt::format("cannot write {}", path.string()));
  out << text;
}

}  // namespace

MergeSummary merge_outputs(const std::vector<std::string>& inputs, const std::string& out) {
  if (inputs.empty()) throw Error("merge: no input directories");
  KeyedRows results, certificates, quadratic_parts;
  for (const auto& dir : inputs) {
    const fs::path d(dir);
    if (!fs::exists(d / "results.csv")) throw Error(fmt::format("{}: no results.csv here", dir));
    results.add(read_csv_file((d / "results.csv").string()), {"scenario_id"});
    if (fs::exists(d / "certificates.csv")) {
      certificates.add(read_csv_file((d / "certificates.csv").string()), {"system", "terminal"});
    }
    if (fs::exists(d / "quadratic_parts.csv")) {
      quadratic_parts.add(read_csv_file((d / "quadratic_parts.csv").string()), {"system", "terminal", "row"});
    }
  }
  std::error_code ec;
  fs::create_directories(fs::path(out) / "trajectories", ec);
  if (ec) throw Error(fmt::format("cannot create output directory {}: {}", out, ec.message()));

  // Order rows as the unsharded run would: the suite's expansion order.
  std::map<std::string, std::size_t> rank;
  const fs::path first(inputs.front());
  if (fs::exists(first / "suite.toml")) {
    const auto scenarios = expand(parse_suite_file((first / "suite.toml").string()), /*force=*/true);
    for (std::size_t i = 0; i < scenarios.size(); ++i) rank.emplace(scenarios[i].id, i);
  }
  const std::size_t id_col = 0;  // scenario_id is the first column of results.csv
  std::vector<std::vector<std::string>> rows;
  for (auto& [key, value] : results.rows) rows.push_back(value.first);
  std::stable_sort(rows.begin(), rows.end(), [&](const auto& a, const auto& b) {
    const auto ra = rank.find(a[id_col]), rb = rank.find(b[id_col]);
    const std::size_t ia = ra == rank.end() ? rank.size() : ra->second;
    const std::size_t ib = rb == rank.end() ? rank.size() : rb->second;
    return ia != ib ? ia < ib : a[id_col] < b[id_col];
  });
  std::string text = csv_line(results.header);
  for (const auto& r : rows) text += csv_line(r);
  write_file(fs::path(out) / "results.csv", text);

  if (!certificates.header.empty()) {
    std::string certs = csv_line(certificates.header);
    for (auto& [key, value] : certificates.rows) certs += csv_line(value.first);
    write_file(fs::path(out) / "certificates.csv", certs);
  }
  if (!quadratic_parts.header.empty()) {
    std::string parts = csv_line(quadratic_parts.header);
    for (auto& [key, value] : quadratic_parts.rows) parts += csv_line(value.first);
    write_file(fs::path(out) / "quadratic_parts.csv", parts);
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
  write_horizons_csv(out);
  return {rows.size(), results.duplicates};
}

}  // namespace tcbench
