#include "tcbench/report/report.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <map>

#include "report/report_sections.hpp"
#include "tcbench/io/file_text.hpp"
#include "tcbench/report/markdown.hpp"

namespace tcbench {
namespace {

using detail::ReportContext;

std::string plots_summary(const ReportContext& c) {
  if (!c.options.plots) return "Plots: not rendered (plotting disabled); the report is otherwise complete.\n";
  if (!c.gnuplot_available()) {
    return fmt::format(
        "Plots: skipped, gnuplot was not found ({}); the report is otherwise complete. The data and "
        "scripts are in plots/ (`gnuplot NAME.gp` there renders NAME.svg).\n",
        markdown_code(c.options.gnuplot.empty() ? std::string("gnuplot") : c.options.gnuplot));
  }
  std::size_t rendered = 0;
  std::size_t failed = 0;
  for (const auto& p : c.plots) {
    rendered += p.status == PlotStatus::kRendered ? 1 : 0;
    failed += p.status == PlotStatus::kFailed ? 1 : 0;
  }
  std::string s = fmt::format("Plots: {} rendered with gnuplot", rendered);
  if (failed > 0) s += fmt::format(", {} failed (see below)", failed);
  return s + ".\n";
}

void count_statuses(const ReportContext& c, ReportResult& result) {
  result.scenarios = c.in.results.size();
  std::map<ScenarioStatus, std::size_t> counts;
  for (const auto& r : c.in.results) {
    ++counts[r.status];
    if (r.status != ScenarioStatus::kConverged) ++result.failures;
  }
  for (const auto s : kScenarioStatuses)
    result.status_counts.emplace_back(std::string(to_string(s)), counts[s]);
}

std::string title_of(const ReportContext& c) {
  std::string title = c.options.title;
  if (title.empty() && c.in.suite) title = c.in.suite->name;
  if (title.empty()) {
    std::filesystem::path absolute = std::filesystem::absolute(c.dir).lexically_normal();
    if (absolute.filename().empty()) absolute = absolute.parent_path();  // "DIR/"
    title = absolute.filename().string();
  }
  return title.empty() ? "sweep" : title;
}

std::string search_groups_text(const ShardRecord& r, std::size_t groups) {
  return r.suite_search_groups == 0 ? std::string() : fmt::format(" and {} search groups", groups);
}

// What part of the suite results.csv holds (shard.json): nothing for a whole suite that is complete.
std::string coverage(const ReportContext& c) {
  if (!c.in.shard) return {};
  const ShardRecord& r = *c.in.shard;
  const ShardProgress& p = r.progress;
  const bool whole = r.shards.size() == static_cast<std::size_t>(r.shard_count);
  if (whole && r.state == "complete") return {};
  if (r.state == "partial") {
    std::string out = fmt::format(
        "**Partial merge** (`tcbench merge --allow-partial`) of {}: {} of the suite's {} scenarios{} are "
        "here; every table and figure below covers only those. Missing:\n\n",
        shards_text(r.shards, r.shard_count), p.scenarios_finished, r.suite_scenarios,
        search_groups_text(r, r.suite_search_groups));
    for (const auto& gap : r.gaps) out += "* " + markdown_escape(gap) + "\n";
    return out + "\n";
  }
  std::string out;
  if (!whole) {
    out = fmt::format("This is {} of the suite: {} of its {} scenarios{} (`tcbench merge` joins the shards).",
                      shards_text(r.shards, r.shard_count), p.scenarios_expected, r.suite_scenarios,
                      search_groups_text(r, p.search_groups_expected));
  }
  if (r.state != "complete") {
    const std::string groups = r.suite_search_groups == 0
                                   ? std::string()
                                   : fmt::format(" and {} of its {} search groups", p.search_groups_finished,
                                                 p.search_groups_expected);
    out += fmt::format(
        "{}**Incomplete**: {} of the run's {} scenarios{} finished (the run is {}; `tcbench run "
        "--resume` completes it).",
        out.empty() ? "" : " ", p.scenarios_finished, p.scenarios_expected, groups, markdown_escape(r.state));
  }
  return out + "\n\n";
}

// The head: title, description, the status table, what part of the suite it holds, the plot outcome
// and the notes.
std::string head(const ReportContext& c, const ReportResult& result) {
  std::string out = fmt::format("# tcbench report: {}\n\n", markdown_escape(title_of(c)));
  if (c.in.suite && !c.in.suite->description.empty())
    out += markdown_escape(c.in.suite->description) + "\n\n";
  out += fmt::format("{} scenario{} in results.csv, {} not converged.\n\n", result.scenarios,
                     result.scenarios == 1 ? "" : "s", result.failures);
  MarkdownTable status({{"status"}, {"scenarios", Align::kRight}});
  for (const auto& [s, n] : result.status_counts) status.add_row({markdown_code(s), fmt::format("{}", n)});
  status.add_row({"total", fmt::format("{}", result.scenarios)});
  out += status.render() + "\n";
  out += coverage(c);
  out += plots_summary(c) + "\n";
  if (!c.notes.empty()) {
    out += "Notes:\n\n";
    for (const auto& n : c.notes) out += "* " + markdown_escape(n) + "\n";
    out += "\n";
  }
  return out;
}

}  // namespace

ReportResult write_report(const std::string& dir, const ReportOptions& options) {
  return write_report(dir, read_report_inputs(dir), options);
}

ReportResult write_report(const std::string& dir, ReportInputs inputs, const ReportOptions& options) {
  ReportContext c(dir, options, std::move(inputs));
  ReportResult result;
  count_statuses(c, result);
  // The body first (it renders the plots), then the head, which summarises the plot outcome.
  std::string body = detail::environment_section(c) + detail::suite_section(c);
  for (const auto& s : detail::report_systems(c.in)) body += detail::system_section(c, s);
  body += detail::curves_section(c);
  if (c.in.notes_text) body += *c.in.notes_text + "\n\n";
  std::string out = head(c, result) + body;
  while (out.size() >= 2 && out[out.size() - 1] == '\n' && out[out.size() - 2] == '\n') out.pop_back();
  const std::filesystem::path report = c.dir / "report.md";
  replace_file_text(report, out);
  result.report_path = report.string();
  result.plots = std::move(c.plots);
  result.notes = std::move(c.notes);
  return result;
}

}  // namespace tcbench
