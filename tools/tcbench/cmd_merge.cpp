// tcbench merge DIR... --out DIR: joins shard outputs and rebuilds the report; exits 3 when the merged
// results hold rows without a result (error, crashed), as `run` does.
#include <fmt/format.h>

#include "cli_common.hpp"
#include "plural.hpp"
#include "tcbench/io/results_schema.hpp"
#include "tcbench/report/report.hpp"
#include "tcbench/sweep/merge.hpp"

namespace tcbench::cli {

Runner add_merge_command(CLI::App& app) {
  struct Args {
    std::vector<std::string> inputs;
    std::string out;
    bool allow_partial = false;
  };
  auto a = std::make_shared<Args>();
  auto* cmd =
      app.add_subcommand("merge", "Join the outputs of shards (tcbench run --shard K/N) into one report");
  cmd->add_option("inputs", a->inputs, "Shard output directories")->required();
  cmd->add_option("--out", a->out, "Merged output directory")->required();
  cmd->add_flag("--allow-partial", a->allow_partial,
                "Merge although shards are missing or incomplete (the report says what lacks)");
  return [a] {
    const MergeSummary s = merge_outputs(a->inputs, a->out, MergeOptions{a->allow_partial});
    const ReportResult r = write_report(a->out, ReportOptions{});
    for (const auto& gap : s.gaps) fmt::print(stderr, "{}: partial merge: {}\n", program_name(), gap);
    fmt::print(stderr, "merged {} ({}) into {}\n", counted(s.rows, "row", "rows"),
               counted(s.duplicates, "identical duplicate", "identical duplicates"), r.report_path);
    // As for `run`: the merged results say whether every scenario ran to a result (exit status 3 if not).
    std::size_t errors = 0, crashed = 0;
    for (const auto& [status, n] : r.status_counts) {
      if (status == to_string(ScenarioStatus::kError)) errors = n;
      if (status == to_string(ScenarioStatus::kCrashed)) crashed = n;
    }
    if (errors + crashed == 0) return kExitOk;
    fmt::print(stderr, "{}\n",
               no_result_line(
                   errors, crashed, r.scenarios, a->out,
                   fmt::format("rerun them with {} run --resume in their shard's directory, then merge again",
                               program_name())));
    return kExitScenariosFailed;
  };
}

}  // namespace tcbench::cli
