#include "disk_failure.hpp"

#include <fmt/format.h>

#include <filesystem>

#include "sweep/results_file.hpp"

namespace tcbench::cli {

IoError with_saved_rows(const IoError& e, const std::string& out_dir, const std::string& resume_command) {
  const std::string results = (std::filesystem::path(out_dir) / "results.csv").string();
  const std::size_t rows = detail::saved_rows(results);
  return e.with_note(fmt::format("; {} finished row{} {} safe in {}; resume with: {}", rows,
                                 rows == 1 ? "" : "s", rows == 1 ? "is" : "are", results, resume_command));
}

}  // namespace tcbench::cli
