#pragma once
// tcbench run on a failing disk (full, I/O error, read-only): the one line names the file and the
// system's reason (tcbench::IoError), and adds what is safe on disk and how to continue.

#include <string>

#include "tcbench/io/io_error.hpp"

namespace tcbench::cli {

/// `e` with "; K finished rows are safe in DIR/results.csv; resume with: RESUME" appended.
IoError with_saved_rows(const IoError& e, const std::string& out_dir, const std::string& resume_command);

/// Runs `f`; an IoError it throws comes back through with_saved_rows.
template <class F>
auto saving_rows_on_failure(const std::string& out_dir, const std::string& resume_command, const F& f) {
  try {
    return f();
  } catch (const IoError& e) {
    throw with_saved_rows(e, out_dir, resume_command);
  }
}

}  // namespace tcbench::cli
