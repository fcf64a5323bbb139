#include "tcbench/report/environment.hpp"

#include <fmt/format.h>
#include <oneapi/tbb/version.h>
#include <sys/utsname.h>
#include <Eigen/Core>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>
#include <sstream>
#include <string_view>
#include <thread>
#include <utility>

#include "io/process.hpp"
#include "report/executable_identity.hpp"
#include "tcbench/allocation_settings.hpp"
#include "tcbench/error.hpp"
#include "tcbench/io/file_text.hpp"
#include "tcbench/program.hpp"

namespace tcbench {
namespace {

std::string trim(std::string_view s) {
  const auto first = s.find_first_not_of(" \t\r\n");
  if (first == std::string_view::npos) return {};
  const auto last = s.find_last_not_of(" \t\r\n");
  return std::string(s.substr(first, last - first + 1));
}

// Standard output of `command` when it exits with status 0, nothing otherwise.
std::optional<std::string> command_output(const std::string& command) {
  CommandResult r = run_command(command, CapturedOutput::kStdout);
  if (!r.succeeded()) return std::nullopt;
  return std::move(r.output);
}

// A system file's text, empty when it is missing (the environment then records nothing for it).
std::string read_text(const std::string& path) { return read_file_text(path).value_or(std::string()); }

// Value of the first "KEY : value" line of a /proc/cpuinfo-like text.
std::string colon_field(const std::string& text, std::string_view key) {
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    const auto colon = line.find(':');
    if (colon == std::string::npos) continue;
    if (trim(std::string_view(line).substr(0, colon)) == key)
      return trim(std::string_view(line).substr(colon + 1));
  }
  return {};
}

// PRETTY_NAME of an os-release text, unquoted.
std::string os_release_name(const std::string& text) {
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    constexpr std::string_view kKey = "PRETTY_NAME=";
    if (line.rfind(kKey, 0) != 0) continue;
    std::string v = trim(std::string_view(line).substr(kKey.size()));
    if (v.size() >= 2 && (v.front() == '"' || v.front() == '\'') && v.back() == v.front())
      v = v.substr(1, v.size() - 2);
    return v;
  }
  return {};
}

// Version of an installed Debian package, or "".
std::string dpkg_version(const std::string& package) {
  const auto out =
      command_output("dpkg-query -W -f '${db:Status-Status} ${Version}' " + shell_quote(package));
  if (!out) return {};
  constexpr std::string_view kInstalled = "installed ";
  if (out->rfind(kInstalled, 0) != 0) return {};
  return trim(std::string_view(*out).substr(kInstalled.size()));
}

std::string default_source_dir() {
#ifdef TCBENCH_SOURCE_DIR
  return TCBENCH_SOURCE_DIR;
#else
  std::error_code ec;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) return ".";
  return exe.parent_path().string();
#endif
}

std::string compiler_name() {
#if defined(__clang__)
  return fmt::format("clang {}.{}.{}", __clang_major__, __clang_minor__, __clang_patchlevel__);
#elif defined(__GNUC__)
  return fmt::format("gcc {}.{}.{}", __GNUC__, __GNUC_MINOR__, __GNUC_PATCHLEVEL__);
#else
  return "unknown";
#endif
}

std::string tbb_version_text() {
  std::string header = fmt::format("{}.{}.{}", TBB_VERSION_MAJOR, TBB_VERSION_MINOR, TBB_VERSION_PATCH);
  const char* runtime = TBB_runtime_version();
  if (runtime != nullptr && header != runtime) header += fmt::format(" (runtime {})", runtime);
  return header;
}

// --- JSON ------------------------------------------------------------------------------------

void read_string(const nlohmann::json& j, const char* key, std::string& out) {
  const auto it = j.find(key);
  if (it == j.end()) return;
  if (!it->is_string()) throw Error(fmt::format("'{}' must be a string", key));
  out = it->get<std::string>();
}

void read_bool(const nlohmann::json& j, const char* key, bool& out) {
  const auto it = j.find(key);
  if (it == j.end()) return;
  if (!it->is_boolean()) throw Error(fmt::format("'{}' must be true or false", key));
  out = it->get<bool>();
}

// A count in [0, max]; the default bound is what a count of threads or CPUs can be.
template <typename Int>
void read_int(const nlohmann::json& j, const char* key, Int& out, long long max = 1'000'000'000) {
  const auto it = j.find(key);
  if (it == j.end()) return;
  if (!it->is_number_integer()) throw Error(fmt::format("'{}' must be an integer", key));
  const auto v = it->get<long long>();
  if (v < 0 || v > max)
    throw Error(fmt::format("'{}' must lie in [0, {:g}], got {}", key, static_cast<double>(max), v));
  out = static_cast<Int>(v);
}

void read_strings(const nlohmann::json& j, const char* key, std::vector<std::string>& out) {
  const auto it = j.find(key);
  if (it == j.end()) return;
  const auto is_string = [](const nlohmann::json& e) { return e.is_string(); };
  if (!it->is_array() || !std::all_of(it->begin(), it->end(), is_string)) {
    throw Error(fmt::format("'{}' must be an array of strings", key));
  }
  out = it->get<std::vector<std::string>>();
}

// "cpu_limits": [{"name": ..., "cpus": ..., "detail": ...}, ...]
void read_cpu_limits(const nlohmann::json& j, std::vector<CpuLimit>& out) {
  const auto it = j.find("cpu_limits");
  if (it == j.end()) return;
  if (!it->is_array()) throw Error("'cpu_limits' must be an array of objects");
  out.clear();
  for (const auto& e : *it) {
    if (!e.is_object()) throw Error("'cpu_limits' must be an array of objects");
    CpuLimit l;
    read_string(e, "name", l.name);
    read_int(e, "cpus", l.cpus);
    read_string(e, "detail", l.detail);
    out.push_back(std::move(l));
  }
}

Environment parse_environment(const nlohmann::json& j) {
  if (!j.is_object()) throw Error("an environment manifest must be a JSON object");
  Environment e;
  read_string(j, "git_commit", e.git_commit);
  read_bool(j, "git_dirty", e.git_dirty);
  read_string(j, "compiler", e.compiler);
  read_string(j, "compiler_version", e.compiler_version);
  read_string(j, "build_type", e.build_type);
  read_bool(j, "optimized", e.optimized);
  read_bool(j, "assertions", e.assertions);
  read_string(j, "eigen_version", e.eigen_version);
  read_string(j, "tbb_version", e.tbb_version);
  read_string(j, "fmt_version", e.fmt_version);
  read_string(j, "ipopt_version", e.ipopt_version);
  read_string(j, "mumps_version", e.mumps_version);
  read_string(j, "cpu_model", e.cpu_model);
  read_int(j, "hardware_threads", e.hardware_threads);
  read_string(j, "os", e.os);
  read_string(j, "os_release", e.os_release);
  read_int(j, "threads", e.threads);
  read_int(j, "worker_processes", e.worker_processes);
  read_string(j, "jobs_chosen_by", e.jobs_chosen_by);
  read_cpu_limits(j, e.cpu_limits);
  read_string(j, "timing_mode", e.timing_mode);
  read_strings(j, "backends", e.backends);
  read_string(j, "allocation", e.allocation);
  read_string(j, "program", e.program);
  read_string(j, "program_version", e.program_version);
  read_string(j, "executable", e.executable);
  read_int(j, "executable_size", e.executable_size, std::numeric_limits<long long>::max());
  read_string(j, "executable_build_id", e.executable_build_id);
  read_string(j, "executable_fnv1a64", e.executable_fnv1a64);
  return e;
}

// What ran: the program as it declared itself and the file it runs from (git_commit names only
// tcbench's own tree, not a user's program).
void add_program(Environment& e) {
  const ProgramInfo program = program_info();
  e.program = program.name;
  e.program_version = program.version;
  const detail::ExecutableIdentity exe = detail::this_executable();
  e.executable = exe.path;
  e.executable_size = exe.size;
  e.executable_build_id = exe.build_id;
  e.executable_fnv1a64 = exe.fnv1a64;
}

}  // namespace

std::string ipopt_version() {
#ifdef TCBENCH_IPOPT_VERSION
  return TCBENCH_IPOPT_VERSION;
#else
  if (std::string v = dpkg_version("coinor-libipopt1v5"); !v.empty()) return v;
  if (const auto out = command_output("pkg-config --modversion ipopt")) return trim(*out);
  return {};
#endif
}

std::string mumps_version() {
  if (std::string v = dpkg_version("libmumps-seq-5.5"); !v.empty()) return v;
  std::istringstream maps(read_text("/proc/self/maps"));
  std::string line;
  constexpr std::string_view kPrefix = "libdmumps_seq-";
  while (std::getline(maps, line)) {
    const auto slash = line.rfind('/');
    if (slash == std::string::npos) continue;
    const std::string file = line.substr(slash + 1);
    if (file.rfind(kPrefix, 0) != 0) continue;
    const auto so = file.find(".so", kPrefix.size());
    if (so == std::string::npos) continue;
    return fmt::format("{} ({})", file.substr(kPrefix.size(), so - kPrefix.size()), file);
  }
  return {};
}

Environment collect_environment(int threads, std::string timing_mode, const EnvironmentOptions& options) {
  Environment e;
  const std::string source_dir = options.source_dir.empty() ? default_source_dir() : options.source_dir;
  if (const auto head = command_output("git -C " + shell_quote(source_dir) + " rev-parse HEAD")) {
    e.git_commit = trim(*head);
    if (const auto status = command_output("git -C " + shell_quote(source_dir) +
                                           " status --porcelain --untracked-files=no")) {
      e.git_dirty = !trim(*status).empty();
    }
  }
  e.compiler = compiler_name();
#ifdef __VERSION__
  e.compiler_version = __VERSION__;
#endif
  e.build_type = options.build_type;
#ifdef TCBENCH_BUILD_TYPE
  if (e.build_type.empty()) e.build_type = TCBENCH_BUILD_TYPE;
#endif
  if (e.build_type.empty()) e.build_type = "unknown";
#ifdef __OPTIMIZE__
  e.optimized = true;
#endif
#ifndef NDEBUG
  e.assertions = true;
#endif
  e.eigen_version = fmt::format("{}.{}.{}", EIGEN_WORLD_VERSION, EIGEN_MAJOR_VERSION, EIGEN_MINOR_VERSION);
  e.tbb_version = tbb_version_text();
  e.fmt_version = fmt::format("{}.{}.{}", FMT_VERSION / 10000, FMT_VERSION / 100 % 100, FMT_VERSION % 100);
  e.ipopt_version = ipopt_version();
  e.mumps_version = mumps_version();
  e.cpu_model = colon_field(read_text("/proc/cpuinfo"), "model name");
  e.hardware_threads = std::thread::hardware_concurrency();
  utsname u{};
  if (uname(&u) == 0) e.os = fmt::format("{} {} {}", u.sysname, u.release, u.machine);
  e.os_release = os_release_name(read_text("/etc/os-release"));
  e.threads = threads;
  e.timing_mode = std::move(timing_mode);
  e.allocation = allocation_settings();
  add_program(e);
  return e;
}

namespace {

nlohmann::json cpu_limits_json(const std::vector<CpuLimit>& limits) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& l : limits) out.push_back({{"name", l.name}, {"cpus", l.cpus}, {"detail", l.detail}});
  return out;
}

}  // namespace

void to_json(nlohmann::json& j, const Environment& e) {
  j = nlohmann::json{
      {"git_commit", e.git_commit},
      {"git_dirty", e.git_dirty},
      {"compiler", e.compiler},
      {"compiler_version", e.compiler_version},
      {"build_type", e.build_type},
      {"optimized", e.optimized},
      {"assertions", e.assertions},
      {"eigen_version", e.eigen_version},
      {"tbb_version", e.tbb_version},
      {"fmt_version", e.fmt_version},
      {"ipopt_version", e.ipopt_version},
      {"mumps_version", e.mumps_version},
      {"cpu_model", e.cpu_model},
      {"hardware_threads", e.hardware_threads},
      {"os", e.os},
      {"os_release", e.os_release},
      {"threads", e.threads},
      {"worker_processes", e.worker_processes},
      {"jobs_chosen_by", e.jobs_chosen_by},
      {"cpu_limits", cpu_limits_json(e.cpu_limits)},
      {"timing_mode", e.timing_mode},
      {"backends", e.backends},
      {"allocation", e.allocation},
      {"program", e.program},
      {"program_version", e.program_version},
      {"executable", e.executable},
      {"executable_size", e.executable_size},
      {"executable_build_id", e.executable_build_id},
      {"executable_fnv1a64", e.executable_fnv1a64},
  };
}

void from_json(const nlohmann::json& j, Environment& env) {
  try {
    env = parse_environment(j);
  } catch (const Error& e) {
    throw Error(fmt::format("environment: {}", e.what()));
  }
}

void write_environment_file(const std::string& path, const Environment& env) {
  const nlohmann::json j = env;
  write_file_text(path, j.dump(2) + '\n');
}

Environment read_environment_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(fmt::format("{}: cannot read file ({})", path, std::strerror(errno)));
  std::ostringstream text;
  text << in.rdbuf();
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text.str());
  } catch (const nlohmann::json::exception& e) {
    throw Error(fmt::format("{}: not valid JSON ({})", path, e.what()));
  }
  try {
    return parse_environment(j);
  } catch (const Error& e) {
    throw Error(fmt::format("{}: {}", path, e.what()));
  }
}

}  // namespace tcbench
