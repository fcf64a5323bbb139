#pragma once
/// \file terminal/basic_strategies.hpp
/// The two strategies without learning: "none" (V_f = 0) and "lqr" (V_f = x'Px, P from the DARE of
/// the linearisation at the origin).

#include "tcbench/terminal/strategy.hpp"

namespace tcbench {

class NoneStrategy final : public Strategy {
 public:
  [[nodiscard]] std::string name() const override { return "none"; }
  [[nodiscard]] TrainedTerminal train(const Problem& problem) const override;
};

class LqrStrategy final : public Strategy {
 public:
  [[nodiscard]] std::string name() const override { return "lqr"; }
  [[nodiscard]] TrainedTerminal train(const Problem& problem) const override;
};

}  // namespace tcbench
