#pragma once
// The files a sweep writes besides results.csv, always from the full state so that a resumed run
// ends complete: certificates.csv, the curve tables, quadratic_parts.csv.

#include <filesystem>
#include <vector>

#include "sweep/training.hpp"
#include "tcbench/io/csv.hpp"
#include "tcbench/io/results_schema.hpp"
#include "tcbench/problem.hpp"
#include "tcbench/suite/suite.hpp"

namespace tcbench::detail {

/// certificates.csv, one row per training; returns its records as the file holds them.
std::vector<CertificateRecord> write_certificates_csv(const std::filesystem::path& path,
                                                      const Trainings& trainings);

/// One curves/LABEL.csv per [[studies.curve]]. A curve that takes its constants from a certificate
/// is written only when that terminal was trained here (in this shard) and has the constants.
void write_curves(const std::filesystem::path& dir, const SuiteSpec& spec, const Trainings& trainings);

/// The files of the suite's terminals read from files, as DIR/terminal_files/terminal-INDEX.json
/// (output_copy_terminal_file), where the report and `tcbench merge` read the suite's copy from.
void write_terminal_files(const std::filesystem::path& dir, const SuiteSpec& spec);

/// The quadratic part of every trained terminal cost at the origin, P = Hessian(V_f)(0) / 2 (for x'Px
/// exactly P; for a learned cost the weights of its degree-2 features), one row of P per line; returns
/// the table written.
CsvTable write_quadratic_parts(const std::filesystem::path& path, const Trainings& trainings, int max_nx,
                               const std::vector<Problem>& problems, const SuiteSpec& spec);

}  // namespace tcbench::detail
