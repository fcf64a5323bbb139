#include "sweep/side_files.hpp"

#include <fmt/format.h>

#include <map>

#include "tcbench/error.hpp"
#include "tcbench/horizon_curve.hpp"
#include "tcbench/io/csv.hpp"
#include "tcbench/io/file_text.hpp"

namespace tcbench::detail {
namespace fs = std::filesystem;

std::vector<CertificateRecord> write_certificates_csv(const fs::path& path, const Trainings& trainings) {
  std::vector<CertificateRecord> records;
  for (const auto& t : trainings.list) records.push_back(certificate_record(t));
  const CsvTable table = certificates_table(records, path.string());
  write_file_text(path, csv_text(table));
  // As the file holds them: every record with every constant column, the ones it lacks missing.
  return read_certificate_records(table);
}

namespace {

std::string curve_text(const CurveTable& table) {
  std::string text = csv_line(table.header);
  for (const auto& row : table.rows) {
    std::vector<std::string> fields;
    for (const double v : row) fields.push_back(format_number_or_empty(v));
    text += csv_line(fields);
  }
  return text;
}

// The curve's table, or nothing when its certificate is not here or lacks what the formula needs.
std::optional<CurveTable> curve_table(const CurveSpec& curve, const Trainings& trainings) {
  if (!curve.certificate) return evaluate_curve(curve);
  const Training* t = trainings.find(curve.certificate->system, curve.certificate->terminal);
  if (t == nullptr || !t->trained) return std::nullopt;
  std::map<std::string, double> constants;
  for (const auto& c : t->trained->certificate.constants) constants.emplace(c.name, c.value);
  try {
    return evaluate_curve(curve, constants);
  } catch (const Error&) {
    return std::nullopt;  // a missing constant or a point outside the formula's domain: no curve
  }
}

}  // namespace

void write_curves(const fs::path& dir, const SuiteSpec& spec, const Trainings& trainings) {
  if (spec.studies.curves.empty()) return;
  fs::create_directories(dir / "curves");
  for (const auto& curve : spec.studies.curves) {
    if (const auto table = curve_table(curve, trainings))
      write_file_text(dir / "curves" / (curve.label + ".csv"), curve_text(*table));
  }
}

void write_terminal_files(const fs::path& dir, const SuiteSpec& spec) {
  for (std::size_t i = 0; i < spec.terminals.size(); ++i) {
    if (!spec.terminals[i].file) continue;
    const fs::path path = dir / output_copy_terminal_file(i);
    fs::create_directories(path.parent_path());
    write_file_text(path, spec.terminals[i].file->text);
  }
}

CsvTable write_quadratic_parts(const fs::path& path, const Trainings& trainings, int max_nx,
                               const std::vector<Problem>& problems, const SuiteSpec& spec) {
  CsvTable table{path.string(), {"system", "terminal", "strategy", "row"}, {}, {}};
  for (int j = 0; j < max_nx; ++j) table.header.push_back(fmt::format("p{}", j + 1));
  for (const auto& t : trainings.list) {
    if (!t.trained) continue;
    int nx = 0;
    for (std::size_t i = 0; i < spec.systems.size(); ++i) {
      if (spec.systems[i].label == t.system_label) nx = problems[i].nx();
    }
    Matrix H = Matrix::Zero(nx, nx);
    t.trained->cost->hessian(Vector::Zero(nx), H);
    for (int i = 0; i < nx; ++i) {
      std::vector<std::string> row{t.system_label, t.terminal_label, t.strategy, std::to_string(i + 1)};
      for (int j = 0; j < max_nx; ++j)
        row.push_back(j < nx ? format_number_or_empty(0.5 * H(i, j)) : std::string());
      table.rows.push_back(std::move(row));
    }
  }
  write_file_text(path, csv_text(table));
  return table;
}

}  // namespace tcbench::detail
