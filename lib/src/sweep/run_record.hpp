#pragma once
// The provenance record (tcbench/sweep/shard_record.hpp) of `tcbench run`: written when the run starts
// (state "running", which a killed run leaves behind) and when it ends. Private.

#include <filesystem>
#include <string_view>
#include <vector>

#include "tcbench/suite/scenario.hpp"
#include "tcbench/suite/suite.hpp"
#include "tcbench/sweep/searches.hpp"
#include "tcbench/sweep/shard_record.hpp"
#include "tcbench/sweep/sweeper.hpp"

namespace tcbench::detail {

/// Writes DIR/shard.json for the shard of `options`; `known` are the closed loops with a row in
/// results.csv, `state` "running", "interrupted" or "complete"; returns the record written.
ShardRecord write_run_record(const std::filesystem::path& dir, const SuiteSpec& spec,
                             const std::vector<Scenario>& all, const std::vector<SearchGroup>& searches,
                             const SweepOptions& options, const KnownOutcomes& known, std::string_view state);

/// --resume: throws tcbench::Error with one line when DIR/shard.json says that another program, another
/// version of it (tcbench/program.hpp) or another tcbench wrote DIR, whose rows would then mix with this
/// run's. A directory without a record (a tcbench older than shard.json) passes.
void check_resumable_record(const std::filesystem::path& dir);

}  // namespace tcbench::detail
