#pragma once
/// \file sweep/merge.hpp
/// Joins the outputs of shards (`tcbench run --shard K/N`) into one output directory, which then has
/// the files an unsharded run of the suite has (timing columns aside). docs/distributed.md says what
/// it checks.

#include <memory>
#include <string>
#include <vector>

#include "tcbench/io/directory_lock.hpp"

namespace tcbench {

struct MergeOptions {
  /// Merge what is there when shards are missing or incomplete (MergeSummary::gaps says what lacks),
  /// instead of refusing.
  bool allow_partial = false;
};

struct MergeSummary {
  std::size_t rows = 0;        ///< rows in the merged results.csv
  std::size_t duplicates = 0;  ///< identical rows seen in more than one input (kept once)
  /// What a partial merge lacks, one line each ("shard 3 of 8 missing (30 scenarios)"); empty when
  /// every shard was there and complete.
  std::vector<std::string> gaps;
  /// `out` stays locked against other tcbench processes while this lives (the caller's report).
  std::shared_ptr<const DirectoryLock> lock;
};

/// Checks the inputs first (sweep/merge_inputs.hpp: each read under a shared lock, each with its
/// DIR/shard.json, one suite and one tcbench, every shard once, none missing or incomplete unless
/// `allow_partial`), then joins them: results.csv by scenario id, in the suite's expansion order;
/// certificates.csv and quadratic_parts.csv by (system, terminal) and row, with the union of their
/// columns, in the suite's order; curves, trajectories and terminal files by name. A row or file in
/// two inputs must agree on every non-timing value both have (a column one input lacks is no
/// difference). Writes `out` with those, suite.toml, notes.md, environment.json (the first input's),
/// horizons.csv and out/shard.json (the shards merged, and the gaps). The caller rebuilds the report.
/// Throws tcbench::Error with one line naming the files for any of these problems, DirectoryInUse when
/// another process holds `out` (nothing in it changed); a directory `out` created here is removed again
/// when the merge fails.
MergeSummary merge_outputs(const std::vector<std::string>& inputs, const std::string& out,
                           const MergeOptions& options = {});

}  // namespace tcbench
