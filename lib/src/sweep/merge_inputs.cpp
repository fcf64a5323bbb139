#include "sweep/merge_inputs.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <set>

#include "tcbench/error.hpp"
#include "tcbench/ocp/ocp_backend.hpp"

namespace tcbench::detail {
namespace fs = std::filesystem;
namespace {

// "a", "a and b", "a, b and c".
std::string listed(const std::vector<std::string>& items) {
  std::string out;
  for (std::size_t i = 0; i < items.size(); ++i)
    out += (i == 0 ? "" : i + 1 == items.size() ? " and " : ", ") + items[i];
  return out;
}

std::string count_text(std::size_t n, const char* what) {
  return fmt::format("{} {}{}", n, what, n == 1 ? "" : "s");
}

// Locked first, so that a shard still being written is refused before any of it is read.
MergeInput open_input(const std::string& dir) {
  if (!fs::exists(fs::path(dir) / "results.csv")) throw Error(fmt::format("{}: no results.csv here", dir));
  MergeInput in;
  in.dir = dir;
  try {
    in.lock = std::make_unique<const DirectoryLock>(dir, LockMode::kShared);
  } catch (const DirectoryInUse& e) {
    throw Error(fmt::format("{} is in use by {} (a shard still running?); merge it once that has finished",
                            dir, e.holder().empty() ? "another tcbench" : e.holder()));
  }
  in.record = read_shard_record(dir);
  in.results = read_csv_file((fs::path(dir) / "results.csv").string());
  return in;
}

// One tcbench version, one program version and one suite (the same scenarios, on the same back ends).
void check_same_origin(const std::vector<MergeInput>& inputs) {
  const MergeInput& first = inputs.front();
  for (const MergeInput& in : inputs) {
    const ShardRecord& a = first.record;
    const ShardRecord& b = in.record;
    if (b.tcbench_version != a.tcbench_version) {
      throw Error(
          fmt::format("{} was written by tcbench {}, {} by tcbench {}; merge shards of one tcbench version",
                      in.dir, b.tcbench_version, first.dir, a.tcbench_version));
    }
    if (b.program != a.program || b.program_version != a.program_version) {
      throw Error(fmt::format("{} was written by {} {}, {} by {} {}; merge shards of one program version",
                              in.dir, b.program, b.program_version, first.dir, a.program, a.program_version));
    }
    if (b.backend != a.backend) {
      const auto ran = [](const std::string& backend) {
        return backend.empty() ? std::string("without --backend") : "with --backend " + backend;
      };
      throw Error(fmt::format("{} ran {}, {} {}; merge shards of one run", in.dir, ran(b.backend), first.dir,
                              ran(a.backend)));
    }
    if (b.suite_digest != a.suite_digest) {
      throw Error(
          fmt::format("{} holds another suite than {} (suite digest {} vs {}); merge shards of one suite",
                      in.dir, first.dir, b.suite_digest, a.suite_digest));
    }
  }
}

// The shard count most inputs have (the first input's among equals); the others are named.
int shard_count(const std::vector<MergeInput>& inputs) {
  std::map<int, std::size_t> votes;
  for (const MergeInput& in : inputs) ++votes[in.record.shard_count];
  int count = inputs.front().record.shard_count;
  for (const MergeInput& in : inputs) {
    if (votes[in.record.shard_count] > votes[count]) count = in.record.shard_count;
  }
  std::vector<std::string> odd;
  for (const MergeInput& in : inputs) {
    if (in.record.shard_count != count)
      odd.push_back(fmt::format("{} is {}", in.dir, shards_text(in.record.shards, in.record.shard_count)));
  }
  if (!odd.empty()) {
    throw Error(fmt::format("{}, the other{} of {}", listed(odd), votes[count] == 1 ? "" : "s", count));
  }
  return count;
}

// Which input holds each shard; a shard in two inputs is refused (which of them would be right?).
std::map<int, std::size_t> holders(const std::vector<MergeInput>& inputs, int count) {
  std::map<int, std::vector<std::size_t>> by_shard;
  for (std::size_t i = 0; i < inputs.size(); ++i) {
    for (const int k : inputs[i].record.shards) by_shard[k].push_back(i);
  }
  std::vector<std::string> twice;
  std::map<int, std::size_t> out;
  for (const auto& [k, at] : by_shard) {
    out[k] = at.front();
    if (at.size() == 1) continue;
    std::vector<std::string> dirs;
    for (const std::size_t i : at) dirs.push_back(inputs[i].dir);
    twice.push_back(fmt::format("shard {} of {} given {}: {}", k, count,
                                at.size() == 2 ? std::string("twice") : fmt::format("{} times", at.size()),
                                listed(dirs)));
  }
  if (!twice.empty()) throw Error(fmt::format("{}", fmt::join(twice, "; ")));
  return out;
}

// The first input with a suite copy (a run killed early has none yet), or the first one.
std::size_t suite_source(const std::vector<MergeInput>& inputs) {
  for (std::size_t i = 0; i < inputs.size(); ++i) {
    if (fs::exists(fs::path(inputs[i].dir) / "suite.toml")) return i;
  }
  return 0;
}

// An input's suite copy, expanded as its run expanded it; its digest must be the recorded one.
std::unique_ptr<MergedSuite> load_suite(const MergeInput& in) {
  const fs::path path = fs::path(in.dir) / "suite.toml";
  if (!fs::exists(path)) {
    throw Error(fmt::format(
        "{}: no suite.toml (the suite's copy, which merge needs to know the shards' scenarios)", in.dir));
  }
  auto suite = std::make_unique<MergedSuite>();
  suite->spec = parse_suite_file(path.string(), SuiteOrigin::kOutputCopy);
  if (!in.record.backend.empty()) {
    const auto backend = parse_ocp_backend(in.record.backend);
    if (!backend) {
      throw Error(fmt::format("{}/{}: unknown backend '{}'", in.dir, kShardRecordFile, in.record.backend));
    }
    for (auto& p : suite->spec.solver_profiles) p.settings.backend = *backend;
  }
  suite->scenarios = expand(suite->spec, /*force=*/true);
  suite->searches = plan_searches(suite->spec, suite->scenarios);
  const std::string digest = suite_digest(suite->spec, suite->scenarios);
  if (digest != in.record.suite_digest) {
    throw Error(
        fmt::format("{} expands to another suite than its {} records (digest {} vs {}): edited, or "
                    "expanded otherwise by this tcbench than by the one that ran it",
                    path.string(), kShardRecordFile, digest, in.record.suite_digest));
  }
  return suite;
}

KnownOutcomes outcomes_of(const CsvTable& results) {
  KnownOutcomes known;
  for (const auto& r : read_result_records(results)) known[r.scenario_id] = outcome_of(r);
  return known;
}

// "30 scenarios", "30 scenarios, 2 search groups": what a suite with searches counts as well.
std::string contents_text(const ShardProgress& p, bool searching) {
  std::string out = count_text(p.scenarios_expected, "scenario");
  if (searching) out += ", " + count_text(p.search_groups_expected, "search group");
  return out;
}

// Empty when shard `k` of `in` holds everything and its run ended; else the line that says what lacks.
std::string shard_gap(const MergeInput& in, int k, int count, const ShardProgress& p, bool searching) {
  const ShardRecord& r = in.record;
  const bool incomplete_here =
      std::find(r.incomplete_shards.begin(), r.incomplete_shards.end(), k) != r.incomplete_shards.end();
  const bool ended = r.state == "complete" || (r.state == "partial" && !incomplete_here);
  if (p.all_there() && ended) return {};
  // A merged input cannot be resumed: its shard's own output can.
  const std::string hint =
      r.shards.size() > 1 ? "merge that shard's own output instead" : "interrupted? rerun it with --resume";
  if (p.all_there()) {
    return fmt::format("shard {} of {} is incomplete: its run in {} did not end ({} says '{}'; {})", k, count,
                       in.dir, kShardRecordFile, r.state, hint);
  }
  std::string what =
      fmt::format("{} of {}", p.scenarios_finished, count_text(p.scenarios_expected, "scenario"));
  if (searching && p.search_groups_finished < p.search_groups_expected) {
    what += fmt::format(" and {} of {}", p.search_groups_finished,
                        count_text(p.search_groups_expected, "search group"));
  }
  return fmt::format("shard {} of {} is incomplete: {} in {} ({})", k, count, what, in.dir, hint);
}

// The merged directory's record before its shards are counted: the inputs' suite, version, back end.
ShardRecord merged_record(const ShardRecord& input, int count, const MergedSuite& suite) {
  ShardRecord r;
  r.tcbench_version = input.tcbench_version;
  r.program = input.program;
  r.program_version = input.program_version;
  r.suite_digest = input.suite_digest;
  r.backend = input.backend;
  r.shard_count = count;
  r.shards.clear();
  r.suite_scenarios = suite.scenarios.size();
  r.suite_search_groups = suite.searches.size();
  return r;
}

}  // namespace

CheckedInputs check_merge_inputs(const std::vector<std::string>& dirs, bool allow_partial) {
  CheckedInputs out;
  for (const auto& d : dirs) out.inputs.push_back(open_input(d));
  check_same_origin(out.inputs);
  const int count = shard_count(out.inputs);
  const std::map<int, std::size_t> held = holders(out.inputs, count);
  out.suite_source = suite_source(out.inputs);
  out.suite = load_suite(out.inputs[out.suite_source]);
  const MergedSuite& suite = *out.suite;
  const bool searching = !suite.searches.empty();
  std::vector<KnownOutcomes> known;
  for (const MergeInput& in : out.inputs) known.push_back(outcomes_of(in.results));

  out.record = merged_record(out.inputs.front().record, count, suite);
  ShardRecord& r = out.record;
  std::vector<int> missing;
  ShardProgress lost;
  std::vector<std::string> incomplete;
  for (int k = 1; k <= count; ++k) {
    const ShardContents contents = expected_in_shard(suite.scenarios, suite.searches, k - 1, count);
    const auto at = held.find(k);
    if (at == held.end()) {
      missing.push_back(k);
      lost += shard_progress(contents, {});
      continue;
    }
    r.shards.push_back(k);
    const ShardProgress p = shard_progress(contents, known[at->second]);
    r.progress += p;
    if (std::string gap = shard_gap(out.inputs[at->second], k, count, p, searching); !gap.empty()) {
      r.incomplete_shards.push_back(k);
      incomplete.push_back(std::move(gap));
    }
  }
  if (!missing.empty())
    out.gaps.push_back(
        fmt::format("{} missing ({})", shards_text(missing, count), contents_text(lost, searching)));
  out.gaps.insert(out.gaps.end(), incomplete.begin(), incomplete.end());
  r.state = out.gaps.empty() ? "complete" : "partial";
  r.gaps = out.gaps;
  if (!out.gaps.empty() && !allow_partial) throw Error(fmt::format("{}", fmt::join(out.gaps, "; ")));
  return out;
}

}  // namespace tcbench::detail
