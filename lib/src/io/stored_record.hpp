#pragma once
// A results.csv row as the file holds it, without writing and reading it: a non-finite number is an
// empty field there (format_number_or_empty), which reads back as missing, and x0 stops at its first
// empty field. What the sweep keeps in memory of a row it wrote is then the row a reader of the file
// gets. Private to the library.

#include "tcbench/io/results_schema.hpp"

namespace tcbench::detail {

/// `record` as read_result_records gives it back from result_fields(record, max_nx).
ResultRecord stored_result(ResultRecord record, int max_nx);

}  // namespace tcbench::detail
