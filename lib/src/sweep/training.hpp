#pragma once
// The offline phase of a sweep: every (system, strategy, options) of the scenarios trained once, the
// trained terminal costs shared read-only by all the scenarios that use them.

#include <atomic>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "tcbench/io/results_schema.hpp"
#include "tcbench/problem.hpp"
#include "tcbench/suite/scenario.hpp"
#include "tcbench/sweep/sweeper.hpp"
#include "tcbench/terminal/strategy.hpp"

namespace tcbench::detail {

struct Training {
  std::string system_label, terminal_label, strategy;
  std::shared_ptr<const TrainedTerminal> trained;  ///< null when training failed
  std::string error;                               ///< why it failed
};

struct Trainings {
  std::vector<Training> list;                   ///< in the order of first use by the scenarios
  std::map<std::string, std::size_t> index_of;  ///< training_id -> index into list

  [[nodiscard]] const Training& of(const Scenario& s) const { return list[index_of.at(s.training_id)]; }
  /// The training of that system and terminal label, or nullptr.
  [[nodiscard]] const Training* find(const std::string& system, const std::string& terminal) const;
};

/// Trains what `scenarios` need, in their order; a failure is recorded, not thrown. Stops early
/// (leaving later ones untrained) once `stop` is set.
Trainings train_all(const std::vector<Scenario>& scenarios, const std::vector<Problem>& problems,
                    const std::atomic<bool>* stop, SweepObserver* observer);

/// The certificates.csv row of a training.
CertificateRecord certificate_record(const Training& t);

}  // namespace tcbench::detail
