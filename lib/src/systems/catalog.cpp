#include "tcbench/systems/catalog.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "named_registry.hpp"
#include "systems/models.hpp"
#include "systems/orbital_parameters.hpp"
#include "tcbench/error.hpp"
#include "tcbench/spelling.hpp"

namespace tcbench {
namespace {

struct Entry {
  SystemInfo info;
  SystemFactory make;
};

ParameterInfo real(std::string name, double value, std::string meaning) {
  return {std::move(name), value, std::move(meaning), ParameterKind::kReal};
}
ParameterInfo positive(std::string name, double value, std::string meaning) {
  return {std::move(name), value, std::move(meaning), ParameterKind::kPositive};
}
ParameterInfo positive_integer(std::string name, double value, std::string meaning) {
  return {std::move(name), value, std::move(meaning), ParameterKind::kPositiveInteger};
}
void append(std::vector<ParameterInfo>& out, ParameterInfo p) { out.push_back(std::move(p)); }
void append(std::vector<ParameterInfo>& out, const std::vector<ParameterInfo>& ps) {
  out.insert(out.end(), ps.begin(), ps.end());
}

// The parameters, in order; each argument is a parameter or a list of them.
template <typename... Parts>
std::vector<ParameterInfo> parameters(const Parts&... parts) {
  std::vector<ParameterInfo> out;
  (append(out, parts), ...);
  return out;
}

// A continuous-time model sampled every `period` with `substeps` RK4 steps (ZeroOrderHoldRk4).
std::vector<ParameterInfo> sampling(std::string period_name, double period, std::string meaning,
                                    int substeps) {
  return {positive(std::move(period_name), period, std::move(meaning)),
          positive_integer("substeps", substeps, "RK4 sub-steps per sample")};
}

std::vector<Entry> built_in_systems() {
  return {
      // The seed paper's benchmark (theory §1).
      {{"orbital", "orbital rendezvous of the seed paper (Euler, X=[-0.5,0.5]^4, U=[-2,2]^2, Q=50I, R=I)",
        detail::orbital_parameter_infos()},
       detail::make_orbital},
      // Unstable at the origin, input-affine; the classic terminal-set example (theory §7.1).
      {{"chen-allgower",
        "Chen & Allgower 1998 example, RK4 under zero-order hold, cost delta*(0.5|x|^2 + u^2)",
        parameters(real("mu", 0.5, "model parameter mu"), sampling("delta", 0.1, "sampling time", 4),
                   positive("x_max", 4.0, "state box half-width (harness choice)"),
                   positive("u_max", 2.0, "input bound |u| <= u_max"))},
       detail::make_chen_allgower},
      // A nonlinear system whose continuous-time value function is known (theory §7.3).
      {{"nevistic-primbs",
        "Nevistic & Primbs 1996 system with known value function, RK4, cost dt*(|x|^2 + u^2)",
        parameters(sampling("dt", 0.05, "sampling time", 2),
                   positive("x_max", 2.0, "state box half-width (harness choice)"),
                   positive("u_max", 5.0, "input bound (harness choice)"))},
       detail::make_nevistic_primbs},
      // A process-control plant with state constraints that bind (theory §7.4).
      {{"quadruple-tank",
        "Johansson 2000 quadruple tank about its exact equilibrium, RK4, Q=I, R=0.01I (harness choices)",
        parameters(sampling("dt", 5.0, "sampling time, s", 5),
                   positive("v0", 3.0, "nominal pump voltage, V; inputs are v - v0 in [-v0, v0]"),
                   real("h_min", 0.5, "lowest admissible level, cm"),
                   positive("h_max", 20.0, "highest admissible level, cm"), positive("q", 1.0, "Q = q I"),
                   positive("r", 0.01, "R = r I"))},
       detail::make_quadruple_tank},
      // Linear-quadratic cases with closed forms, for tests (theory §7.2).
      {{"linear-scalar", "x+ = a x + u, Q = R = 1 (closed form P = 2 + sqrt 5 for a = 2)",
        parameters(real("a", 2.0, "open-loop pole"),
                   positive("bound", 100.0, "state and input box half-width"))},
       detail::make_linear_scalar},
      {{"double-integrator", "A = [1 1; 0 1], B = [0.5; 1], Q = I, R = 1",
        parameters(positive("bound", 100.0, "state and input box half-width"))},
       detail::make_double_integrator},
      {{"linear-orbital", "Clohessy-Wiltshire linearisation of the orbital model, Euler",
        detail::orbital_parameter_infos()},
       detail::make_linear_orbital},
  };
}

// Why `value` is not of `kind`, or nothing.
std::optional<std::string> kind_problem(ParameterKind kind, double value) {
  if (!std::isfinite(value)) return std::string("must be finite");
  if (kind == ParameterKind::kPositive && !(value > 0.0))
    return fmt::format("must be positive, got {}", value);
  if (kind == ParameterKind::kPositiveInteger && (value < 1 || value != std::floor(value)))
    return fmt::format("must be a positive integer, got {}", value);
  return std::nullopt;
}

void check_info(const SystemInfo& info, const std::vector<Entry>& registered) {
  if (!detail::is_registry_name(info.name))
    throw Error(
        fmt::format("register_system: the name '{}' must be non-empty and of [A-Za-z0-9_.-]", info.name));
  for (const auto& e : registered) {
    if (e.info.name == info.name)
      throw Error(fmt::format("register_system: '{}' is already registered", info.name));
  }
  if (!info.version.empty() && !detail::is_version_text(info.version)) {
    throw Error(fmt::format("register_system: system '{}': the version '{}' must be of [A-Za-z0-9_.+-]",
                            info.name, info.version));
  }
  std::set<std::string> names;
  for (const auto& p : info.parameters) {
    if (p.name.empty())
      throw Error(fmt::format("register_system: system '{}' has a parameter without a name", info.name));
    if (!names.insert(p.name).second)
      throw Error(fmt::format("register_system: system '{}' lists parameter '{}' twice", info.name, p.name));
    if (auto problem = kind_problem(p.kind, p.default_value)) {
      throw Error(fmt::format("register_system: system '{}': the default of parameter '{}' {}", info.name,
                              p.name, *problem));
    }
  }
}

detail::NamedRegistry<Entry>& registry() {
  static detail::NamedRegistry<Entry> systems(
      built_in_systems(),
      [](const Entry& e, const std::vector<Entry>& registered) { check_info(e.info, registered); });
  return systems;
}

ResolvedParameters resolve(const SystemInfo& info, const ParameterOverrides& overrides) {
  ResolvedParameters resolved;
  std::vector<std::string> valid;
  for (const auto& p : info.parameters) {
    resolved[p.name] = p.default_value;
    valid.push_back(p.name);
  }
  for (const auto& [key, value] : overrides) {
    if (!resolved.contains(key)) {
      throw Error(fmt::format("system '{}' has no parameter '{}'{}", info.name, key,
                              valid.empty() ? std::string(" (it has none)") : name_hint(key, valid)));
    }
    resolved[key] = value;
  }
  for (const auto& p : info.parameters) {
    if (auto problem = kind_problem(p.kind, resolved[p.name]))
      throw Error(fmt::format("system '{}': parameter '{}' {}", info.name, p.name, *problem));
  }
  return resolved;
}

}  // namespace

void register_system(SystemInfo info, SystemFactory make) {
  if (!make) throw Error(fmt::format("register_system: system '{}' has no factory", info.name));
  registry().add({std::move(info), std::move(make)});
}

std::vector<SystemInfo> system_catalog() { return registry().infos(); }

std::vector<std::string> system_names() { return registry().names(); }

std::optional<SystemInfo> find_system(const std::string& name) {
  if (auto e = registry().find(name)) return std::move(e->info);
  return std::nullopt;
}

std::string system_version(const std::string& name) { return registry().version(name); }

namespace {

Entry find_entry(const std::string& name) {
  if (auto e = registry().find(name)) return std::move(*e);
  throw Error(fmt::format("unknown system '{}'{}", name, name_hint(name, system_names())));
}

}  // namespace

Problem make_problem(const std::string& name, const ParameterOverrides& overrides) {
  const Entry e = find_entry(name);
  return e.make(resolve(e.info, overrides));
}

ResolvedParameters resolve_parameters(const std::string& name, const ParameterOverrides& overrides) {
  return resolve(find_entry(name).info, overrides);
}

std::vector<Parameter> parameter_list(const ResolvedParameters& p) {
  std::vector<Parameter> out;
  for (const auto& [name, value] : p) out.push_back({name, value});
  return out;
}

}  // namespace tcbench
