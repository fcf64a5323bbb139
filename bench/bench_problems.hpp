#pragma once
// Problems, initial states and trained terminals shared by the benchmark files. Training happens once
// per (system, strategy), outside every timed region, and is cached for the process.
#include <map>
#include <string>
#include <utility>

#include "tcbench/problem.hpp"
#include "tcbench/systems/catalog.hpp"
#include "tcbench/terminal/strategy.hpp"

namespace tcbench::bench {

/// The two benchmark systems: the seed's orbital rendezvous and the Chen & Allgower example.
inline const Problem& problem(const std::string& system) {
  static std::map<std::string, Problem> cache;
  auto it = cache.find(system);
  if (it == cache.end()) it = cache.emplace(system, make_problem(system)).first;
  return it->second;
}

/// The initial state of each system's benchmarks (the first state of suites/quick.toml).
inline Vector initial_state(const std::string& system) {
  if (system == "orbital") return (Vector(4) << 0.4, -0.4, 0.0, 0.0).finished();
  return (Vector(2) << -0.68, -0.86).finished();
}

inline const TrainedTerminal& trained(const std::string& system, const std::string& strategy) {
  static std::map<std::pair<std::string, std::string>, TrainedTerminal> cache;
  const auto key = std::make_pair(system, strategy);
  auto it = cache.find(key);
  if (it == cache.end()) it = cache.emplace(key, make_strategy(strategy)->train(problem(system))).first;
  return it->second;
}

}  // namespace tcbench::bench
