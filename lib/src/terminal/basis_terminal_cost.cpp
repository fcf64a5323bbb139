#include "tcbench/terminal/basis_terminal_cost.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "tcbench/error.hpp"

namespace tcbench {

BasisTerminalCost::BasisTerminalCost(std::shared_ptr<const MonomialBasis> basis, Vector weights)
    : basis_(std::move(basis)), w_(std::move(weights)) {
  if (!basis_) throw Error("BasisTerminalCost: null basis");
  if (w_.size() != basis_->size()) {
    throw Error(
        fmt::format("BasisTerminalCost: {} weights for a basis of {} features", w_.size(), basis_->size()));
  }
}

std::string BasisTerminalCost::describe() const {
  return fmt::format("w'phi(x), {} monomials of degree {}", basis_->size(),
                     fmt::join(basis_->degrees(), ","));
}

}  // namespace tcbench
