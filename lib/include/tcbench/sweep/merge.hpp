#pragma once
/// \file sweep/merge.hpp
/// Joins the outputs of shards (`tcbench run --shard K/N`) into one output directory.

#include <memory>
#include <string>
#include <vector>

#include "tcbench/io/directory_lock.hpp"

namespace tcbench {

struct MergeSummary {
  std::size_t rows = 0;        ///< rows in the merged results.csv
  std::size_t duplicates = 0;  ///< identical rows seen in more than one input (kept once)
  /// `out` stays locked against other tcbench processes while this lives (the caller's report).
  std::shared_ptr<const DirectoryLock> lock;
};

/// Reads DIR/results.csv and DIR/certificates.csv of every input, checks that headers agree and that
/// a scenario id or a (system, terminal) certificate appearing twice has identical non-timing fields
/// (tcbench::Error naming both files otherwise), and writes `out` with results in the suite's
/// expansion order (from the first input's suite.toml), certificates, trajectories, suite.toml,
/// environment.json and horizons.csv. The caller rebuilds the report. Throws DirectoryInUse when
/// another process holds `out` (nothing in it changed); a directory `out` created here is removed
/// again when the merge fails.
MergeSummary merge_outputs(const std::vector<std::string>& inputs, const std::string& out);

}  // namespace tcbench
