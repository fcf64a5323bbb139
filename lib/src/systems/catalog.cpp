#include "tcbench/systems/catalog.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <cmath>
#include <functional>

#include "systems/models.hpp"
#include "tcbench/error.hpp"

namespace tcbench {
namespace {

struct Entry {
  SystemInfo info;
  std::function<Problem(const detail::ResolvedParameters&)> make;
};

const std::vector<Entry>& entries() {
  static const std::vector<Entry> all = {
      {{"orbital",
        "orbital rendezvous of the seed paper (Euler, X=[-0.5,0.5]^4, U=[-2,2]^2, Q=50I, R=I)",
        {{"dt", 0.05, "Euler step"},
         {"x_max", 0.5, "state box half-width"},
         {"u_max", 2.0, "input box half-width"},
         {"q", 50.0, "Q = q I"},
         {"r", 1.0, "R = r I"}}},
       detail::make_orbital},
      {{"chen-allgower",
        "Chen & Allgower 1998 example, RK4 under zero-order hold, cost delta*(0.5|x|^2 + u^2)",
        {{"mu", 0.5, "model parameter mu"},
         {"delta", 0.1, "sampling time"},
         {"substeps", 4, "RK4 sub-steps per sample"},
         {"x_max", 4.0, "state box half-width (harness choice)"},
         {"u_max", 2.0, "input bound |u| <= u_max"}}},
       detail::make_chen_allgower},
      {{"nevistic-primbs",
        "Nevistic & Primbs 1996 system with known value function, RK4, cost dt*(|x|^2 + u^2)",
        {{"dt", 0.05, "sampling time"},
         {"substeps", 2, "RK4 sub-steps per sample"},
         {"x_max", 2.0, "state box half-width (harness choice)"},
         {"u_max", 5.0, "input bound (harness choice)"}}},
       detail::make_nevistic_primbs},
      {{"quadruple-tank",
        "Johansson 2000 quadruple tank about its exact equilibrium, RK4, Q=I, R=0.01I (harness choices)",
        {{"dt", 5.0, "sampling time, s"},
         {"substeps", 5, "RK4 sub-steps per sample"},
         {"v0", 3.0, "nominal pump voltage, V; inputs are v - v0 in [-v0, v0]"},
         {"h_min", 0.5, "lowest admissible level, cm"},
         {"h_max", 20.0, "highest admissible level, cm"},
         {"q", 1.0, "Q = q I"},
         {"r", 0.01, "R = r I"}}},
       detail::make_quadruple_tank},
      {{"linear-scalar",
        "x+ = a x + u, Q = R = 1 (closed form P = 2 + sqrt 5 for a = 2)",
        {{"a", 2.0, "open-loop pole"}, {"bound", 100.0, "state and input box half-width"}}},
       detail::make_linear_scalar},
      {{"double-integrator",
        "A = [1 1; 0 1], B = [0.5; 1], Q = I, R = 1",
        {{"bound", 100.0, "state and input box half-width"}}},
       detail::make_double_integrator},
      {{"linear-orbital",
        "Clohessy-Wiltshire linearisation of the orbital model, Euler",
        {{"dt", 0.05, "Euler step"},
         {"x_max", 0.5, "state box half-width"},
         {"u_max", 2.0, "input box half-width"},
         {"q", 50.0, "Q = q I"},
         {"r", 1.0, "R = r I"}}},
       detail::make_linear_orbital},
  };
  return all;
}

bool is_integer_parameter(const std::string& name) { return name == "substeps"; }

}  // namespace

const std::vector<SystemInfo>& system_catalog() {
  static const std::vector<SystemInfo> infos = [] {
    std::vector<SystemInfo> out;
    for (const auto& e : entries()) out.push_back(e.info);
    return out;
  }();
  return infos;
}

std::vector<std::string> system_names() {
  std::vector<std::string> names;
  for (const auto& e : entries()) names.push_back(e.info.name);
  return names;
}

Problem make_problem(const std::string& name, const ParameterOverrides& overrides) {
  for (const auto& e : entries()) {
    if (e.info.name != name) continue;
    detail::ResolvedParameters resolved;
    std::vector<std::string> valid;
    for (const auto& p : e.info.parameters) {
      resolved[p.name] = p.default_value;
      valid.push_back(p.name);
    }
    for (const auto& [key, value] : overrides) {
      if (!resolved.contains(key)) {
        throw Error(
            fmt::format("system '{}' has no parameter '{}' (valid: {})", name, key, fmt::join(valid, ", ")));
      }
      if (!std::isfinite(value))
        throw Error(fmt::format("system '{}': parameter '{}' must be finite", name, key));
      if (is_integer_parameter(key) && (value < 1 || value != std::floor(value))) {
        throw Error(
            fmt::format("system '{}': parameter '{}' must be a positive integer, got {}", name, key, value));
      }
      resolved[key] = value;
    }
    for (const char* positive : {"dt", "delta", "x_max", "u_max", "bound", "v0", "q", "r", "h_max"}) {
      auto it = resolved.find(positive);
      if (it != resolved.end() && !(it->second > 0.0)) {
        throw Error(
            fmt::format("system '{}': parameter '{}' must be positive, got {}", name, positive, it->second));
      }
    }
    return e.make(resolved);
  }
  throw Error(fmt::format("unknown system '{}' (valid: {})", name, fmt::join(system_names(), ", ")));
}

}  // namespace tcbench
