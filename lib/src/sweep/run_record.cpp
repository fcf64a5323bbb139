#include "sweep/run_record.hpp"

#include <fmt/format.h>

#include "tcbench/error.hpp"
#include "tcbench/program.hpp"
#include "tcbench/sweep/shard_record.hpp"
#include "tcbench/version.hpp"

namespace tcbench::detail {

ShardRecord write_run_record(const std::filesystem::path& dir, const SuiteSpec& spec,
                             const std::vector<Scenario>& all, const std::vector<SearchGroup>& searches,
                             const SweepOptions& options, const KnownOutcomes& known,
                             std::string_view state) {
  ShardRecord r;
  r.tcbench_version = std::string(kVersion);
  const ProgramInfo program = program_info();
  r.program = program.name;
  r.program_version = program.version;
  r.suite_digest = suite_digest(spec, all);
  r.backend = options.backend;
  r.shard_count = options.shard_count;
  r.shards = {options.shard_index + 1};
  r.state = std::string(state);
  r.progress =
      shard_progress(expected_in_shard(all, searches, options.shard_index, options.shard_count), known);
  r.suite_scenarios = all.size();
  r.suite_search_groups = searches.size();
  write_shard_record(dir.string(), r);
  return r;
}

void check_resumable_record(const std::filesystem::path& dir) {
  if (!std::filesystem::exists(dir / kShardRecordFile)) return;  // a tcbench older than shard.json: no record
  const ShardRecord r = read_shard_record(dir.string());
  const ProgramInfo me = program_info();
  // Older records name no program: then only the tcbench version can be told.
  const bool other_program = !r.program.empty() && (r.program != me.name || r.program_version != me.version);
  if (other_program || r.tcbench_version != kVersion) {
    const std::string them =
        other_program ? r.program + " " + r.program_version : "tcbench " + r.tcbench_version;
    const std::string us = other_program ? me.name + " " + me.version : "tcbench " + std::string(kVersion);
    throw Error(fmt::format(
        "{} was written by {}, not by this {}: --resume would mix their rows; resume it with that program or "
        "choose another --out",
        dir.string(), them, us));
  }
}

}  // namespace tcbench::detail
