// tcbench merge DIR... --out DIR: joins shard outputs and rebuilds the report.
#include <fmt/format.h>

#include "cli_common.hpp"
#include "tcbench/report/report.hpp"
#include "tcbench/sweep/merge.hpp"

namespace tcbench::cli {

Runner add_merge_command(CLI::App& app) {
  struct Args {
    std::vector<std::string> inputs;
    std::string out;
  };
  auto a = std::make_shared<Args>();
  auto* cmd =
      app.add_subcommand("merge", "Join the outputs of shards (tcbench run --shard K/N) into one report");
  cmd->add_option("inputs", a->inputs, "Shard output directories")->required();
  cmd->add_option("--out", a->out, "Merged output directory")->required();
  return [a] {
    const MergeSummary s = merge_outputs(a->inputs, a->out);
    const ReportResult r = write_report(a->out, ReportOptions{});
    fmt::print(stderr, "merged {} rows ({} identical duplicates) into {}\n", s.rows, s.duplicates,
               r.report_path);
    return kExitOk;
  };
}

}  // namespace tcbench::cli
