#include <fmt/format.h>

#include <algorithm>

#include "report/report_context.hpp"
#include "tcbench/error.hpp"
#include "tcbench/io/file_text.hpp"
#include "tcbench/report/markdown.hpp"

namespace tcbench::detail {
namespace fs = std::filesystem;

void Order::sort(std::vector<std::string>& names) const {
  std::sort(names.begin(), names.end(), [&](const std::string& a, const std::string& b) {
    const auto ra = rank(a);
    const auto rb = rank(b);
    return ra != rb ? ra < rb : a < b;
  });
}

std::size_t Order::rank(const std::string& name) const {
  const auto it = std::find(preferred_.begin(), preferred_.end(), name);
  return it == preferred_.end() ? preferred_.size() : static_cast<std::size_t>(it - preferred_.begin());
}

const Order& profile_order() {
  static const Order order({"default"});
  return order;
}

std::vector<std::string> ReportInputs::system_labels() const {
  std::vector<std::string> out;
  if (suite) {
    for (const auto& s : suite->systems) out.push_back(s.label);
  }
  return out;
}

std::vector<std::string> ReportInputs::terminal_labels() const {
  std::vector<std::string> out;
  if (suite) {
    for (const auto& t : suite->terminals) out.push_back(t.label);
  }
  return out;
}

const HorizonSummary* ReportInputs::horizon(const std::string& system, const std::string& terminal,
                                            const std::string& profile) const {
  const auto it = horizons.find({system, terminal, profile});
  return it == horizons.end() ? nullptr : &it->second;
}

const CertificateRecord* ReportInputs::certificate(const std::string& system,
                                                   const std::string& terminal) const {
  if (!certificates) return nullptr;
  const CertificateRecord* found = nullptr;
  for (const auto& c : *certificates) {
    if (c.system == system && c.terminal == terminal) found = &c;
  }
  return found;
}

ReportContext::ReportContext(std::string dir_name, const ReportOptions& report_options)
    : dir(std::move(dir_name)),
      options(report_options),
      gnuplot_(report_options.plots ? report_options.gnuplot : std::string()) {}

std::string ReportContext::plot(const Figure& figure, const std::string& alt) {
  if (!options.plots) return {};
  const PlotResult r = gnuplot_.render(figure, (dir / "plots").string());
  plots.push_back(r);
  switch (r.status) {
    case PlotStatus::kRendered:
      return fmt::format("![{}](plots/{})\n\n", markdown_escape(alt), r.file);
    case PlotStatus::kSkipped:
      return fmt::format("*{}: skipped ({}).*\n\n", markdown_escape(alt), markdown_escape(r.message));
    case PlotStatus::kFailed:
      return fmt::format("*{}: plot failed ({}).*\n\n", markdown_escape(alt), markdown_escape(r.message));
  }
  return {};
}

std::string ReportContext::failed_plot(const std::string& file, const std::string& alt,
                                       const std::string& message) {
  if (!options.plots) return {};
  plots.push_back({PlotStatus::kFailed, file, message});
  return fmt::format("*{}: plot failed ({}).*\n\n", markdown_escape(alt), markdown_escape(message));
}

namespace {

// The sweep's copy of its suite, parsed by the suite parser itself; a copy that does not parse (an
// older tcbench's, or one edited by hand) is still echoed, with the reason.
void load_suite(ReportContext& c) {
  const fs::path path = c.dir / "suite.toml";
  c.in.suite_text = read_file_text(path);
  if (!c.in.suite_text) {
    c.note("suite.toml not found: the suite is not echoed, systems and terminals are in name order.");
    return;
  }
  try {
    c.in.suite = parse_suite_string(*c.in.suite_text, path.string(), SuiteOrigin::kOutputCopy);
  } catch (const Error& e) {
    c.in.suite_problem = e.what();
    c.note(fmt::format("suite.toml could not be parsed ({}); it is echoed as is.", c.in.suite_problem));
  }
}

void load_tables(ReportContext& c) {
  if (fs::exists(c.dir / "horizons.csv")) {
    c.in.horizon_records = read_horizon_records(read_csv_file((c.dir / "horizons.csv").string()));
    c.in.horizons = summarize_horizons(c.in.horizon_records);
  } else {
    c.note("horizons.csv not found: theoretical and empirical horizons are not available.");
  }
  if (fs::exists(c.dir / "certificates.csv")) {
    c.in.certificates = read_certificate_records(read_csv_file((c.dir / "certificates.csv").string()));
  } else {
    c.note("certificates.csv not found: no certificates are listed.");
  }
  if (fs::exists(c.dir / "quadratic_parts.csv")) {
    c.in.quadratic_parts = read_csv_file((c.dir / "quadratic_parts.csv").string());
    for (const char* name : {"system", "terminal", "strategy", "row"})
      (void)c.in.quadratic_parts->require_column(name);
  }
}

}  // namespace

void load_report_inputs(ReportContext& c) {
  c.in.results = read_result_records(read_csv_file((c.dir / "results.csv").string()));
  load_suite(c);
  load_tables(c);
  c.in.notes_text = read_file_text(c.dir / "notes.md");
  if (fs::exists(c.dir / kShardRecordFile)) {
    try {
      c.in.shard = read_shard_record(c.dir.string());
    } catch (const Error& e) {
      c.note(e.what());  // the results are still what they are
    }
  }
  if (fs::exists(c.dir / "environment.json")) {
    c.in.environment = read_environment_file((c.dir / "environment.json").string());
  } else {
    c.note("environment.json not found: the environment is not known.");
  }
  c.terminal_order = Order(c.in.terminal_labels());
}

}  // namespace tcbench::detail
