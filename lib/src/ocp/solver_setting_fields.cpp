// The declaration of the SolverSettings fields (tcbench/ocp/solver_setting_fields.hpp) and the docs'
// table made from it.
#include "tcbench/ocp/solver_setting_fields.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <type_traits>
#include <utility>

#include "tcbench/error.hpp"
#include "tcbench/ocp/ipopt_solver.hpp"

namespace tcbench {
namespace {

using S = SolverSettings;

// A field whose stored value `check` validates; its complaint follows "KEY ".
template <class T>
SolverSettingField field(std::string key, T S::*member, std::string meaning, std::string constraint = {},
                         ValueCheck<T> check = nullptr) {
  SolverSettingField f;
  f.key = std::move(key);
  f.member = member;
  f.meaning = std::move(meaning);
  f.constraint = std::move(constraint);
  if (check) {
    f.check = [member, check](const S& s, std::string_view k) -> Complaint {
      if (Complaint c = check(s.*member)) return fmt::format("{} {}", k, *c);
      return std::nullopt;
    };
  }
  return f;
}

SolverSettingField ipopt_only(SolverSettingField f, std::string unused_as) {
  f.back_ends = kIpoptOnly;
  f.unused_as = std::move(unused_as);
  return f;
}

// "'a', 'b' or 'c'" with each choice between `open` and `close`.
std::string alternatives(const std::vector<std::string>& choices, std::string_view open,
                         std::string_view close) {
  std::string out;
  for (std::size_t i = 0; i < choices.size(); ++i) {
    if (i > 0) out += i + 1 == choices.size() ? " or " : ", ";
    out += fmt::format("{}{}{}", open, choices[i], close);
  }
  return out;
}

SolverSettingField backend_field() {
  SolverSettingField f =
      field("backend", &S::backend,
            "the OCP solver: Ipopt with MUMPS (`IpoptOcpSolver`), or the structure-exploiting interior-point "
            "method with a Riccati linear solver (`RiccatiOcpSolver`, docs/architecture.md); the profile's "
            "closed loops and V_inf solves use it");
  f.choices.assign(kOcpBackendNames.names.begin(), kOcpBackendNames.names.end());
  // Only a value outside the enum (a cast) can fail: a suite names the back end by one of `choices`.
  f.check = [](const S& s, std::string_view key) -> Complaint {
    if (parse_ocp_backend(to_string(s.backend))) return std::nullopt;
    return fmt::format("{} must be one of the OcpBackend values, got {}", key, static_cast<int>(s.backend));
  };
  f.in_id = InScenarioId::kUnlessDefault;  // the ids of suites written before back ends could be chosen
  return f;
}

SolverSettingField acceptable_tol_field() {
  SolverSettingField f = field("acceptable_tol", &S::acceptable_tol, "Ipopt `acceptable_tol`", "`>= tol`");
  f.check = [](const S& s, std::string_view key) -> Complaint {
    if (s.acceptable_tol >= s.tol && std::isfinite(s.acceptable_tol)) return std::nullopt;
    return fmt::format("{} must be >= tol, got {}", key, s.acceptable_tol);
  };
  return f;
}

SolverSettingField mu_strategy_field() {
  SolverSettingField f = field("mu_strategy", &S::mu_strategy, "Ipopt barrier-parameter strategy");
  f.choices = {"monotone", "adaptive"};
  f.check = [choices = f.choices](const S& s, std::string_view key) -> Complaint {
    if (std::find(choices.begin(), choices.end(), s.mu_strategy) != choices.end()) return std::nullopt;
    return fmt::format("{} must be {}, got '{}'", key, alternatives(choices, "'", "'"), s.mu_strategy);
  };
  f.backend_check = [](const S& s, std::string_view key, OcpBackend backend) -> Complaint {
    if (backend != OcpBackend::kRiccati || s.mu_strategy == "monotone") return std::nullopt;
    return fmt::format(
        "{} must be 'monotone' with backend 'riccati' (its barrier update is monotone), got '{}'", key,
        s.mu_strategy);
  };
  return f;
}

SolverSettingField ipopt_options_field() {
  SolverSettingField f =
      ipopt_only(field("ipopt", &S::ipopt_options, "further Ipopt options by name, applied last",
                       "values: string, integer, number, bool"),
                 "Ipopt options");
  f.entry_check = [](const std::string& name, const std::string& value) {
    return ipopt_option_problem(name, value);
  };
  f.check = [entry_check = f.entry_check](const S& s, std::string_view key) -> Complaint {
    for (const auto& [name, value] : s.ipopt_options) {
      if (Complaint c = entry_check(name, value)) return fmt::format("{}: {}", key, *c);
    }
    return std::nullopt;
  };
  return f;
}

std::vector<SolverSettingField> declared_fields() {
  return {
      backend_field(),
      field("tol", &S::tol, "Ipopt `tol`", "`> 0`", positive()),
      acceptable_tol_field(),
      field("max_iter", &S::max_iter, "Ipopt iteration limit per solve", "`>= 1`", at_least(1)),
      field("max_cpu_time", &S::max_cpu_time, "seconds of CPU time per solve", "`> 0`",
            positive_or_infinite()),
      mu_strategy_field(),
      [] {
        SolverSettingField f =
            ipopt_only(field("print_level", &S::print_level,
                             "Ipopt console output (0 = silent); does not enter scenario ids", "`0 ..= 12`",
                             in_range(0, 12)),
                       "Ipopt's console output");
        f.in_id = InScenarioId::kNever;
        return f;
      }(),
      field("warm_start_mu_init", &S::warm_start_mu_init, "initial barrier parameter of warm-started solves",
            "`> 0`", positive_or_infinite()),
      field("warm_start_bound_push", &S::warm_start_bound_push, "bound push of warm-started solves", "`> 0`",
            positive_or_infinite()),
      ipopt_only(field("reuse_structure", &S::reuse_structure,
                       "reuse Ipopt's structures between warm-started solves of one closed loop"),
                 "an Ipopt setting"),
      ipopt_only(field("min_refinement_steps", &S::min_refinement_steps,
                       "iterative-refinement steps Ipopt always performs", "`>= 0`", at_least(0)),
                 "an Ipopt setting"),
      ipopt_only(field("mumps_scaling", &S::mumps_scaling, "MUMPS scaling of the KKT systems"),
                 "a MUMPS setting"),
      ipopt_options_field(),
  };
}

// The indices of `keys` in `fields`.
std::vector<std::size_t> indices_of(const std::vector<SolverSettingField>& fields,
                                    const std::vector<std::string_view>& keys) {
  std::vector<std::size_t> out;
  for (const std::string_view key : keys) {
    const auto it = std::find_if(fields.begin(), fields.end(), [&](const auto& f) { return f.key == key; });
    if (it == fields.end()) throw Error(fmt::format("solver setting fields: no key '{}'", key));
    out.push_back(static_cast<std::size_t>(it - fields.begin()));
  }
  return out;
}

// A number as the docs write it: 1e-8 rather than 1e-08, 1e6 rather than 1000000.
std::string doc_number(double v) {
  const std::string text = fmt::format("{}", v);
  if (const auto e = text.find('e'); e != std::string::npos) {
    const bool negative = text[e + 1] == '-';
    const auto digits = text.find_first_not_of("+-0", e + 1);
    return text.substr(0, e + 1) + (negative ? "-" : "") + text.substr(digits);
  }
  const auto last = text.find_last_not_of('0');
  const std::size_t zeros = text.size() - last - 1;
  if (text.find('.') != std::string::npos || last == std::string::npos || zeros < 3) return text;
  return fmt::format("{}e{}", text.substr(0, last + 1), zeros);
}

template <class T>
std::pair<std::string, std::string> doc_type_and_default(const T& value) {
  if constexpr (std::is_same_v<T, OcpBackend>) return {"string", fmt::format("\"{}\"", to_string(value))};
  if constexpr (std::is_same_v<T, double>) return {"number", doc_number(value)};
  if constexpr (std::is_same_v<T, int>) return {"integer", fmt::format("{}", value)};
  if constexpr (std::is_same_v<T, bool>) return {"bool", value ? "true" : "false"};
  if constexpr (std::is_same_v<T, std::string>) return {"string", fmt::format("\"{}\"", value)};
  if constexpr (std::is_same_v<T, OptionMap>) return {"table", value.empty() ? "{}" : "..."};
}

}  // namespace

const SolverSettingFields& solver_setting_fields() {
  static const SolverSettingFields declaration = [] {
    SolverSettingFields d{declared_fields(), {}};
    d.check_order = indices_of(d.fields, {"tol", "acceptable_tol", "max_iter", "max_cpu_time", "mu_strategy",
                                          "print_level", "warm_start_mu_init", "min_refinement_steps",
                                          "warm_start_bound_push", "ipopt", "backend"});
    return d;
  }();
  return declaration;
}

std::string solver_settings_doc_table() {
  std::string out = "| key | type | default | constraint | meaning |\n| --- | --- | --- | --- | --- |\n";
  const SolverSettings defaults;
  for (const auto& f : solver_setting_fields().fields) {
    const auto [type, default_text] =
        std::visit([&](auto m) { return doc_type_and_default(defaults.*m); }, f.member);
    const std::string constraint = f.choices.empty() ? f.constraint : alternatives(f.choices, "`\"", "\"`");
    out += fmt::format("| `{}` | {} | `{}` | {}| {} |\n", f.key, type, default_text,
                       constraint.empty() ? "" : constraint + " ", f.meaning);
  }
  return out;
}

}  // namespace tcbench
