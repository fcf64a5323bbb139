#pragma once
/// \file non_finite.hpp
/// A value of the model that is not finite, named: which function (f, its Jacobian, the Hessian of
/// lambda'f, l, V_f or its derivatives), at which point, in which component. Components are named as
/// results.csv names them, 1-based: x1, x2 of a state, u1 of an input, and an entry of a matrix by
/// its row and column, "(x1, u2)" (for the Jacobian d f_x1 / d u2).
///
/// The OCP back ends test their evaluations' finiteness as they go (Ipopt needs to know, to cut a
/// step back) and only when a test fails look for the culprit, function by function: while every
/// value is finite nothing is spent (docs/robustness.md, "A non-finite model").

#include <optional>
#include <string>
#include <string_view>

#include "tcbench/linalg.hpp"
#include "tcbench/problem.hpp"
#include "tcbench/terminal/terminal_cost.hpp"

namespace tcbench {

enum class ModelFunction {
  kDynamics,          ///< f(x, u)
  kJacobian,          ///< [df/dx, df/du] (x+ components by state and input components)
  kLambdaHessian,     ///< the Hessian of lambda'f with respect to (x, u)
  kStageCost,         ///< l(x, u)
  kTerminalCost,      ///< V_f(x)
  kTerminalGradient,  ///< grad V_f(x)
  kTerminalHessian,   ///< the Hessian of V_f at x
};

/// A set of ModelFunction values.
using ModelFunctions = unsigned;
[[nodiscard]] constexpr ModelFunctions bit(ModelFunction f) { return 1U << static_cast<unsigned>(f); }
/// f, its derivatives and l: what a model is made of, apart from the terminal cost.
inline constexpr ModelFunctions kModelFunctions =
    bit(ModelFunction::kDynamics) | bit(ModelFunction::kJacobian) | bit(ModelFunction::kLambdaHessian) |
    bit(ModelFunction::kStageCost);
/// V_f and its derivatives.
inline constexpr ModelFunctions kTerminalFunctions = bit(ModelFunction::kTerminalCost) |
                                                     bit(ModelFunction::kTerminalGradient) |
                                                     bit(ModelFunction::kTerminalHessian);

struct NonFiniteValue {
  ModelFunction function = ModelFunction::kDynamics;
  Vector x;               ///< the state it was evaluated at
  Vector u;               ///< the input (empty for V_f and its derivatives)
  Vector lambda;          ///< the multipliers (kLambdaHessian only)
  std::string component;  ///< "x1", "(x1, u2)"; empty for the scalars l and V_f
  double value = 0.0;     ///< the value: nan, inf or -inf
};

/// One line, e.g. "f(x, u) is nan in x1 at x = [1.95, 0], u = [0]".
std::string describe(const NonFiniteValue& v);

/// What a results.csv message says before describe() when a loop, a V_inf solve or a check failed on
/// a non-finite model value; the minimal-horizon search reads it back (sweep/searches.hpp).
inline constexpr std::string_view kNonFiniteModelMarker = "non-finite model: ";
[[nodiscard]] bool names_non_finite_model(std::string_view message);

/// The first non-finite value among `which` of f, its Jacobian, the Hessian of lambda'f and l at
/// (x, u), in that order; nothing when they are finite. Allocates: not for solver callbacks.
std::optional<NonFiniteValue> first_non_finite_at(const Problem& problem, const VectorView& x,
                                                  const VectorView& u, const VectorView& lambda,
                                                  ModelFunctions which = kModelFunctions);

/// The first non-finite value among `which` of V_f, its gradient and its Hessian at x, in that order.
std::optional<NonFiniteValue> first_non_finite_of_terminal(const TerminalCost& terminal, const VectorView& x,
                                                           ModelFunctions which = kTerminalFunctions);

/// The input a check of the model at a state uses: u = 0 clamped into U (0 itself when U holds it).
Vector admissible_input(const System& system);

}  // namespace tcbench
