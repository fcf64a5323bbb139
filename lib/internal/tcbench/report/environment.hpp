#pragma once
/// \file report/environment.hpp
/// The environment manifest of a run (DIR/environment.json): where the numbers came from.
///
/// collect_environment() never fails: whatever cannot be found is left empty (or 0). Sources:
///   * git_commit, git_dirty: `git -C SOURCE_DIR rev-parse HEAD` and
///     `git -C SOURCE_DIR status --porcelain --untracked-files=no` (popen, stderr discarded).
///     SOURCE_DIR is EnvironmentOptions::source_dir, else the compile definition TCBENCH_SOURCE_DIR
///     of this file when the build sets one, else the directory of the running executable (a build
///     directory inside the source tree, as with the CMake presets, finds the tree's commit).
///   * compiler, compiler_version: the compiler of the library (__clang_* / __GNUC_* and __VERSION__).
///   * build_type: EnvironmentOptions::build_type, else the compile definition TCBENCH_BUILD_TYPE,
///     else "unknown". `optimized` (__OPTIMIZE__) and `assertions` (!NDEBUG) are always recorded,
///     as compiled into the library.
///   * eigen_version, tbb_version, fmt_version: the headers the library was compiled with
///     (EIGEN_*_VERSION, TBB_VERSION_MAJOR/MINOR/PATCH plus the runtime TBB_runtime_version() when it
///     differs, FMT_VERSION).
///   * ipopt_version, mumps_version: see ipopt_version() and mumps_version().
///   * cpu_model: the first "model name" of /proc/cpuinfo; hardware_threads:
///     std::thread::hardware_concurrency(); os: uname() "SYSNAME RELEASE MACHINE"; os_release:
///     PRETTY_NAME of /etc/os-release.
///   * threads, timing_mode: as given by the caller (the sweeper's thread count and timing mode);
///     worker_processes, jobs_chosen_by, cpu_limits: set by the sweeper after collection.
///   * backends: left empty; the sweeper sets the OCP back ends of the run's solver profiles.
///   * allocation: allocation_settings() (tcbench/allocation_settings.hpp), what this process applied.
///   * program, program_version: program_info() (tcbench/program.hpp), what the running program
///     declared ("tcbench" and tcbench's version for the stock one).
///   * executable, executable_size, executable_build_id, executable_fnv1a64: the running file
///     (/proc/self/exe): its path, its size in bytes, the NT_GNU_BUILD_ID note the linker wrote (hex,
///     as `readelf -n` prints it; empty without one) and FNV-1a 64 over its bytes (16 hex digits), so
///     that a user's program, which git_commit does not describe, is named by its own file.

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "tcbench/usable_cpus.hpp"

namespace tcbench {

struct Environment {
  std::string git_commit;        ///< 40 hex digits, or empty when the source tree is not a git work tree
  bool git_dirty = false;        ///< tracked files differ from git_commit (false when git_commit is empty)
  std::string compiler;          ///< e.g. "gcc 12.2.0", "clang 14.0.6"
  std::string compiler_version;  ///< the compiler's __VERSION__ string
  std::string build_type;        ///< e.g. "Release", or "unknown"
  bool optimized = false;        ///< the library was compiled with optimisation (__OPTIMIZE__)
  bool assertions = false;       ///< the library was compiled without NDEBUG
  std::string eigen_version;     ///< e.g. "3.4.0"
  std::string tbb_version;       ///< e.g. "2021.8.0"
  std::string fmt_version;       ///< e.g. "9.1.0"
  std::string ipopt_version;     ///< see ipopt_version()
  std::string mumps_version;     ///< see mumps_version()
  std::string cpu_model;         ///< e.g. "AMD EPYC 7B13"
  unsigned hardware_threads = 0;
  std::string os;            ///< e.g. "Linux 6.1.0-18-amd64 x86_64"
  std::string os_release;    ///< e.g. "Debian GNU/Linux 12 (bookworm)"
  int threads = 0;           ///< worker threads of the run
  int worker_processes = 0;  ///< worker processes that solved its Ipopt scenarios (0: none, older runs)
  /// How `threads` was chosen: "requested" (SweepOptions::jobs, `--jobs`), "timing mode", or the name
  /// of the CPU limit that set the default (usable_cpus.hpp, e.g. "SLURM_CPUS_PER_TASK"); empty in
  /// manifests of older runs.
  std::string jobs_chosen_by;
  /// The CPU limits this process found (usable_cpus.hpp), the hardware count first; empty in
  /// manifests of older runs.
  std::vector<CpuLimit> cpu_limits;
  std::string timing_mode;  ///< the sweeper's timing mode (free text, echoed in the report)
  /// The OCP back ends ("ipopt", "riccati") of the run's solver profiles, in the profiles' order, each
  /// once; empty in manifests of older runs.
  std::vector<std::string> backends;
  /// The malloc settings of the run (allocation_settings.hpp); empty in manifests of older runs.
  std::string allocation;
  /// The program as it declared itself (tcbench/program.hpp); empty in manifests of older runs.
  std::string program;
  std::string program_version;
  /// The executable that ran (see the file comment); empty (0) in manifests of older runs.
  std::string executable;
  std::uint64_t executable_size = 0;
  std::string executable_build_id;
  std::string executable_fnv1a64;

  friend bool operator==(const Environment&, const Environment&) = default;
};

struct EnvironmentOptions {
  std::string source_dir;  ///< where to ask git; empty: see the file comment
  std::string build_type;  ///< CMAKE_BUILD_TYPE of the build; empty: see the file comment
};

/// Collects the manifest of this process. Never throws for anything it cannot find out.
Environment collect_environment(int threads, std::string timing_mode, const EnvironmentOptions& options = {});

/// The Ipopt version, chosen at run time because only lib/src/ocp/ipopt_solver.cpp may include Ipopt
/// headers: the compile definition TCBENCH_IPOPT_VERSION of this library when the build sets one
/// (e.g. from `pkg-config --modversion ipopt`), else `dpkg-query -W -f '${Version}'
/// coinor-libipopt1v5` (the Debian package of the shared library actually loaded, e.g.
/// "3.11.9-2.3+b1"), else `pkg-config --modversion ipopt`, else "".
std::string ipopt_version();

/// The MUMPS version: `dpkg-query -W -f '${Version}' libmumps-seq-5.5` (e.g. "5.5.1-1"), else the
/// version in the soname of a libdmumps_seq library mapped into this process (/proc/self/maps,
/// e.g. "5.5 (libdmumps_seq-5.5.so)"), else "".
std::string mumps_version();

/// nlohmann::json conversion (found by ADL: `nlohmann::json j = env;`, `j.get<Environment>()`).
/// to_json writes every field under its member name. from_json ignores unknown keys and leaves
/// missing ones at their defaults (manifests of older runs still load); a non-object or a key of
/// the wrong type throws tcbench::Error naming the key.
void to_json(nlohmann::json& j, const Environment& env);
void from_json(const nlohmann::json& j, Environment& env);

/// Writes to_json(env) as indented JSON (2 spaces, trailing newline). Throws IoError (naming the
/// system's reason) when the file cannot be written.
void write_environment_file(const std::string& path, const Environment& env);

/// Reads a manifest written by write_environment_file. Throws Error "PATH: ..." when the file cannot
/// be read, is not JSON, or fails from_json.
Environment read_environment_file(const std::string& path);

}  // namespace tcbench
