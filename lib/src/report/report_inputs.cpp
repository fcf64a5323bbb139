#include <fmt/format.h>

#include <algorithm>

#include "report/report_context.hpp"
#include "tcbench/error.hpp"
#include "tcbench/io/file_text.hpp"
#include "tcbench/report/markdown.hpp"
#include "tcbench/report/report_inputs.hpp"

namespace tcbench {
namespace fs = std::filesystem;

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

const CertificateRecord* ReportInputs::certificate(const std::string& system,
                                                   const std::string& terminal) const {
  if (!certificates) return nullptr;
  const CertificateRecord* found = nullptr;
  for (const auto& c : *certificates) {
    if (c.system == system && c.terminal == terminal) found = &c;
  }
  return found;
}

namespace {

// The sweep's copy of its suite, parsed by the suite parser itself; a copy that does not parse (an
// older tcbench's, or one edited by hand) is still echoed, with the reason.
void read_suite(const fs::path& dir, ReportInputs& in) {
  const fs::path path = dir / "suite.toml";
  in.suite_text = read_file_text(path);
  if (!in.suite_text) return;
  try {
    in.suite = parse_suite_string(*in.suite_text, path.string(), SuiteOrigin::kOutputCopy);
  } catch (const Error& e) {
    in.suite_problem = e.what();
  }
}

void read_tables(const fs::path& dir, ReportInputs& in) {
  if (fs::exists(dir / "horizons.csv"))
    in.horizon_records = read_horizon_records(read_csv_file((dir / "horizons.csv").string()));
  if (fs::exists(dir / "certificates.csv"))
    in.certificates = read_certificate_records(read_csv_file((dir / "certificates.csv").string()));
  if (fs::exists(dir / "quadratic_parts.csv")) {
    in.quadratic_parts = read_csv_file((dir / "quadratic_parts.csv").string());
    for (const char* name : {"system", "terminal", "strategy", "row"})
      (void)in.quadratic_parts->require_column(name);
  }
}

}  // namespace

ReportInputs read_report_inputs(const std::string& dir_name) {
  const fs::path dir(dir_name);
  ReportInputs in;
  in.results = read_result_records(read_csv_file((dir / "results.csv").string()));
  read_suite(dir, in);
  read_tables(dir, in);
  in.notes_text = read_file_text(dir / "notes.md");
  if (fs::exists(dir / kShardRecordFile)) {
    try {
      in.shard = read_shard_record(dir.string());
    } catch (const Error& e) {
      in.shard_problem = e.what();
    }
  }
  if (fs::exists(dir / "environment.json"))
    in.environment = read_environment_file((dir / "environment.json").string());
  return in;
}

}  // namespace tcbench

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

ReportData::ReportData(ReportInputs inputs)
    : ReportInputs(std::move(inputs)), horizons(summarize_horizons(horizon_rows())) {}

const std::vector<HorizonRecord>& ReportData::horizon_rows() const {
  static const std::vector<HorizonRecord> none;
  return horizon_records ? *horizon_records : none;
}

const HorizonSummary* ReportData::horizon(const std::string& system, const std::string& terminal,
                                          const std::string& profile) const {
  const auto it = horizons.find({system, terminal, profile});
  return it == horizons.end() ? nullptr : &it->second;
}

// The notes on what the inputs lack, in the order of ReportInputs' members.
ReportContext::ReportContext(std::string dir_name, const ReportOptions& report_options, ReportInputs inputs)
    : dir(std::move(dir_name)),
      options(report_options),
      in(std::move(inputs)),
      terminal_order(in.terminal_labels()),
      gnuplot_(report_options.plots ? report_options.gnuplot : std::string()) {
  if (!in.suite_text) {
    note("suite.toml not found: the suite is not echoed, systems and terminals are in name order.");
  } else if (!in.suite) {
    note(fmt::format("suite.toml could not be parsed ({}); it is echoed as is.", in.suite_problem));
  }
  if (!in.horizon_records)
    note("horizons.csv not found: theoretical and empirical horizons are not available.");
  if (!in.certificates) note("certificates.csv not found: no certificates are listed.");
  if (!in.shard_problem.empty()) note(in.shard_problem);
  if (!in.environment) note("environment.json not found: the environment is not known.");
}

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

}  // namespace tcbench::detail
