#include "tcbench/non_finite.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <cmath>
#include <utility>
#include <vector>

namespace tcbench {
namespace {

bool has(ModelFunctions which, ModelFunction f) { return (which & bit(f)) != 0; }

// Entry i of z = (x, u) by its results.csv name.
std::string z_name(Eigen::Index i, Eigen::Index nx) {
  return i < nx ? fmt::format("x{}", i + 1) : fmt::format("u{}", i - nx + 1);
}

// The first entry of m, row by row, that is not finite.
std::optional<std::pair<Eigen::Index, Eigen::Index>> first_non_finite_entry(const Matrix& m) {
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    for (Eigen::Index c = 0; c < m.cols(); ++c) {
      if (!std::isfinite(m(r, c))) return std::pair{r, c};
    }
  }
  return std::nullopt;
}

std::string point(const Vector& v) {
  return fmt::format("[{:.6g}]", fmt::join(std::vector<double>(v.data(), v.data() + v.size()), ", "));
}

// "nan" whatever its sign bit (std::sqrt(-1) is -nan on x86, which would only confuse).
std::string value_text(double v) { return std::isnan(v) ? "nan" : fmt::format("{}", v); }

std::string_view phrase(ModelFunction f) {
  switch (f) {
    case ModelFunction::kDynamics:
      return "f(x, u)";
    case ModelFunction::kJacobian:
      return "the Jacobian of f";
    case ModelFunction::kLambdaHessian:
      return "the Hessian of lambda'f";
    case ModelFunction::kStageCost:
      return "l(x, u)";
    case ModelFunction::kTerminalCost:
      return "V_f(x)";
    case ModelFunction::kTerminalGradient:
      return "the gradient of V_f";
    case ModelFunction::kTerminalHessian:
      return "the Hessian of V_f";
  }
  return "the model";
}

NonFiniteValue found(ModelFunction f, const VectorView& x, const VectorView& u, std::string component,
                     double value) {
  NonFiniteValue v;
  v.function = f;
  v.x = x;
  v.u = u;
  v.component = std::move(component);
  v.value = value;
  return v;
}

std::optional<NonFiniteValue> in_dynamics(const System& sys, const VectorView& x, const VectorView& u) {
  Vector fx(sys.nx());
  sys.step(x, u, fx);
  for (Eigen::Index i = 0; i < fx.size(); ++i) {
    if (!std::isfinite(fx(i))) return found(ModelFunction::kDynamics, x, u, z_name(i, fx.size()), fx(i));
  }
  return std::nullopt;
}

std::optional<NonFiniteValue> in_jacobian(const System& sys, const VectorView& x, const VectorView& u) {
  const int nx = sys.nx(), nu = sys.nu();
  Vector fx(nx);
  Matrix A(nx, nx), B(nx, nu), J(nx, nx + nu);
  sys.linearize(x, u, fx, A, B);
  J << A, B;
  const auto e = first_non_finite_entry(J);
  if (!e) return std::nullopt;
  return found(ModelFunction::kJacobian, x, u,
               fmt::format("({}, {})", z_name(e->first, nx), z_name(e->second, nx)), J(e->first, e->second));
}

std::optional<NonFiniteValue> in_lambda_hessian(const System& sys, const VectorView& x, const VectorView& u,
                                                const VectorView& lambda) {
  const int nz = sys.nx() + sys.nu();
  Matrix H(nz, nz);
  sys.lambda_hessian(x, u, lambda, H);
  const auto e = first_non_finite_entry(H);
  if (!e) return std::nullopt;
  NonFiniteValue v = found(ModelFunction::kLambdaHessian, x, u,
                           fmt::format("({}, {})", z_name(e->first, sys.nx()), z_name(e->second, sys.nx())),
                           H(e->first, e->second));
  v.lambda = lambda;
  return v;
}

}  // namespace

std::string describe(const NonFiniteValue& v) {
  const std::string at = v.u.size() > 0 ? fmt::format("x = {}, u = {}", point(v.x), point(v.u))
                                        : fmt::format("x = {}", point(v.x));
  const std::string in = v.component.empty() ? std::string() : " in " + v.component;
  const std::string lambda =
      v.function == ModelFunction::kLambdaHessian ? ", lambda = " + point(v.lambda) : std::string();
  return fmt::format("{} is {}{} at {}{}", phrase(v.function), value_text(v.value), in, at, lambda);
}

bool names_non_finite_model(std::string_view message) {
  return message.find(kNonFiniteModelMarker) != std::string_view::npos;
}

std::optional<NonFiniteValue> first_non_finite_at(const Problem& problem, const VectorView& x,
                                                  const VectorView& u, const VectorView& lambda,
                                                  ModelFunctions which) {
  const System& sys = *problem.system;
  if (has(which, ModelFunction::kDynamics)) {
    if (auto v = in_dynamics(sys, x, u)) return v;
  }
  if (has(which, ModelFunction::kJacobian)) {
    if (auto v = in_jacobian(sys, x, u)) return v;
  }
  if (has(which, ModelFunction::kLambdaHessian)) {
    if (auto v = in_lambda_hessian(sys, x, u, lambda)) return v;
  }
  if (has(which, ModelFunction::kStageCost)) {
    const double l = problem.cost.value(x, u);
    if (!std::isfinite(l)) return found(ModelFunction::kStageCost, x, u, {}, l);
  }
  return std::nullopt;
}

std::optional<NonFiniteValue> first_non_finite_of_terminal(const TerminalCost& terminal, const VectorView& x,
                                                           ModelFunctions which) {
  const Vector none;
  const auto nx = x.size();
  if (has(which, ModelFunction::kTerminalCost)) {
    const double v = terminal.value(x);
    if (!std::isfinite(v)) return found(ModelFunction::kTerminalCost, x, none, {}, v);
  }
  if (has(which, ModelFunction::kTerminalGradient)) {
    Vector g(nx);
    terminal.gradient(x, g);
    for (Eigen::Index i = 0; i < nx; ++i) {
      if (!std::isfinite(g(i))) return found(ModelFunction::kTerminalGradient, x, none, z_name(i, nx), g(i));
    }
  }
  if (has(which, ModelFunction::kTerminalHessian)) {
    Matrix H(nx, nx);
    terminal.hessian(x, H);
    if (const auto e = first_non_finite_entry(H)) {
      return found(ModelFunction::kTerminalHessian, x, none,
                   fmt::format("({}, {})", z_name(e->first, nx), z_name(e->second, nx)),
                   H(e->first, e->second));
    }
  }
  return std::nullopt;
}

Vector admissible_input(const System& system) {
  const Box& U = system.input_box();
  return Vector::Zero(system.nu()).cwiseMax(U.lower).cwiseMin(U.upper);
}

}  // namespace tcbench
