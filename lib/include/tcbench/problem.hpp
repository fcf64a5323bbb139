#pragma once
/// \file problem.hpp
/// A benchmark problem: a System together with its stage cost. This is what strategies train on
/// and what the OCP solver solves; both parts are immutable and shared across threads.

#include <memory>
#include <string>

#include "tcbench/stage_cost.hpp"
#include "tcbench/system.hpp"

namespace tcbench {

struct Problem {
  std::shared_ptr<const System> system;
  StageCost cost;

  [[nodiscard]] int nx() const { return system->nx(); }
  [[nodiscard]] int nu() const { return system->nu(); }
  [[nodiscard]] std::string name() const { return system->name(); }
};

}  // namespace tcbench
