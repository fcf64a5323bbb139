#pragma once
/// \file sweep/minimal_horizons.hpp
/// The empirical minimal horizons of a sweep, per system, terminal, solver profile and initial state,
/// set against the theoretical ones: horizons.csv (docs/metrics.md), computed from results.csv's rows and
/// certificates.csv's alone (a sweep hands them over in memory, a merge reads them), so that a resumed
/// run and merged shards get the table one run would.
///
/// With [studies] min_horizon the rows are the searches' results (sweep/searches.hpp), replayed from
/// the closed loops in results.csv; without it, they are read off the grid: the smallest tested N
/// from which every larger tested N converges from that initial state.

#include <string>
#include <vector>

#include "tcbench/io/results_schema.hpp"
#include "tcbench/suite/scenario.hpp"
#include "tcbench/suite/suite.hpp"

namespace tcbench {

/// From the grid rows alone (a suite without searches), ordered by system, terminal, profile, x0.
std::vector<HorizonRecord> grid_minimal_horizons(const std::vector<ResultRecord>& results,
                                                 const std::vector<CertificateRecord>& certificates);

/// For `spec` expanded into `all`: the searches' rows when the suite searches, else the grid's.
std::vector<HorizonRecord> minimal_horizons(const SuiteSpec& spec, const std::vector<Scenario>& all,
                                            const std::vector<ResultRecord>& results,
                                            const std::vector<CertificateRecord>& certificates);

/// Writes DIR/horizons.csv with `rows` (replacing it); returns the rows as the file holds them (what
/// read_horizon_records gives back), for a report made without reading the file.
std::vector<HorizonRecord> write_horizons_file(const std::string& dir,
                                               const std::vector<HorizonRecord>& rows);

/// Reads DIR/results.csv and, when present, DIR/certificates.csv; writes DIR/horizons.csv: for a
/// directory whose tables are the input (merged shards). Without a suite (`spec` null) the grid method
/// applies.
void write_horizons_csv(const std::string& dir, const SuiteSpec* spec, const std::vector<Scenario>& all);

}  // namespace tcbench
