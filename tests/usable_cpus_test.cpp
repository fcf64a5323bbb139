// The default job count: the smallest CPU limit of the process (affinity mask, cgroup quota,
// SLURM_CPUS_PER_TASK), tested on given readings and, through the binary, under taskset and a Slurm
// variable: the sweep then runs that many jobs, says why in environment.json, and TBB prints nothing.
#include "tcbench/usable_cpus.hpp"

#include <gtest/gtest.h>
#include <sched.h>

#include <nlohmann/json.hpp>

#include "tcbench/io/file_text.hpp"
#include "test_support.hpp"

namespace tcbench {
namespace {
using test::run_command;
using test::tcbench_binary;

TEST(UsableCpus, TheSmallestLimitPresentSetsTheCount) {
  CpuReadings r;
  r.hardware_threads = 64;
  EXPECT_EQ(usable_cpus_from(r).count, 64);
  EXPECT_EQ(usable_cpus_from(r).chosen_by(), "hardware threads");

  r.affinity_cpus = 64;
  EXPECT_EQ(usable_cpus_from(r).chosen_by(), "hardware threads, affinity mask")
      << "every limit equal to the count";
  r.affinity_cpus = 8;
  r.affinity_detail = "CPUs 0-7";
  EXPECT_EQ(usable_cpus_from(r).count, 8);
  EXPECT_EQ(usable_cpus_from(r).chosen_by(), "affinity mask");

  r.cgroup_quotas = {{"/sys/fs/cgroup/a/b/cpu.max", "max 100000"},
                     {"/sys/fs/cgroup/a/cpu.max", "350000 100000"}};
  const UsableCpus q = usable_cpus_from(r);
  EXPECT_EQ(q.count, 4) << "a quota of 3.5 CPUs counts as 4";
  EXPECT_EQ(q.chosen_by(), "cgroup cpu.max");
  EXPECT_EQ(q.limits.size(), 3U) << "'max' is no limit";

  r.slurm_cpus_per_task = "1";
  const UsableCpus s = usable_cpus_from(r);
  EXPECT_EQ(s.count, 1);
  EXPECT_EQ(s.chosen_by(), "SLURM_CPUS_PER_TASK");
  ASSERT_EQ(s.limits.size(), 4U);
  EXPECT_EQ(s.limits.front().name, "hardware threads");
  EXPECT_EQ(s.limits.back().detail, "1");
}

TEST(UsableCpus, CgroupV1QuotasAndSmallQuotasCountAtLeastOne) {
  CpuReadings r;
  r.hardware_threads = 16;
  r.cgroup_quotas = {{"/sys/fs/cgroup/cpu,cpuacct/docker/cpu.cfs_quota_us", "20000 100000"}};
  const UsableCpus u = usable_cpus_from(r);
  EXPECT_EQ(u.count, 1);
  EXPECT_EQ(u.chosen_by(), "cgroup cpu.cfs_quota_us");
  r.cgroup_quotas = {{"/sys/fs/cgroup/cpu/cpu.cfs_quota_us", "-1 100000"}};
  EXPECT_EQ(usable_cpus_from(r).count, 16) << "v1's -1 is no limit";
}

TEST(UsableCpus, UnreadableValuesAreIgnoredAndSaid) {
  CpuReadings r;
  r.hardware_threads = 4;
  r.slurm_cpus_per_task = "two";
  r.cgroup_quotas = {{"/sys/fs/cgroup/cpu.max", "garbage"}};
  const UsableCpus u = usable_cpus_from(r);
  EXPECT_EQ(u.count, 4);
  ASSERT_EQ(u.ignored.size(), 2U);
  EXPECT_NE(u.ignored[0].find("/sys/fs/cgroup/cpu.max"), std::string::npos) << u.ignored[0];
  EXPECT_EQ(u.ignored[1], "SLURM_CPUS_PER_TASK='two' is not a positive integer");
  EXPECT_EQ(usable_cpus_from(CpuReadings{}).count, 1) << "nothing known: one job";
  EXPECT_EQ(usable_cpus_from(CpuReadings{}).chosen_by(), "default");
}

TEST(UsableCpus, ThisProcessesMaskIsRead) {
  cpu_set_t set;
  CPU_ZERO(&set);
  ASSERT_EQ(sched_getaffinity(0, sizeof set, &set), 0);
  const CpuReadings r = read_cpu_readings();
  ASSERT_TRUE(r.affinity_cpus.has_value());
  EXPECT_EQ(*r.affinity_cpus, CPU_COUNT(&set));
  EXPECT_LE(usable_cpus().count, CPU_COUNT(&set));
}

// A tiny suite on each back end: Ipopt (worker processes) and Riccati (threads).
std::string tiny_suite(const test::TempDir& dir, const std::string& backend) {
  return dir.write("suite-" + backend + ".toml", R"([suite]
name = "cpus-test"
steps = 30

[solver.default]
backend = ")" + backend + R"("

[[system]]
name = "chen-allgower"
initial_states = [[-0.5, 0.5], [0.3, 0.2]]

[[terminal]]
name = "lqr"

[horizons]
list = [5, 8]
)");
}

struct Ran {
  nlohmann::json environment;
  std::string output;  // stdout and stderr
};

Ran run_in(const test::TempDir& dir, const std::string& prefix, const std::string& backend,
           const std::string& out, const std::string& flags = "") {
  const auto r = run_command(
      prefix + " " + tcbench_binary() + " run " + tiny_suite(dir, backend) + " -q --out " + dir / out + flags,
      true);
  EXPECT_EQ(r.exit_code, 0) << r.out;
  return {nlohmann::json::parse(read_file_text(dir / out + "/environment.json").value_or("{}")), r.out};
}

TEST(UsableCpusCli, AOneCpuMaskRunsOneJobAndTbbSaysNothing) {
  const test::TempDir dir("tcbench-cpus");
  for (const std::string backend : {"ipopt", "riccati"}) {
    const Ran r = run_in(dir, "env -u SLURM_CPUS_PER_TASK taskset -c 0", backend, "mask-" + backend);
    EXPECT_EQ(r.environment.value("threads", 0), 1) << backend;
    EXPECT_EQ(r.environment.value("jobs_chosen_by", ""), "affinity mask") << backend;
    EXPECT_EQ(r.environment.value("worker_processes", -1), backend == "ipopt" ? 1 : 0) << backend;
    EXPECT_EQ(r.output.find("TBB"), std::string::npos) << r.output;
  }
}

TEST(UsableCpusCli, SlurmsGrantSetsTheCountAndAnExplicitJobCountWinsWithoutTbbWarnings) {
  const test::TempDir dir("tcbench-cpus");
  const Ran slurm = run_in(dir, "SLURM_CPUS_PER_TASK=1", "ipopt", "slurm");
  EXPECT_EQ(slurm.environment.value("threads", 0), 1);
  // With a mask of one CPU (a one-CPU machine) both say so.
  const std::string chosen = slurm.environment.value("jobs_chosen_by", "");
  EXPECT_TRUE(chosen.ends_with("SLURM_CPUS_PER_TASK")) << chosen;
  bool listed = false;
  for (const auto& l : slurm.environment["cpu_limits"])
    listed = listed || l.value("name", "") == "SLURM_CPUS_PER_TASK";
  EXPECT_TRUE(listed) << slurm.environment.dump();

  // More jobs than CPUs, asked for: honoured, and TBB does not warn about its own limit.
  const Ran more = run_in(dir, "env -u SLURM_CPUS_PER_TASK taskset -c 0", "riccati", "more", " --jobs 3");
  EXPECT_EQ(more.environment.value("threads", 0), 3);
  EXPECT_EQ(more.environment.value("jobs_chosen_by", ""), "requested");
  EXPECT_EQ(more.output.find("TBB"), std::string::npos) << more.output;
}

}  // namespace
}  // namespace tcbench
