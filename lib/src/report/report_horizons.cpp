#include "report/report_horizons.hpp"

#include <fmt/format.h>

#include <algorithm>

namespace tcbench::detail {
namespace {

struct Accumulator {
  HorizonSummary summary;
  bool above_range = false;
  bool unknown = false;  // incomplete or no reference
  bool at_most = false;  // the record defining the maximum is only an upper bound
  int n_max_tested = 0;
  std::optional<int> worst;
};

void add(Accumulator& a, const HorizonRecord& h) {
  HorizonSummary& s = a.summary;
  if (s.strategy.empty()) s.strategy = h.strategy;
  s.method = h.method;
  if (h.theoretical_horizon) s.theoretical = h.theoretical_horizon;
  ++s.initial_states;
  s.closed_loops += h.closed_loops;
  if (h.monotonicity == "violated") ++s.non_monotone;
  if (h.steps_limited) ++s.steps_limited;
  for (const int n : h.horizons_tested) a.n_max_tested = std::max(a.n_max_tested, n);
  if (h.bound == kModelNotFiniteBound) s.model_not_finite = true;
  if (h.bound == "above_range" || h.bound == kModelNotFiniteBound) {
    a.above_range = true;
  } else if (!h.min_horizon) {
    a.unknown = true;
  } else if (!a.worst || *h.min_horizon > *a.worst) {
    a.worst = h.min_horizon;
    a.at_most = h.bound == "at_most";
  } else if (*h.min_horizon == *a.worst && h.bound != "at_most") {
    a.at_most = false;  // one initial state pins the maximum exactly
  }
}

HorizonSummary finish(Accumulator a) {
  HorizonSummary s = std::move(a.summary);
  if (a.unknown) {
    s.cell = "n/a";
  } else if (a.above_range) {
    s.cell = fmt::format("> {}", a.n_max_tested);
    if (s.model_not_finite) s.cell += " (non-finite model)";
  } else if (!a.worst) {
    s.cell = "n/a";
  } else {
    s.empirical = a.worst;
    s.cell = a.at_most ? fmt::format("≤ {}", *a.worst) : fmt::format("{}", *a.worst);
    if (s.theoretical) s.conservatism = static_cast<double>(*s.theoretical) / *a.worst;
  }
  if (s.non_monotone > 0) s.cell += " †";
  if (s.steps_limited > 0) s.cell += " ‡";
  return s;
}

}  // namespace

std::string steps_and_model_notes(bool steps_limited, bool model_not_finite) {
  std::string out;
  if (steps_limited) {
    out +=
        "; `‡`: more closed-loop steps could lower it (or, after `> N`, give one): from some initial state "
        "a loop at a smaller horizon was slow (results.csv's `slow`: still falling geometrically when its "
        "steps ran out)";
  }
  if (model_not_finite) {
    out +=
        "; `(non-finite model)`: from some initial state nothing converged and loops failed on a non-finite "
        "value of f, its derivatives, l or V_f (results.csv's message names it)";
  }
  return out;
}

std::map<HorizonKey, HorizonSummary> summarize_horizons(const std::vector<HorizonRecord>& records,
                                                        const std::string& goal) {
  std::map<HorizonKey, Accumulator> acc;
  for (const auto& h : records) {
    if (h.goal != goal) continue;
    add(acc[{h.system, h.terminal, h.solver_profile}], h);
  }
  std::map<HorizonKey, HorizonSummary> out;
  for (auto& [key, a] : acc) out.emplace(key, finish(std::move(a)));
  return out;
}

}  // namespace tcbench::detail
