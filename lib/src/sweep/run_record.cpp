#include "sweep/run_record.hpp"

#include "tcbench/sweep/shard_record.hpp"
#include "tcbench/version.hpp"

namespace tcbench::detail {

void write_run_record(const std::filesystem::path& dir, const SuiteSpec& spec,
                      const std::vector<Scenario>& all, const std::vector<SearchGroup>& searches,
                      const SweepOptions& options, const KnownOutcomes& known, std::string_view state) {
  ShardRecord r;
  r.tcbench_version = std::string(kVersion);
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
}

}  // namespace tcbench::detail
