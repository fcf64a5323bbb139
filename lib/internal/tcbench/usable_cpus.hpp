#pragma once
/// \file usable_cpus.hpp
/// How many CPUs this process may keep busy, and which limit says so: the default job count of a
/// sweep. std::thread::hardware_concurrency() counts the machine's CPUs and ignores every limit a
/// scheduler puts on a process, so a one-CPU Slurm task on a 64-core node would start 64 jobs.
///
/// The limits read, each only when present:
///   * the affinity mask (sched_getaffinity): the CPUs the kernel lets this process run on, as set
///     by taskset, numactl, Slurm's task/affinity or a container runtime's --cpuset-cpus;
///   * the cgroup CPU quota: cgroup v2 `cpu.max` ("QUOTA PERIOD", or "max") of this process's
///     cgroup and of each ancestor, and cgroup v1 `cpu.cfs_quota_us` / `cpu.cfs_period_us`; a quota
///     of q CPUs counts as ceil(q) (a quota of 1.5 keeps two jobs busy 75% of the time, which beats
///     one job busy all of it), at least 1;
///   * SLURM_CPUS_PER_TASK: what Slurm granted the task (set by sbatch/srun -c).
/// The count is the smallest of them, and never below 1; with none present it is the hardware count.

#include <optional>
#include <string>
#include <vector>

namespace tcbench {

/// One limit found, e.g. {"affinity mask", 1, "CPUs {0}"}.
struct CpuLimit {
  std::string name;    ///< "hardware threads", "affinity mask", "cgroup cpu.max", "SLURM_CPUS_PER_TASK", ...
  int cpus = 0;        ///< the CPUs it allows (>= 1)
  std::string detail;  ///< where it was read and what it said, for environment.json

  friend bool operator==(const CpuLimit&, const CpuLimit&) = default;
};

struct UsableCpus {
  int count = 1;  ///< the smallest limit, at least 1
  /// Every limit found, the hardware count first.
  std::vector<CpuLimit> limits;
  /// Values that looked like a limit but could not be read (e.g. "SLURM_CPUS_PER_TASK='two' is not a
  /// positive integer"); they do not limit the count.
  std::vector<std::string> ignored;

  /// The names of the limits that set `count` (every one equal to it, in the order of `limits`, e.g.
  /// "affinity mask, SLURM_CPUS_PER_TASK" for a Slurm task), or "default" when none is known.
  [[nodiscard]] std::string chosen_by() const;
};

/// What usable_cpus() reads, as values, so that the rule can be tested without the process's limits.
struct CpuReadings {
  int hardware_threads = 0;          ///< 0: unknown
  std::optional<int> affinity_cpus;  ///< CPUs in the affinity mask
  std::string affinity_detail;       ///< e.g. "CPUs 0-3"
  /// cgroup quota files found, each as {path, text}: cgroup v2 cpu.max files (text "QUOTA PERIOD" or
  /// "max PERIOD"), and cgroup v1 cfs pairs given as one text "QUOTA PERIOD" under the quota's path.
  std::vector<std::pair<std::string, std::string>> cgroup_quotas;
  std::optional<std::string> slurm_cpus_per_task;  ///< the variable's text when set
};

/// The rule above applied to `readings`.
UsableCpus usable_cpus_from(const CpuReadings& readings);

/// The limits of the calling process (the affinity mask of the calling thread, which a new thread
/// inherits), read now.
CpuReadings read_cpu_readings();

/// usable_cpus_from(read_cpu_readings()).
UsableCpus usable_cpus();

}  // namespace tcbench
