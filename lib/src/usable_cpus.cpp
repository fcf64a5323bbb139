#include "tcbench/usable_cpus.hpp"

#include <fmt/format.h>
#include <sched.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <thread>

#include "tcbench/io/file_text.hpp"

namespace tcbench {
namespace fs = std::filesystem;
namespace {

std::optional<long long> parse_integer(std::string_view text) {
  long long v = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec != std::errc() || end != text.data() + text.size()) return std::nullopt;
  return v;
}

std::string trimmed(std::string_view s) {
  const auto first = s.find_first_not_of(" \t\r\n");
  if (first == std::string_view::npos) return {};
  return std::string(s.substr(first, s.find_last_not_of(" \t\r\n") - first + 1));
}

// "QUOTA PERIOD" (cgroup v2 cpu.max, or the v1 pair): the CPUs it allows, nullopt for no limit
// ("max", or v1's -1), or an error text.
struct Quota {
  std::optional<int> cpus;
  std::string error;
};

Quota parse_quota(const std::string& text) {
  std::istringstream in(text);
  std::string quota, period, rest;
  if (!(in >> quota >> period) || (in >> rest)) return {std::nullopt, "expected 'QUOTA PERIOD'"};
  if (quota == "max" || quota == "-1") return {};
  const auto q = parse_integer(quota);
  const auto p = parse_integer(period);
  if (!q || !p || *q <= 0 || *p <= 0) return {std::nullopt, "expected positive integers or 'max'"};
  const double cpus = std::ceil(static_cast<double>(*q) / static_cast<double>(*p));
  return {static_cast<int>(std::clamp(cpus, 1.0, 1e6)), {}};
}

// "0-3,8,10-11" for a sorted list of CPU numbers.
std::string cpu_ranges(const std::vector<int>& cpus) {
  std::string out;
  for (std::size_t i = 0; i < cpus.size();) {
    std::size_t j = i;
    while (j + 1 < cpus.size() && cpus[j + 1] == cpus[j] + 1) ++j;
    if (!out.empty()) out += ',';
    out += j == i ? fmt::format("{}", cpus[i]) : fmt::format("{}-{}", cpus[i], cpus[j]);
    i = j + 1;
  }
  return out;
}

void read_affinity(CpuReadings& r) {
  // A dynamically sized set: a fixed cpu_set_t covers only 1024 CPUs.
  for (int n = 1024; n <= (1 << 20); n *= 2) {
    cpu_set_t* set = CPU_ALLOC(n);
    if (set == nullptr) return;
    const std::size_t size = CPU_ALLOC_SIZE(n);
    CPU_ZERO_S(size, set);
    if (sched_getaffinity(0, size, set) == 0) {
      std::vector<int> cpus;
      for (int c = 0; c < n; ++c) {
        if (CPU_ISSET_S(c, size, set)) cpus.push_back(c);
      }
      CPU_FREE(set);
      if (!cpus.empty()) {
        r.affinity_cpus = static_cast<int>(cpus.size());
        r.affinity_detail = "CPUs " + cpu_ranges(cpus);
      }
      return;
    }
    CPU_FREE(set);
    if (errno != EINVAL) return;  // EINVAL: the set is smaller than the kernel's; try a larger one
  }
}

// The directories from `leaf` up to `root` (both included, leaf first).
std::vector<fs::path> up_to(const fs::path& root, const std::string& relative) {
  std::vector<fs::path> dirs;
  fs::path rel = fs::path(relative).relative_path();
  while (true) {
    dirs.push_back(root / rel);
    if (rel.empty()) break;
    rel = rel.parent_path();
  }
  return dirs;
}

void read_cgroup_quotas(CpuReadings& r) {
  const std::string self = read_file_text("/proc/self/cgroup").value_or(std::string());
  std::istringstream in(self);
  std::string line;
  while (std::getline(in, line)) {
    // "ID:CONTROLLERS:PATH"; cgroup v2 is "0::PATH".
    const auto a = line.find(':');
    const auto b = a == std::string::npos ? a : line.find(':', a + 1);
    if (b == std::string::npos) continue;
    const std::string controllers = line.substr(a + 1, b - a - 1);
    const std::string path = line.substr(b + 1);
    if (controllers.empty()) {
      for (const auto& dir : up_to("/sys/fs/cgroup", path)) {
        if (auto text = read_file_text((dir / "cpu.max").string()))
          r.cgroup_quotas.emplace_back((dir / "cpu.max").string(), trimmed(*text));
      }
      continue;
    }
    std::istringstream names(controllers);
    std::string name;
    bool has_cpu = false;
    while (std::getline(names, name, ',')) has_cpu = has_cpu || name == "cpu";
    if (!has_cpu) continue;
    for (const auto& dir : up_to(fs::path("/sys/fs/cgroup") / controllers, path)) {
      const auto quota = read_file_text((dir / "cpu.cfs_quota_us").string());
      const auto period = read_file_text((dir / "cpu.cfs_period_us").string());
      if (quota && period)
        r.cgroup_quotas.emplace_back((dir / "cpu.cfs_quota_us").string(),
                                     trimmed(*quota) + " " + trimmed(*period));
    }
  }
}

}  // namespace

std::string UsableCpus::chosen_by() const {
  std::string names;
  for (const auto& l : limits) {
    if (l.cpus == count) names += (names.empty() ? "" : ", ") + l.name;
  }
  return names.empty() ? "default" : names;
}

UsableCpus usable_cpus_from(const CpuReadings& r) {
  UsableCpus u;
  if (r.hardware_threads > 0)
    u.limits.push_back({"hardware threads", r.hardware_threads, "std::thread::hardware_concurrency()"});
  if (r.affinity_cpus && *r.affinity_cpus > 0)
    u.limits.push_back({"affinity mask", *r.affinity_cpus, r.affinity_detail});
  for (const auto& [path, text] : r.cgroup_quotas) {
    const Quota q = parse_quota(text);
    const std::string name = path.ends_with("cpu.max") ? "cgroup cpu.max" : "cgroup cpu.cfs_quota_us";
    if (!q.error.empty()) {
      u.ignored.push_back(fmt::format("{}: '{}': {}", path, text, q.error));
    } else if (q.cpus) {
      u.limits.push_back({name, *q.cpus, fmt::format("{}: {}", path, text)});
    }
  }
  if (r.slurm_cpus_per_task) {
    const auto v = parse_integer(trimmed(*r.slurm_cpus_per_task));
    if (v && *v > 0 && *v <= 1'000'000) {
      u.limits.push_back({"SLURM_CPUS_PER_TASK", static_cast<int>(*v), *r.slurm_cpus_per_task});
    } else {
      u.ignored.push_back(
          fmt::format("SLURM_CPUS_PER_TASK='{}' is not a positive integer", *r.slurm_cpus_per_task));
    }
  }
  u.count = 0;
  for (const auto& l : u.limits) u.count = u.count == 0 ? l.cpus : std::min(u.count, l.cpus);
  u.count = std::max(u.count, 1);
  return u;
}

CpuReadings read_cpu_readings() {
  CpuReadings r;
  r.hardware_threads = static_cast<int>(std::thread::hardware_concurrency());
  read_affinity(r);
  read_cgroup_quotas(r);
  if (const char* slurm = std::getenv("SLURM_CPUS_PER_TASK")) r.slurm_cpus_per_task = slurm;
  return r;
}

UsableCpus usable_cpus() { return usable_cpus_from(read_cpu_readings()); }

}  // namespace tcbench
