// [suite], [reference], [solver.NAME] and horizon lists.
#include "suite/sections.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <type_traits>
#include <variant>

#include "suite/canonical.hpp"
#include "tcbench/ocp/solver_setting_fields.hpp"

namespace tcbench::detail {
namespace {

// An option map's entries ([solver.NAME.ipopt]) as text, each checked by the field's entry check.
void parse_option_map(const TomlReader& r, const toml::node& n, const std::string& path,
                      const std::string& name, const SolverSettingField& field, OptionMap& out) {
  const toml::table& table = r.expect_table(n, path);
  for (auto&& [key, value] : table) {
    const std::string k(key.str());
    const std::string vpath = child(path, k);
    if (const auto* str = value.as_string()) {
      out[k] = str->get();
    } else if (const auto* i = value.as_integer()) {
      out[k] = fmt::format("{}", i->get());
    } else if (value.is_floating_point()) {
      out[k] = float_text(r.expect_number(value, vpath));
    } else if (const auto* b = value.as_boolean()) {
      out[k] = b->get() ? "yes" : "no";
    } else {
      r.fail(r.at(value),
             fmt::format("'{}' must be a string, number or boolean, got {}", vpath, type_name(value)));
    }
    if (auto problem = field.entry_check(k, out[k])) {
      r.fail(r.at(value), fmt::format("solver profile '{}': {}", name, *problem));
    }
  }
}

// The key `field` of profile `name` into `s`, read as the type of the field's member.
void parse_setting(const TomlReader& r, const toml::node& n, const std::string& path, const std::string& name,
                   const SolverSettingField& field, SolverSettings& s) {
  const Names choices(field.choices.begin(), field.choices.end());
  std::visit(
      [&](auto member) {
        auto& value = s.*member;
        using T = std::remove_reference_t<decltype(value)>;
        if constexpr (std::is_same_v<T, OcpBackend>) {
          value = *parse_ocp_backend(r.expect_choice(n, path, choices));
        } else if constexpr (std::is_same_v<T, double>) {
          value = r.expect_number(n, path);
        } else if constexpr (std::is_same_v<T, int>) {
          value = r.expect_int(n, path);
        } else if constexpr (std::is_same_v<T, bool>) {
          value = r.expect_bool(n, path);
        } else if constexpr (std::is_same_v<T, std::string>) {
          value = choices.empty() ? r.expect_string(n, path) : r.expect_choice(n, path, choices);
        } else {
          parse_option_map(r, n, path, name, field, value);
        }
      },
      field.member);
}

// Keys that the profile's back end does not use (those that configure only Ipopt and MUMPS) are an
// error even at their default values, since they would do nothing. (mu_strategy = "monotone" is what
// the Riccati back end does; "adaptive" is refused by SolverSettings::validate.)
void check_no_unused_keys(const TomlReader& r, const toml::table& t, const std::string& name,
                          OcpBackend backend) {
  for (const SolverSettingField& field : solver_setting_fields().fields) {
    if (field.back_ends.uses(backend)) continue;
    if (const auto* n = t.get(field.key)) {
      r.fail(r.at(*n),
             fmt::format("solver profile '{}': '{}' configures the Ipopt back end only; this profile "
                         "has backend = \"{}\" (remove the key, or use backend = \"ipopt\")",
                         name, field.key, to_string(backend)));
    }
  }
}

[[nodiscard]] SolverProfile parse_profile(const TomlReader& r, const toml::table& t, const std::string& name,
                                          const std::string& path) {
  const auto& fields = solver_setting_fields().fields;
  Names keys;
  for (const SolverSettingField& field : fields) keys.push_back(field.key);
  r.check_keys(t, path, keys);
  SolverProfile p{name, SolverSettings{}, r.at(t)};
  for (const SolverSettingField& field : fields) {
    if (const auto* n = t.get(field.key))
      parse_setting(r, *n, child(path, field.key), name, field, p.settings);
  }
  check_no_unused_keys(r, t, name, p.settings.backend);
  if (auto complaint = first_invalid_setting(p.settings)) {
    const toml::node* n = t.get(complaint->field->key);
    r.fail(n != nullptr ? r.at(*n) : r.at(t),
           fmt::format("solver profile '{}': {}", name, complaint->message));
  }
  return p;
}

[[nodiscard]] std::vector<int> parse_horizon_list(const TomlReader& r, const toml::node& node,
                                                  const std::string& path) {
  const toml::array& a = r.expect_array(node, path, "horizons (integers)");
  std::vector<int> out;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const toml::node& e = *a.get(i);
    const int h = static_cast<int>(r.expect_integer(e, element(path, i), 1, kMaxHorizon));
    const auto dup = std::find(out.begin(), out.end(), h);
    if (dup != out.end()) {
      r.fail(r.at(e), fmt::format("'{}': horizon {} is listed twice (also at index {})", element(path, i), h,
                                  dup - out.begin()));
    }
    out.push_back(h);
  }
  return out;
}

}  // namespace

void parse_suite_table(const TomlReader& r, const toml::table& root, SuiteSpec& spec) {
  const toml::node* node = root.get("suite");
  if (node == nullptr) r.fail(r.at(root), "missing required table [suite]");
  const toml::table& t = r.expect_table(*node, "suite");
  r.check_keys(t, "suite",
               {"name", "description", "steps", "convergence_tol", "warm_start", "on_failure", "seed",
                "max_scenarios", "scenario_time_limit"});
  spec.location = r.at(t);
  spec.max_scenarios_location = r.at(t);

  const toml::node& name = r.require(t, "suite", "name");
  spec.name = r.expect_string(name, "suite.name");
  if (!is_identifier(spec.name, false)) {
    r.fail(r.at(name), fmt::format("'suite.name' must match [A-Za-z0-9_-]+ (it names the output directory "
                                   "reports/<name>/), got '{}'",
                                   spec.name));
  }
  if (const auto* n = t.get("description")) spec.description = r.expect_string(*n, "suite.description");
  if (const auto* n = t.get("steps")) spec.closed_loop.steps = r.expect_int(*n, "suite.steps", 1);
  if (const auto* n = t.get("convergence_tol")) {
    spec.closed_loop.convergence_tol = r.expect_positive(*n, "suite.convergence_tol");
  }
  if (const auto* n = t.get("warm_start"))
    spec.closed_loop.warm_start = r.expect_bool(*n, "suite.warm_start");
  if (const auto* n = t.get("on_failure")) {
    spec.closed_loop.on_failure = r.expect_choice(*n, "suite.on_failure", {"shifted_plan", "stop"}) == "stop"
                                      ? FailurePolicy::kStop
                                      : FailurePolicy::kShiftedPlan;
  }
  if (const auto* n = t.get("seed"))
    spec.seed = static_cast<std::uint64_t>(r.expect_integer(*n, "suite.seed", 0, kInt64Max));
  if (const auto* n = t.get("max_scenarios")) {
    spec.max_scenarios = static_cast<std::size_t>(r.expect_integer(*n, "suite.max_scenarios", 1, kInt64Max));
    spec.max_scenarios_location = r.at(*n);
  }
  if (const auto* n = t.get("scenario_time_limit")) {
    spec.closed_loop.time_limit_s = r.expect_positive(*n, "suite.scenario_time_limit");
  }
  if (auto msg = spec.closed_loop.validate()) r.fail(r.at(t), *msg);
}

void parse_reference_table(const TomlReader& r, const toml::table& root, SuiteSpec& spec) {
  const toml::node* node = root.get("reference");
  if (node == nullptr) return;
  const toml::table& t = r.expect_table(*node, "reference");
  r.check_keys(t, "reference", {"horizon"});
  if (const auto* n = t.get("horizon"))
    spec.reference.horizon = r.expect_int(*n, "reference.horizon", 1, kMaxHorizon);
  if (auto msg = spec.reference.validate()) r.fail(r.at(t), *msg);
}

void parse_solver_profiles(const TomlReader& r, const toml::table& root, SuiteSpec& spec) {
  spec.solver_profiles.push_back({"default", SolverSettings{}, r.at(root)});
  const toml::node* node = root.get("solver");
  if (node == nullptr) return;
  const toml::table& t = r.expect_table(*node, "solver");
  for (auto&& [key, value] : t) {  // sorted by name
    const std::string name(key.str());
    const std::string path = child("solver", name);
    if (!is_identifier(name, false)) {
      r.fail(r.at(key), fmt::format("solver profile name '{}' must match [A-Za-z0-9_-]+", name));
    }
    if (!value.is_table()) {
      r.fail(r.at(value),
             fmt::format("'{}' must be a table of solver settings ([solver.{}]), got {}; settings belong "
                         "in a named profile such as [solver.default]",
                         path, name, type_name(value)));
    }
    SolverProfile profile = parse_profile(r, *value.as_table(), name, path);
    if (name == "default") {
      spec.solver_profiles.front() = std::move(profile);
    } else {
      spec.solver_profiles.push_back(std::move(profile));
    }
  }
}

std::vector<int> parse_horizons(const TomlReader& r, const toml::node& node, const std::string& path) {
  if (node.is_array()) return parse_horizon_list(r, node, path);
  const auto [key, value] = r.expect_table_of_one(node, path, "horizons", "list", "range");
  if (key == "list") return parse_horizon_list(r, *value, child(path, "list"));
  const std::string rpath = child(path, "range");
  const toml::table& range_table = r.expect_table(*value, rpath);
  r.check_keys(range_table, rpath, {"from", "to", "step"});
  const auto horizon = [&](const toml::node& n, const std::string& p) {
    return r.expect_integer(n, p, 1, kMaxHorizon);
  };
  const auto [from, to] = range_ends<std::int64_t>(r, range_table, rpath, horizon);
  std::int64_t step = 1;
  if (const auto* n = range_table.get("step")) step = horizon(*n, child(rpath, "step"));
  std::vector<int> out;
  for (std::int64_t h = from; h <= to; h += step) out.push_back(static_cast<int>(h));
  return out;
}

}  // namespace tcbench::detail
