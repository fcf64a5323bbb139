#pragma once
// Private: the cost codecs (tcbench/terminal/cost_codec.hpp) of the built-in strategies, one per kind
// of terminal cost they train; the strategy registry attaches each to its strategies.

#include "tcbench/terminal/cost_codec.hpp"

namespace tcbench::detail {

/// "none": V_f = 0, nothing to save.
TerminalCostCodec zero_cost_codec();
/// "lqr": V_f = x'Px, {"P": nx x nx, symmetric}.
TerminalCostCodec quadratic_cost_codec();
/// "lqr-tail": the finite-tail cost, {"K": nu x nx, "tail": M >= 1}; the model and the stage cost are
/// the problem's.
TerminalCostCodec finite_tail_cost_codec();
/// "avi", "adp-pi": V_f = w'phi(x), {"degrees": [...], "scale": s > 0, "weights": nb}.
TerminalCostCodec basis_cost_codec();

}  // namespace tcbench::detail
