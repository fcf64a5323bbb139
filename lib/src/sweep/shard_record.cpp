#include "tcbench/sweep/shard_record.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "suite/canonical.hpp"
#include "tcbench/error.hpp"
#include "tcbench/io/file_text.hpp"
#include "tcbench/sweep/shard_plan.hpp"

namespace tcbench {
namespace fs = std::filesystem;
namespace {

// First line of the digested text; bump when what it holds changes (every digest changes).
constexpr std::string_view kDigestVersion = "tcbench-suite-digest/1\n";

std::string scenario_block(const Scenario& s) {
  return fmt::format("scenario={}\nsystem={}\nterminal={}\nprofile={}\nx0_index={}\n", s.id,
                     detail::escape(s.system_label, false), detail::escape(s.terminal_label, false),
                     detail::escape(s.solver_profile, false), s.x0_index);
}

std::string studies_text(const SuiteSpec& spec) {
  const MinHorizonStudy& m = spec.studies.min_horizon;
  std::string out;
  if (m.enabled) {
    out += fmt::format("min_horizon={} {} {} {}\n", m.n_min, m.n_max, m.verify,
                       m.cost_ratio_within ? detail::canonical_double(*m.cost_ratio_within) : "-");
  }
  for (const auto& h : spec.report.horizon_matches) {
    out += fmt::format("horizon_match={}\n", detail::escape(h.system, false));
    out += fmt::format("horizon_match.reference={} {}\n", detail::escape(h.terminal, false), h.horizon);
    for (const auto& t : h.terminals)
      out += fmt::format("horizon_match.terminal={}\n", detail::escape(t, false));
  }
  for (const auto& c : spec.studies.curves) {
    out += fmt::format("curve={}\ncurve.kind={}\n", detail::escape(c.label, false),
                       detail::escape(c.kind, false));
    std::string x;
    for (const double v : c.x) x += (x.empty() ? "" : ",") + detail::canonical_double(v);
    out += fmt::format("curve.x={}\n", x);
    if (c.certificate) {
      out += fmt::format("curve.certificate={} {}\n", detail::escape(c.certificate->system, false),
                         detail::escape(c.certificate->terminal, false));
    }
    for (const double v : {c.gamma, c.C, c.rho, c.epsilon, c.vbar})
      out += fmt::format("curve.constant={}\n", detail::canonical_double(v));
    for (const auto r : c.readings) out += fmt::format("curve.reading={}\n", static_cast<int>(r));
  }
  return out;
}

std::string hex16(std::uint64_t h) { return fmt::format("{:016x}", h); }

nlohmann::json progress_json(const ShardProgress& p) {
  return {
      {"scenarios", {{"expected", p.scenarios_expected}, {"finished", p.scenarios_finished}}},
      {"search_groups", {{"expected", p.search_groups_expected}, {"finished", p.search_groups_finished}}}};
}

ShardProgress progress_of(const nlohmann::json& j) {
  ShardProgress p;
  p.scenarios_expected = j.at("scenarios").at("expected").get<std::size_t>();
  p.scenarios_finished = j.at("scenarios").at("finished").get<std::size_t>();
  p.search_groups_expected = j.at("search_groups").at("expected").get<std::size_t>();
  p.search_groups_finished = j.at("search_groups").at("finished").get<std::size_t>();
  return p;
}

ShardRecord record_of(const nlohmann::json& j) {
  ShardRecord r;
  r.format = j.at("format").get<int>();
  if (r.format > ShardRecord::kFormat) {
    throw Error(
        fmt::format("format {} is newer than this tcbench reads ({}); merge with the tcbench that wrote it",
                    r.format, ShardRecord::kFormat));
  }
  r.tcbench_version = j.at("tcbench_version").get<std::string>();
  r.program = j.value("program", std::string());
  r.program_version = j.value("program_version", std::string());
  r.suite_digest = j.at("suite_digest").get<std::string>();
  r.backend = j.value("backend", std::string());
  r.shard_count = j.at("shard_count").get<int>();
  r.shards = j.at("shards").get<std::vector<int>>();
  r.state = j.at("state").get<std::string>();
  r.incomplete_shards = j.value("incomplete_shards", std::vector<int>{});
  r.gaps = j.value("gaps", std::vector<std::string>{});
  r.progress = progress_of(j);
  r.suite_scenarios = j.at("suite").at("scenarios").get<std::size_t>();
  r.suite_search_groups = j.at("suite").at("search_groups").get<std::size_t>();
  const auto valid = [&](int k) { return k >= 1 && k <= r.shard_count; };
  if (r.shard_count < 1 || r.shards.empty() || !std::all_of(r.shards.begin(), r.shards.end(), valid) ||
      !std::all_of(r.incomplete_shards.begin(), r.incomplete_shards.end(), valid)) {
    throw Error(fmt::format("shards {} of {} are not valid", fmt::join(r.shards, ","), r.shard_count));
  }
  return r;
}

}  // namespace

std::string suite_digest(const SuiteSpec& spec, const std::vector<Scenario>& all) {
  std::vector<std::string> blocks;
  blocks.reserve(all.size());
  for (const auto& s : all) blocks.push_back(scenario_block(s));
  // Sorted: the order of [[system]] and [[terminal]] entries changes no row, only where it stands.
  std::sort(blocks.begin(), blocks.end());
  std::string text(kDigestVersion);
  for (const auto& b : blocks) text += b;
  return hex16(fnv1a64(text + studies_text(spec)));
}

ShardContents expected_in_shard(const std::vector<Scenario>& all, const std::vector<SearchGroup>& groups,
                                int index, int count) {
  const ShardPlan plan(all, groups, count);
  ShardContents out;
  for (const auto& s : plan.scenarios(index)) out.scenario_ids.push_back(s.id);
  for (const SearchGroup* g : plan.searches(index)) out.search_groups.push_back(*g);
  return out;
}

ShardProgress& ShardProgress::operator+=(const ShardProgress& other) {
  scenarios_expected += other.scenarios_expected;
  scenarios_finished += other.scenarios_finished;
  search_groups_expected += other.search_groups_expected;
  search_groups_finished += other.search_groups_finished;
  return *this;
}

ShardProgress shard_progress(const ShardContents& contents, const KnownOutcomes& known) {
  ShardProgress p;
  p.scenarios_expected = contents.scenario_ids.size();
  for (const auto& id : contents.scenario_ids) p.scenarios_finished += known.contains(id) ? 1 : 0;
  p.search_groups_expected = contents.search_groups.size();
  // replay_searches lists every task of every group in order: a group is finished when all of its
  // tasks reached their end (found a horizon, or a reference that did not converge).
  const std::vector<SearchRecord> records = replay_searches(contents.search_groups, known);
  std::size_t r = 0;
  for (const auto& g : contents.search_groups) {
    bool finished = true;
    for (std::size_t t = 0; t < g.tasks.size(); ++t, ++r) {
      finished = finished && (records[r].result || records[r].reference_failed);
    }
    p.search_groups_finished += finished ? 1 : 0;
  }
  return p;
}

void write_shard_record(const std::string& dir, const ShardRecord& r) {
  nlohmann::json j = {{"format", r.format},
                      {"tcbench_version", r.tcbench_version},
                      {"program", r.program},
                      {"program_version", r.program_version},
                      {"suite_digest", r.suite_digest},
                      {"backend", r.backend},
                      {"shard_count", r.shard_count},
                      {"shards", r.shards},
                      {"state", r.state},
                      {"incomplete_shards", r.incomplete_shards},
                      {"gaps", r.gaps}};
  j.update(progress_json(r.progress));
  j["suite"] = {{"scenarios", r.suite_scenarios}, {"search_groups", r.suite_search_groups}};
  replace_file_text(fs::path(dir) / kShardRecordFile, j.dump(2) + "\n");
}

ShardRecord read_shard_record(const std::string& dir) {
  const fs::path path = fs::path(dir) / kShardRecordFile;
  const auto text = read_file_text(path);
  if (!text) {
    throw Error(
        fmt::format("{}: no {}: written by an older tcbench, which did not record the suite and "
                    "shard of its output; rerun it with this tcbench",
                    dir, kShardRecordFile));
  }
  try {
    return record_of(nlohmann::json::parse(*text));
  } catch (const nlohmann::json::exception& e) {
    throw Error(fmt::format("{}: not a shard record ({})", path.string(), e.what()));
  } catch (const Error& e) {
    throw Error(fmt::format("{}: {}", path.string(), e.what()));
  }
}

std::string shards_text(const std::vector<int>& shards, int count) {
  if (shards.size() == 1) return fmt::format("shard {} of {}", shards.front(), count);
  std::string list;
  for (std::size_t i = 0; i < shards.size(); ++i) {
    list += (i == 0 ? "" : i + 1 == shards.size() ? " and " : ", ") + std::to_string(shards[i]);
  }
  return fmt::format("shards {} of {}", list, count);
}

}  // namespace tcbench
