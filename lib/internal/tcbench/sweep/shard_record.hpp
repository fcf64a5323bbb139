#pragma once
/// \file sweep/shard_record.hpp
/// The provenance record of an output directory, DIR/shard.json (docs/metrics.md): which suite it
/// belongs to (a content digest), which shards of it it holds, the tcbench and program that wrote it, and how
/// many of the scenarios and search groups those shards must hold are there. `tcbench run` writes it
/// when it starts (state "running") and again when it ends; `tcbench merge` checks its inputs by it
/// and writes one for the merged directory.
///
/// The digest (suite_digest) is FNV-1a 64, as 16 hex digits, of a text that holds what decides the
/// rows of the output tables and nothing else: the line "tcbench-suite-digest/1", then per scenario of
/// the expansion one line "scenario=ID SYSTEM TERMINAL PROFILE X0_INDEX" (the id hashes the scenario's
/// content, tcbench/suite/scenario.hpp; the labels, the profile's name and the initial state's index
/// are columns of results.csv), these lines sorted; then the [studies] min_horizon settings, every
/// [[report.horizon_match]] and every [[studies.curve]] (the inputs of horizons.csv and curves/), in
/// file order. Comments, whitespace, key order, the suite file's name or place, its name and
/// description, the [report] figures and notes, and the order of [[system]] and [[terminal]] entries do
/// not enter (the order of initial states does: it numbers them). A `--backend` override enters
/// through the ids, which hash a non-default back end.

#include <cstddef>
#include <string>
#include <vector>

#include "tcbench/suite/scenario.hpp"
#include "tcbench/suite/suite.hpp"
#include "tcbench/sweep/searches.hpp"

namespace tcbench {

/// Where an output directory keeps its record.
inline constexpr const char* kShardRecordFile = "shard.json";

/// 16 hex digits (see the file comment); `all` is expand(spec).
std::string suite_digest(const SuiteSpec& spec, const std::vector<Scenario>& all);

/// What shard `index` (0-based) of `count` must hold: its grid scenarios (in expansion order) and its
/// minimal-horizon search groups. The one place the record and `tcbench merge` ask how a suite is
/// cut (sweep/shard_plan.hpp, as `tcbench run` cuts it).
struct ShardContents {
  std::vector<std::string> scenario_ids;
  std::vector<SearchGroup> search_groups;
};
ShardContents expected_in_shard(const std::vector<Scenario>& all, const std::vector<SearchGroup>& groups,
                                int index, int count);

/// How much of a shard's contents is known: scenarios with a row, search groups whose every search
/// replays to its end from the known closed loops.
struct ShardProgress {
  std::size_t scenarios_expected = 0;
  std::size_t scenarios_finished = 0;
  std::size_t search_groups_expected = 0;
  std::size_t search_groups_finished = 0;

  [[nodiscard]] bool all_there() const {
    return scenarios_finished == scenarios_expected && search_groups_finished == search_groups_expected;
  }
  ShardProgress& operator+=(const ShardProgress& other);
};
ShardProgress shard_progress(const ShardContents& contents, const KnownOutcomes& known);

struct ShardRecord {
  /// The record's own format; a reader refuses a newer one.
  static constexpr int kFormat = 1;
  int format = kFormat;
  std::string tcbench_version;  ///< tcbench/version.hpp of the writer
  /// The program that ran the suite, as it declared itself (tcbench/program.hpp); both empty in the
  /// records of older runs. `tcbench run --resume` refuses a directory of another program or version
  /// (docs/robustness.md), `tcbench merge` shards of different ones.
  std::string program;
  std::string program_version;
  std::string suite_digest;
  /// The back end every profile was moved to by `tcbench run --backend` (empty: the suite's own), so
  /// that the suite copy expands to the scenarios that ran.
  std::string backend;
  int shard_count = 1;
  std::vector<int> shards{1};  ///< 1-based, ascending: {K} for `run --shard K/N`, the inputs' for a merge
  /// "running" (a run that has not ended: still running, or killed), "interrupted" (stopped by a
  /// signal or by crashing workers), "complete" (a run that ended, or a merge of complete shards),
  /// "partial" (a merge with --allow-partial of shards missing or incomplete).
  std::string state = "running";
  std::vector<int> incomplete_shards;  ///< a partial merge: the shards merged although incomplete
  /// What a partial merge lacks, one line each, as `tcbench merge --allow-partial` said it.
  std::vector<std::string> gaps;
  ShardProgress progress;  ///< over `shards`
  /// The whole suite's grid scenarios and search groups (over all `shard_count` shards).
  std::size_t suite_scenarios = 0;
  std::size_t suite_search_groups = 0;
};

/// Writes DIR/shard.json (replacing it in one rename, so a reader never sees half a record).
void write_shard_record(const std::string& dir, const ShardRecord& record);

/// Reads DIR/shard.json. Throws tcbench::Error "DIR: no shard.json (...)" when it is missing (an
/// output of an older tcbench), "DIR/shard.json: ..." when it is not a record this tcbench reads.
ShardRecord read_shard_record(const std::string& dir);

/// "shard 3 of 8", "shards 1, 2 and 4 of 8".
std::string shards_text(const std::vector<int>& shards, int count);

}  // namespace tcbench
