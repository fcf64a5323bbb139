#pragma once
// The rows of results.csv that one run answers for, and those of them that hold no result (`error`,
// `crashed`: io/results_schema.hpp has_result): what `tcbench run` counts for its exit status and
// what --resume runs again. A run answers for the grid scenarios of its shard and the closed loops of
// its search groups (at any horizon, and their horizon matches' reference loops), whether it runs
// them now or keeps them from an earlier run; rows of another shard that share the directory are
// neither counted nor run again. Private.

#include <cstddef>
#include <map>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include "sweep/results_file.hpp"
#include "tcbench/io/results_schema.hpp"
#include "tcbench/suite/scenario.hpp"
#include "tcbench/sweep/searches.hpp"
#include "tcbench/sweep/sweeper.hpp"

namespace tcbench::detail {

class RunRows {
 public:
  RunRows(const std::vector<Scenario>& shard, const std::vector<const SearchGroup*>& searches);
  [[nodiscard]] bool contains(const ResultRecord& row) const;

 private:
  std::set<std::string> ids_;  // the shard's grid scenarios and the searches' reference loops
  // A search group by (system, terminal, solver profile, x0): a scenario of it, any horizon.
  std::map<std::tuple<std::string, std::string, std::string, std::size_t>, const Scenario*> groups_;
};

/// The rows of `rows` that `run` answers for and that hold no result, removed from `path` (remove_rows:
/// one rename, every other row byte for byte) and from `rows`, so that the sweep runs them again; how
/// many. Called before anything runs: killed at any moment after, the run leaves a results.csv with
/// every other row, and a removed row is one the next --resume runs. Nothing is written when there are
/// none. Throws tcbench::IoError when `path` cannot be written (then it is untouched).
std::size_t remove_failed_rows(const std::string& path, const RunRows& run, std::vector<StoredRow>& rows);

/// Adds the rows of `kept` (from an earlier run, still in results.csv) that `run` answers for to the
/// summary's result_rows, error_rows and crashed_rows, beside the rows run now (run, errors, crashed).
void count_result_rows(const std::vector<StoredRow>& kept, const RunRows& run, SweepSummary& summary);

}  // namespace tcbench::detail
