// The certificates of a system's terminals and the quadratic parts of their costs.
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <functional>
#include <sstream>

#include "io/table_columns.hpp"
#include "report/report_sections.hpp"
#include "tcbench/io/csv.hpp"
#include "tcbench/linalg.hpp"
#include "tcbench/report/markdown.hpp"
#include "tcbench/terminal/value_bound_check.hpp"

namespace tcbench::detail {
namespace {

// One row of the certificate table: a quantity and how each certificate shows it.
struct Quantity {
  std::string name;
  std::function<std::string(const CertificateRecord&)> cell;
  /// Prose (a sentence, not a number): the cell names a note below the table, so that the table
  /// stays as narrow as its numbers.
  bool prose = false;
};

std::string text_cell(const std::string& text) {
  return text.empty() ? std::string(kNotAvailable) : markdown_escape(text);
}

std::vector<Quantity> fixed_quantities() {
  return {
      {"strategy", [](const CertificateRecord& r) { return text_cell(r.strategy); }},
      {"horizon",
       [](const CertificateRecord& r) { return format_cell(as_optional(r.horizon), NumberKind::kInteger); }},
      {"horizon_source", [](const CertificateRecord& r) { return r.horizon_source; }, true},
      {"bound", [](const CertificateRecord& r) { return text_cell(r.bound); }},
      {"bound_set", [](const CertificateRecord& r) { return text_cell(r.bound_set); }},
      {"auto_options", [](const CertificateRecord& r) { return r.auto_options; }, true},
      {"checks_passed",
       [](const CertificateRecord& r) { return text_cell(r.checks_passed ? "true" : "false"); }},
      {"failed_checks", [](const CertificateRecord& r) { return r.failed_checks; }, true},
      {"horizon_audit", [](const CertificateRecord& r) { return text_cell(r.horizon_audit); }}};
}

// The fixed rows, then every constant some shown certificate has (in the file's column order), the
// error when one failed, then the offline timings.
std::vector<Quantity> quantities(const std::vector<CertificateRecord>& all,
                                 const std::vector<const CertificateRecord*>& shown) {
  std::vector<Quantity> out = fixed_quantities();
  std::vector<std::string> names;
  for (const auto& r : all) {
    for (const auto& [name, value] : r.constants) {
      if (std::find(names.begin(), names.end(), name) == names.end()) names.push_back(name);
    }
  }
  const auto any = [&](const auto& has) { return std::any_of(shown.begin(), shown.end(), has); };
  std::vector<Quantity> timings;  // offline times (named *_s), after everything else
  for (const auto& name : names) {
    if (!any([&](const CertificateRecord* r) { return r->constant(name).has_value(); })) continue;
    const NumberKind kind = is_timing_column(name) ? NumberKind::kTime : NumberKind::kValue;
    (kind == NumberKind::kTime ? timings : out).push_back({name, [name, kind](const CertificateRecord& r) {
                                                             return format_cell(r.constant(name), kind);
                                                           }});
  }
  if (any([](const CertificateRecord* r) { return !r->error.empty(); }))
    out.push_back({"error", [](const CertificateRecord& r) { return r.error; }, true});
  if (any([](const CertificateRecord* r) { return std::isfinite(r->offline_time_s); }))
    timings.push_back({"offline_time_s", [](const CertificateRecord& r) {
                         return format_cell(as_optional(r.offline_time_s), NumberKind::kTime);
                       }});
  if (any([](const CertificateRecord* r) { return std::isfinite(r->offline_cpu_s); }))
    timings.push_back({"offline_cpu_s", [](const CertificateRecord& r) {
                         return format_cell(as_optional(r.offline_cpu_s), NumberKind::kTime);
                       }});
  out.insert(out.end(), timings.begin(), timings.end());
  return out;
}

// In words, per certificate that does not hold: which checks failed and what they mean.
std::string invalid_certificates_text(const std::vector<std::string>& terminals,
                                      const std::vector<const CertificateRecord*>& shown) {
  std::string out;
  for (std::size_t k = 0; k < shown.size(); ++k) {
    const CertificateRecord& r = *shown[k];
    if (r.checks_passed || !r.error.empty()) continue;
    std::vector<std::string> why;
    if (r.failed_checks.find("horizon_bound_applies") != std::string::npos)
      why.push_back("its horizon bound does not apply (see its horizon_source)");
    if (r.failed_checks.find("vf_nonnegative_on_x") != std::string::npos) {
      const auto vf_min = r.constant("x_box_vf_min");
      const auto below = r.constant("x_box_below_stage_fraction");
      why.push_back(
          // The check fails on a negative value or on a non-finite one; a finite minimum >= 0 means
          // the latter (e.g. a tail rollout that leaves the model's domain).
          vf_min && std::isfinite(*vf_min) && *vf_min < 0.0
              ? fmt::format("V_f is negative on part of the state box X (min {}; below l(x, 0) on {:.1f} % "
                            "of it), so an optimiser can drive x_N there",
                            format_cell(*vf_min, NumberKind::kValue), 100.0 * below.value_or(0.0))
              : std::string("V_f is not finite at some samples of the state box X"));
    }
    const std::size_t named = why.size();
    std::string others;
    std::stringstream list(r.failed_checks);
    for (std::string name; std::getline(list, name, ';');) {
      while (!name.empty() && name.front() == ' ') name.erase(0, 1);
      if (name != "horizon_bound_applies" && name != "vf_nonnegative_on_x" && !name.empty())
        others += (others.empty() ? "" : ", ") + markdown_code(name);
    }
    if (!others.empty()) why.push_back("its own checks " + others + " failed");
    if (why.empty() && named == 0) why.push_back("a self-check failed");
    out += fmt::format("* The certificate of {} does not hold: {}.\n", markdown_code(terminals[k]),
                       fmt::format("{}", fmt::join(why, "; ")));
  }
  return out.empty() ? out : out + "\n";
}

// In words, per theoretical horizon that tcbench's audit does not back (docs/theory.md §8.3); the
// trained cost itself may pass all its checks.
std::string unbacked_horizons_text(const std::vector<std::string>& terminals,
                                   const std::vector<const CertificateRecord*>& shown) {
  std::string out;
  for (std::size_t k = 0; k < shown.size(); ++k) {
    const CertificateRecord& r = *shown[k];
    if (r.horizon_audit != kHorizonAuditFailed) continue;
    out += fmt::format(
        "* The theoretical N = {} of {} is not backed: its gamma ({}) does not bound the value functions "
        "V_N' / l(x, 0) on B_eps that its horizon formula needs (largest ratio {} at N' = {}).\n",
        format_cell(as_optional(r.horizon), NumberKind::kInteger), markdown_code(terminals[k]),
        format_cell(r.constant("gamma"), NumberKind::kValue),
        format_cell(r.constant(kValueRatioMax), NumberKind::kValue),
        format_cell(r.constant(kValueRatioHorizon), NumberKind::kInteger));
  }
  return out.empty() ? out : out + "\n";
}

}  // namespace

std::string certificates_section(const ReportContext& c, const std::string& system,
                                 const std::vector<Group>& groups) {
  std::string out = "### Certificates\n\n";
  if (!c.in.certificates) return out + "certificates.csv not found.\n\n";
  std::vector<std::string> terminals;
  std::vector<const CertificateRecord*> shown;
  for (const auto& g : groups) {
    if (std::find(terminals.begin(), terminals.end(), g.terminal) != terminals.end()) continue;
    for (const auto& r : *c.in.certificates) {
      if (r.system == system && r.terminal == g.terminal) {
        terminals.push_back(g.terminal);
        shown.push_back(&r);
        break;
      }
    }
  }
  if (shown.empty()) return out + "No certificates for this system.\n\n";
  std::vector<MarkdownColumn> columns{{"quantity"}};
  for (const auto& t : terminals) columns.push_back({markdown_code(t), Align::kRight, kTimeWidth});
  MarkdownTable table(columns);
  std::string notes;
  int note_count = 0;
  for (const auto& q : quantities(*c.in.certificates, shown)) {
    std::vector<std::string> row{markdown_code(q.name)};
    for (std::size_t k = 0; k < shown.size(); ++k) {
      std::string cell = q.cell(*shown[k]);
      if (q.prose && cell.empty()) cell = std::string(kNotAvailable);
      if (q.prose && cell != kNotAvailable) {
        ++note_count;
        notes += fmt::format("{}. {} {}: {}\n", note_count, markdown_code(terminals[k]),
                             markdown_code(q.name), markdown_escape(cell));
        cell = fmt::format("note {}", note_count);
      }
      row.push_back(std::move(cell));
    }
    table.add_row(std::move(row));
  }
  out += table.render() + "\nConstants with " + std::to_string(kValueDigits) +
         " significant digits; the `_s` rows are offline times in seconds. `checks_passed` is false when a "
         "self-check failed or the theoretical horizon bound does not apply; `horizon_audit` is tcbench's "
         "test of what the horizon formula assumes (gamma bounds the value functions), \"failed\" when the "
         "theoretical N is not backed (docs/theory.md §8.3).\n\n";
  if (!notes.empty()) out += "Notes:\n\n" + notes + "\n";
  return out + invalid_certificates_text(terminals, shown) + unbacked_horizons_text(terminals, shown);
}

namespace {

// P of one terminal from quadratic_parts.csv (rows by their index), or an empty matrix.
Matrix quadratic_part(const CsvTable& q, const std::string& system, const std::string& terminal,
                      std::string& strategy) {
  const std::size_t sc = *q.column("system"), tc = *q.column("terminal"), stc = *q.column("strategy"),
                    rc = *q.column("row");
  std::map<int, std::vector<double>> rows;
  for (std::size_t r = 0; r < q.rows.size(); ++r) {
    if (q.rows[r][sc] != system || q.rows[r][tc] != terminal) continue;
    strategy = q.rows[r][stc];
    int index = 0;
    parse_field(q.rows[r][rc], {q.location(r), q.header[rc]}, index);
    std::vector<double> values;
    for (std::size_t j = rc + 1; j < q.header.size(); ++j) {
      if (q.rows[r][j].empty()) continue;
      double v = kMissingNumber;
      parse_field(q.rows[r][j], {q.location(r), q.header[j]}, v);
      values.push_back(v);
    }
    rows[index] = std::move(values);
  }
  const auto n = static_cast<Eigen::Index>(rows.size());
  Matrix P = Matrix::Zero(n, n);
  Eigen::Index i = 0;
  for (const auto& [index, values] : rows) {
    for (Eigen::Index j = 0; j < n && j < static_cast<Eigen::Index>(values.size()); ++j)
      P(i, j) = values[static_cast<std::size_t>(j)];
    ++i;
  }
  return P;
}

std::string eigenvalues_text(const Matrix& P) {
  const Eigen::SelfAdjointEigenSolver<Matrix> eig(0.5 * (P + P.transpose()), Eigen::EigenvaluesOnly);
  std::string values;
  for (Eigen::Index k = 0; k < eig.eigenvalues().size(); ++k)
    values += (k == 0 ? "" : ", ") + format_cell(eig.eigenvalues()(k), NumberKind::kValue);
  return values;
}

std::string matrix_block(const std::string& terminal, const std::string& strategy, const Matrix& P) {
  std::string block = fmt::format("{} ({}):\n", terminal, strategy);
  for (Eigen::Index i = 0; i < P.rows(); ++i) {
    std::string line;
    for (Eigen::Index j = 0; j < P.cols(); ++j)
      line += fmt::format("{:>12}", format_cell(P(i, j), NumberKind::kValue));
    block += line + "\n";
  }
  return block + "\n";
}

}  // namespace

// P = Hessian(V_f)(0) / 2 of each terminal, compared with the first terminal of strategy `lqr` (the
// DARE solution of the linearisation).
std::string quadratic_parts_section(const ReportContext& c, const std::string& system,
                                    const std::vector<Group>& groups) {
  if (!c.in.quadratic_parts) return {};
  std::vector<std::string> terminals;
  std::map<std::string, Matrix> parts;
  std::map<std::string, std::string> strategies;
  for (const auto& g : groups) {
    if (parts.contains(g.terminal)) continue;
    Matrix P = quadratic_part(*c.in.quadratic_parts, system, g.terminal, strategies[g.terminal]);
    if (P.rows() == 0) continue;
    terminals.push_back(g.terminal);
    parts.emplace(g.terminal, std::move(P));
  }
  if (terminals.empty()) return {};
  std::optional<std::string> reference;
  for (const auto& t : terminals) {
    if (!reference && strategies[t] == "lqr") reference = t;
  }
  std::vector<MarkdownColumn> columns{{"terminal"}, {"strategy"}};
  if (reference)
    columns.push_back({fmt::format("‖P − P_{}‖_F / ‖P_{}‖_F", *reference, *reference), Align::kRight});
  columns.push_back({"eigenvalues of P", Align::kRight});
  MarkdownTable table(columns);
  std::string blocks;
  for (const auto& t : terminals) {
    const Matrix& P = parts.at(t);
    std::vector<std::string> row{markdown_code(t), code_or_na(strategies[t])};
    if (reference) {
      const Matrix& R = parts.at(*reference);
      row.push_back(R.rows() == P.rows() && R.norm() > 0
                        ? format_cell((P - R).norm() / R.norm(), NumberKind::kRatio)
                        : "n/a");
    }
    row.push_back(eigenvalues_text(P));
    table.add_row(std::move(row));
    if (P.norm() != 0.0) blocks += matrix_block(t, strategies[t], P);
  }
  std::string out = "### Quadratic part of the terminal costs\n\n" + table.render() + "\n";
  out +=
      "P = Hessian of V_f at the origin / 2: for x'Px exactly P, for a learned cost the weights of its "
      "degree-2 features, for the finite tail the tail cost of the linearisation.\n\n";
  if (!blocks.empty()) out += fenced(blocks, "text") + "\n";
  return out;
}

}  // namespace tcbench::detail
