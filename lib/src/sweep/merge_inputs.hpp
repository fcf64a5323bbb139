#pragma once
// The inputs of `tcbench merge`, checked before anything is joined: each locked against writers while
// it is read, each with its provenance record (tcbench/sweep/shard_record.hpp), all of one suite and
// one tcbench, every shard once, and what is missing or incomplete. Private.

#include <memory>
#include <string>
#include <vector>

#include "tcbench/io/csv.hpp"
#include "tcbench/io/directory_lock.hpp"
#include "tcbench/suite/scenario.hpp"
#include "tcbench/suite/suite.hpp"
#include "tcbench/sweep/searches.hpp"
#include "tcbench/sweep/shard_record.hpp"

namespace tcbench::detail {

struct MergeInput {
  std::string dir;
  std::unique_ptr<const DirectoryLock> lock;  ///< shared, held while the merge reads the directory
  ShardRecord record;
  CsvTable results;
};

/// The suite the inputs are shards of: an input's suite.toml with the recorded --backend.
/// Not copyable: the search groups point into `scenarios`.
struct MergedSuite {
  SuiteSpec spec;
  std::vector<Scenario> scenarios;
  std::vector<SearchGroup> searches;

  MergedSuite() = default;
  MergedSuite(const MergedSuite&) = delete;
  MergedSuite& operator=(const MergedSuite&) = delete;
};

struct CheckedInputs {
  std::vector<MergeInput> inputs;
  /// The input the suite is read from: the first with a suite.toml (a run killed before its end has
  /// none yet), whose suite.toml, notes.md and environment.json the merged directory gets.
  std::size_t suite_source = 0;
  std::unique_ptr<MergedSuite> suite;
  /// The merged directory's record: the shards present, "complete" or "partial", and `gaps`.
  ShardRecord record;
  /// What is missing or incomplete, one line each (empty for a complete merge).
  std::vector<std::string> gaps;
};

/// Locks (shared) and reads every input and checks it. Throws tcbench::Error with one line: an input
/// in use ("DIR is in use by pid ... (a shard still running?)"), without results.csv or shard.json,
/// of another tcbench version or suite, of another shard count, a shard given twice, and, unless
/// `allow_partial`, every missing or incomplete shard (the lines of `gaps`, joined by "; ").
CheckedInputs check_merge_inputs(const std::vector<std::string>& dirs, bool allow_partial);

}  // namespace tcbench::detail
