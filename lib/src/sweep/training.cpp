#include "sweep/training.hpp"

namespace tcbench::detail {

const Training* Trainings::find(const std::string& system, const std::string& terminal) const {
  for (const auto& t : list) {
    if (t.system_label == system && t.terminal_label == terminal) return &t;
  }
  return nullptr;
}

Trainings train_all(const std::vector<Scenario>& scenarios, const std::vector<Problem>& problems,
                    const std::atomic<bool>* stop, SweepObserver* observer) {
  Trainings out;
  for (const auto& s : scenarios) {
    // Training can take minutes; a stop request ends it here and the scenario loop starts nothing.
    if (stop != nullptr && stop->load()) break;
    if (out.index_of.contains(s.training_id)) continue;
    out.index_of.emplace(s.training_id, out.list.size());
    Training t{s.system_label, s.terminal_label, s.terminal_name, nullptr, {}};
    if (observer != nullptr && !s.terminal_file) observer->on_training(s.system_label, s.terminal_label);
    try {
      // A terminal file's cost is read instead of trained (checked against the problem at parse time).
      t.trained = std::make_shared<const TrainedTerminal>(
          s.terminal_file
              ? restore_trained_terminal(*s.terminal_file, problems[s.system_index])
              : make_strategy(s.terminal_name, s.terminal_options)->train(problems[s.system_index]));
    } catch (const std::exception& e) {
      t.error = e.what();
    }
    out.list.push_back(std::move(t));
  }
  return out;
}

CertificateRecord certificate_record(const Training& t) {
  CertificateRecord r;
  r.system = t.system_label;
  r.terminal = t.terminal_label;
  r.strategy = t.strategy;
  if (!t.trained) {
    r.error = t.error;
    return r;
  }
  const Certificate& c = t.trained->certificate;
  r.horizon = c.horizon;
  r.horizon_source = c.horizon_source;
  r.bound = c.bound;
  r.bound_set = c.bound_set;
  r.auto_options = c.auto_options_text();
  r.checks_passed = c.checks_passed();
  r.horizon_audit = c.horizon_audit();
  for (const auto& name : c.failed_checks()) r.failed_checks += (r.failed_checks.empty() ? "" : "; ") + name;
  for (const auto& k : c.constants) r.constants.emplace_back(k.name, k.value);
  r.offline_time_s = t.trained->offline_time_s;
  r.offline_cpu_s = t.trained->offline_cpu_s;
  return r;
}

}  // namespace tcbench::detail
