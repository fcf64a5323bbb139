#include "terminal/builtin_cost_codecs.hpp"

#include <fmt/format.h>

#include <limits>
#include <memory>

#include "tcbench/terminal/basis_terminal_cost.hpp"
#include "tcbench/terminal/lqr_finite_tail_cost.hpp"
#include "tcbench/terminal/terminal_cost.hpp"

namespace tcbench::detail {
namespace {

// `cost` as the kind `Cost` a codec saves; any other kind is a strategy registered with the wrong codec.
template <class Cost>
const Cost& as(const TerminalCost& cost, const char* kind) {
  if (const auto* c = dynamic_cast<const Cost*>(&cost)) return *c;
  throw Error(fmt::format("cost codec: expected the terminal cost {}, got {}", kind, cost.describe()));
}

std::shared_ptr<const TerminalCost> restore_quadratic(const Problem& problem, const CostFields& f) {
  const int n = problem.nx();
  Matrix P = f.matrix("P", n, n);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < i; ++j) {
      if (P(i, j) != P(j, i))
        f.fail("P", fmt::format("must be symmetric, but P[{}][{}] = {} and P[{}][{}] = {}", i, j, P(i, j), j,
                                i, P(j, i)));
    }
  }
  return std::make_shared<const QuadraticTerminalCost>(std::move(P));
}

std::shared_ptr<const TerminalCost> restore_finite_tail(const Problem& problem, const CostFields& f) {
  Matrix K = f.matrix("K", problem.nu(), problem.nx());
  const int tail = f.integer("tail", 1, std::numeric_limits<int>::max());
  return std::make_shared<const LqrFiniteTailCost>(problem.system, problem.cost, std::move(K), tail);
}

std::shared_ptr<const TerminalCost> restore_basis(const Problem& problem, const CostFields& f) {
  const std::vector<int> degrees = f.integers("degrees");
  const double scale = f.number("scale");
  std::shared_ptr<const MonomialBasis> basis;
  try {
    basis = std::make_shared<const MonomialBasis>(problem.nx(), degrees, scale);
  } catch (const Error& e) {
    f.fail("degrees", e.what());  // the degrees or the scale: the basis says which
  }
  Vector w = f.vector("weights", basis->size());
  return std::make_shared<const BasisTerminalCost>(std::move(basis), std::move(w));
}

}  // namespace

TerminalCostCodec zero_cost_codec() {
  return {[](const TerminalCost& cost) {
            (void)as<ZeroTerminalCost>(cost, "0");
            return nlohmann::json::object();
          },
          [](const Problem&, const CostFields&) -> std::shared_ptr<const TerminalCost> {
            return std::make_shared<const ZeroTerminalCost>();
          }};
}

TerminalCostCodec quadratic_cost_codec() {
  return {[](const TerminalCost& cost) {
            return nlohmann::json{{"P", json_matrix(as<QuadraticTerminalCost>(cost, "x'Px").P())}};
          },
          restore_quadratic};
}

TerminalCostCodec finite_tail_cost_codec() {
  return {[](const TerminalCost& cost) {
            const auto& c = as<LqrFiniteTailCost>(cost, "of lqr-tail");
            return nlohmann::json{{"K", json_matrix(c.K())}, {"tail", c.tail()}};
          },
          restore_finite_tail};
}

TerminalCostCodec basis_cost_codec() {
  return {[](const TerminalCost& cost) {
            const auto& c = as<BasisTerminalCost>(cost, "w'phi(x)");
            return nlohmann::json{{"degrees", c.basis().degrees()},
                                  {"scale", c.basis().scale()},
                                  {"weights", json_vector(c.weights())}};
          },
          restore_basis};
}

}  // namespace tcbench::detail
