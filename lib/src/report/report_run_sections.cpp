// The sections about the run as a whole: the environment and the suite.
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <filesystem>

#include "report/report_sections.hpp"
#include "tcbench/report/markdown.hpp"

namespace tcbench::detail {

std::string fenced(const std::string& text, std::string_view info) {
  std::size_t longest = 0;
  std::size_t run = 0;
  for (const char ch : text) {
    run = ch == '`' ? run + 1 : 0;
    longest = std::max(longest, run);
  }
  const std::string fence(std::max<std::size_t>(3, longest + 1), '`');
  std::string out = fence + std::string(info) + "\n" + text;
  if (!text.empty() && text.back() != '\n') out += '\n';
  out += fence + "\n";
  return out;
}

std::string code_or_na(const std::string& s) {
  return s.empty() ? std::string(kNotAvailable) : markdown_code(s);
}

std::string text_or_na(const std::string& s) {
  return s.empty() ? std::string(kNotAvailable) : markdown_escape(s);
}

namespace {

std::string timing_sentence(const std::optional<Environment>& env) {
  std::string s =
      "Solve times are wall-clock times per closed-loop step. In a parallel run they include contention "
      "between the worker threads (cores, memory bandwidth) and the time spent waiting for the MUMPS lock "
      "(MUMPS is not thread-safe, so its calls are serialised; `mumps_wait_s` in results.csv gives each "
      "scenario's waiting). `tcbench run --timing` measures with one thread, which gives contention-free "
      "numbers for comparison.";
  if (env && env->worker_processes > 0) {
    s += fmt::format(
        " The timings below were measured with {} worker process{} in parallel: Ipopt solved in processes of "
        "their own, so no scenario waited for the MUMPS lock.",
        env->worker_processes, env->worker_processes == 1 ? "" : "es");
  } else if (env && env->threads > 0) {
    s += env->threads == 1
             ? " The timings below were measured with one thread."
             : fmt::format(" The timings below were measured with {} threads in parallel.", env->threads);
  }
  return s;
}

MarkdownTable environment_table(const Environment& e) {
  MarkdownTable t({{"item"}, {"value"}});
  // A user's program is not tcbench's commit: its name, version and file say what ran (older
  // manifests record neither).
  if (!e.program.empty()) t.add_row({"program", markdown_code(e.program + " " + e.program_version)});
  if (!e.executable.empty()) {
    // The file's name only: its directory is the machine's (environment.json has the whole path).
    const std::string name = std::filesystem::path(e.executable).filename().string();
    std::string exe = fmt::format("{} ({} bytes", markdown_code(name), e.executable_size);
    if (!e.executable_build_id.empty()) exe += ", build id " + markdown_code(e.executable_build_id);
    t.add_row({"executable", exe + ")"});
  }
  std::string commit = code_or_na(e.git_commit);
  if (!e.git_commit.empty() && e.git_dirty) commit += " (with uncommitted changes)";
  t.add_row({"git commit", commit});
  t.add_row({"compiler", text_or_na(e.compiler)});
  t.add_row(
      {"build type", fmt::format("{} ({}, assertions {})", text_or_na(e.build_type),
                                 e.optimized ? "optimised" : "not optimised", e.assertions ? "on" : "off")});
  t.add_row({"Eigen", text_or_na(e.eigen_version)});
  t.add_row({"TBB", text_or_na(e.tbb_version)});
  t.add_row({"fmt", text_or_na(e.fmt_version)});
  t.add_row({"Ipopt", text_or_na(e.ipopt_version)});
  t.add_row({"MUMPS", text_or_na(e.mumps_version)});
  t.add_row({"CPU", text_or_na(e.cpu_model)});
  t.add_row({"hardware threads", fmt::format("{}", e.hardware_threads)});
  std::string os = text_or_na(e.os);
  if (!e.os_release.empty()) os += " (" + markdown_escape(e.os_release) + ")";
  t.add_row({"OS", os});
  // Why this many: a Slurm task, a container's quota or taskset may allow fewer than the hardware.
  t.add_row({"threads", e.jobs_chosen_by.empty()
                            ? fmt::format("{}", e.threads)
                            : fmt::format("{} ({})", e.threads, markdown_escape(e.jobs_chosen_by))});
  if (e.worker_processes > 0) t.add_row({"worker processes", fmt::format("{}", e.worker_processes)});
  t.add_row({"timing mode", code_or_na(e.timing_mode)});
  if (!e.backends.empty()) {
    std::vector<std::string> names;
    for (const auto& b : e.backends) names.push_back(markdown_code(b));
    t.add_row({"OCP back ends", fmt::format("{}", fmt::join(names, ", "))});
  }
  // It changes the timings by a quarter (docs/allocation.md); older manifests do not say.
  if (!e.allocation.empty()) t.add_row({"memory allocation", text_or_na(e.allocation)});
  return t;
}

}  // namespace

std::string environment_section(const ReportContext& c) {
  std::string out = "## Environment\n\n";
  if (!c.in.environment) {
    out += "environment.json not found.\n\n";
  } else {
    out += environment_table(*c.in.environment).render() + "\n";
  }
  return out + timing_sentence(c.in.environment) + "\n\n";
}

std::string suite_section(const ReportContext& c) {
  std::string out = "## Suite\n\n";
  if (!c.in.suite_text) return out + "suite.toml not found.\n\n";
  return out + fenced(*c.in.suite_text, "toml") + "\n";
}

}  // namespace tcbench::detail
