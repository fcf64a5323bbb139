// tcbench slurm: the two batch scripts (an array of shards, a merge after them), checked as text,
// run as Slurm would run them (each array task with its SLURM_ARRAY_TASK_ID, then the merge) with
// the merged directory equal to an unsharded run, and submitted to a stand-in sbatch that records
// what it was asked. The real Slurm check is .ci/slurm.
#include <gtest/gtest.h>

#include <filesystem>

#include "tcbench/io/file_text.hpp"
#include "test_support.hpp"

namespace tcbench {
namespace {
namespace fs = std::filesystem;
using test::run_command;
using test::tcbench_binary;

// Riccati (threads) and few steps: the test runs the suite four times.
const char* kSuite = R"([suite]
name = "slurm-test"
steps = 30

[solver.default]
backend = "riccati"

[[system]]
name = "chen-allgower"
initial_states = [[-0.5, 0.5], [0.3, 0.2], [0.4, -0.3]]

[[terminal]]
name = "lqr"

[horizons]
list = [3, 6]
)";

std::string text_of(const std::string& path) {
  return read_file_text(path).value_or("<missing " + path + ">");
}

TEST(CliSlurm, DryRunWritesAnArrayOfShardsAndAMergeWithTheGivenOptions) {
  const test::TempDir dir("tcbench-slurm");
  const std::string suite = dir.write("suite.toml", kSuite);
  const auto r =
      run_command(tcbench_binary() + " slurm " + suite + " --shards 3 -c 2 --partition short --time 20:00" +
                      " --sbatch-option=--account=proj --backend ipopt --dry-run --out " + dir / "out",
                  true);
  ASSERT_EQ(r.exit_code, 0) << r.out;
  EXPECT_NE(r.out.find(suite + ": 6 scenarios in 6 units of work over 3 shards"), std::string::npos) << r.out;
  const std::string shards = text_of(dir / "out/slurm/shards.sbatch");
  for (const std::string& line : std::vector<std::string>{
           "#SBATCH --array=1-3\n", "#SBATCH --cpus-per-task=2\n", "#SBATCH --partition=short\n",
           "#SBATCH --time=20:00\n", "#SBATCH --account=proj\n",
           "#SBATCH --output=" + dir / "out/slurm/shard-%a.log\n"}) {
    EXPECT_NE(shards.find(line), std::string::npos) << line << " in\n" << shards;
  }
  EXPECT_NE(shards.find(" run '" + suite + "' --shard \"$SLURM_ARRAY_TASK_ID/3\" --out '" +
                        dir / "out/shards/shard-" + "'\"$SLURM_ARRAY_TASK_ID\" --resume --backend 'ipopt'\n"),
            std::string::npos)
      << shards;
  const std::string merge = text_of(dir / "out/slurm/merge.sbatch");
  EXPECT_NE(merge.find("#SBATCH --cpus-per-task=1\n"), std::string::npos) << merge;
  EXPECT_NE(merge.find("#SBATCH --partition=short\n"), std::string::npos) << merge;
  EXPECT_NE(merge.find(" merge '" + dir / "out/shards/shard-1" + "' '" + dir / "out/shards/shard-2" + "' '" +
                       dir / "out/shards/shard-3" + "' --out '" + dir / "out" + "'\n"),
            std::string::npos)
      << merge;
}

TEST(CliSlurm, TheScriptsRunAsSlurmWouldGiveTheUnshardedResults) {
  const test::TempDir dir("tcbench-slurm");
  const std::string suite = dir.write("suite.toml", kSuite);
  ASSERT_EQ(run_command(tcbench_binary() + " run " + suite + " -q --out " + dir / "whole").exit_code, 0);
  ASSERT_EQ(run_command(tcbench_binary() + " slurm " + suite + " --shards 3 --dry-run --out " + dir / "out")
                .exit_code,
            0);
  for (int k = 1; k <= 3; ++k) {
    const auto r = run_command("SLURM_ARRAY_TASK_ID=" + std::to_string(k) + " SLURM_CPUS_PER_TASK=1 bash " +
                                   dir / "out/slurm/shards.sbatch",
                               true);
    ASSERT_EQ(r.exit_code, 0) << r.out;
  }
  const auto merged = run_command("bash " + dir / "out/slurm/merge.sbatch", true);
  ASSERT_EQ(merged.exit_code, 0) << merged.out;
  EXPECT_EQ(test::results_without_timings(dir / "out"), test::results_without_timings(dir / "whole"));
  EXPECT_TRUE(fs::exists(dir / "out/report.md"));
  EXPECT_NE(text_of(dir / "out/shards/shard-2/environment.json").find("\"threads\": 1,"), std::string::npos);
}

TEST(CliSlurm, SubmitsTheArrayThenTheMergeAfterIt) {
  const test::TempDir dir("tcbench-slurm");
  const std::string suite = dir.write("suite.toml", kSuite);
  // A stand-in sbatch: records its arguments, answers job ids 41 and 42 the way --parsable does.
  fs::create_directories(dir / "bin");
  dir.write("bin/sbatch", "#!/bin/sh\necho \"$*\" >> " + dir / "calls" + "\nn=$(wc -l < " + dir / "calls" +
                              ")\necho \"$((40 + n));local\"\n");
  fs::permissions(dir / "bin/sbatch", fs::perms::owner_all);
  const std::string path = "PATH=" + dir / "bin" + ":$PATH ";
  const auto r = run_command(path + tcbench_binary() + " slurm " + suite + " --shards 2 --parsable --out " +
                             dir / "out");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  EXPECT_EQ(r.out, "41 42\n");
  // The stand-in sees the arguments after the shell's unquoting.
  EXPECT_EQ(text_of(dir / "calls"), "--parsable " + dir / "out/slurm/shards.sbatch" +
                                        "\n--parsable --dependency=afterok:41 " +
                                        dir / "out/slurm/merge.sbatch" + "\n");

  const auto human =
      run_command(path + tcbench_binary() + " slurm " + suite + " --shards 2 --out " + dir / "out", true);
  ASSERT_EQ(human.exit_code, 0) << human.out;
  EXPECT_NE(human.out.find("shards as Slurm job 43 (array 1-2, 1 CPU each), the merge as job 44"),
            std::string::npos)
      << human.out;
}

TEST(CliSlurm, ABadSuiteIsRefusedBeforeAnythingIsWrittenAndAMissingSbatchIsSaid) {
  const test::TempDir dir("tcbench-slurm");
  const std::string bad = dir.write("bad.toml", "[suite]\nname = \"x\"\nsteps = -3\n");
  const auto r = run_command(tcbench_binary() + " slurm " + bad + " --shards 2 --out " + dir / "out", true);
  EXPECT_EQ(r.exit_code, 2) << r.out;
  EXPECT_NE(r.out.find(bad + ":3:"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(dir / "out"));

  const std::string suite = dir.write("suite.toml", kSuite);
  const auto none = run_command(
      "PATH=/nonexistent " + tcbench_binary() + " slurm " + suite + " --shards 2 --out " + dir / "out2",
      true);
  EXPECT_EQ(none.exit_code, 1) << none.out;
  EXPECT_NE(none.out.find("tcbench: sbatch not found: is Slurm installed here?"), std::string::npos)
      << none.out;
  EXPECT_EQ(run_command(tcbench_binary() + " slurm " + suite + " --shards 0", true).exit_code, 2);
}

}  // namespace
}  // namespace tcbench
