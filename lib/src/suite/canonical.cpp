#include "suite/canonical.hpp"

#include <fmt/format.h>

#include <type_traits>
#include <variant>

#include "tcbench/ocp/solver_setting_fields.hpp"

namespace tcbench::detail {

std::string canonical_double(double value) {
  if (value == 0.0) return "0";  // -0 and +0 are the same content
  return fmt::format("{}", value);
}

std::string canonical_vector(const VectorView& x) {
  std::string out;
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    if (i > 0) out += ',';
    out += canonical_double(x[i]);
  }
  return out;
}

std::string escape(std::string_view text, bool is_key) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    switch (c) {
      case '\\':
        out += "\\\\";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\r':
        out += "\\r";
        break;
      case '=':
        out += is_key ? "\\=" : "=";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string canonical_system(const std::string& name, const ParameterOverrides& params) {
  std::string out = fmt::format("system.name={}\n", escape(name, false));
  // Only a declared version enters, so that the ids of the built-ins (which declare none) and of every
  // suite written before versions could be declared stay as they were.
  if (const std::string version = system_version(name); !version.empty())
    out += fmt::format("system.version={}\n", escape(version, false));
  for (const auto& [key, value] : params) {  // std::map: sorted by name
    out += fmt::format("system.param.{}={}\n", escape(key, true), canonical_double(value));
  }
  return out;
}

std::string canonical_terminal(const std::string& name, const StrategyOptions& options,
                               const TerminalFile* file) {
  std::string out = fmt::format("terminal.name={}\n", escape(name, false));
  if (const std::string version = strategy_version(name); !version.empty())
    out += fmt::format("terminal.version={}\n", escape(version, false));
  for (const auto& [key, value] : options) {
    out += fmt::format("terminal.option.{}={}\n", escape(key, true), escape(value, false));
  }
  if (file != nullptr) out += fmt::format("terminal.cost={}\n", file->cost_digest);
  return out;
}

namespace {

// "solver.KEY=VALUE\n" (an option map: "solver.KEY.NAME=VALUE\n" per entry, in name order).
template <class T>
void append_setting(std::string& out, std::string_view key, const T& value) {
  if constexpr (std::is_same_v<T, OcpBackend>) {
    out += fmt::format("solver.{}={}\n", key, to_string(value));
  } else if constexpr (std::is_same_v<T, double>) {
    out += fmt::format("solver.{}={}\n", key, canonical_double(value));
  } else if constexpr (std::is_same_v<T, int>) {
    out += fmt::format("solver.{}={}\n", key, value);
  } else if constexpr (std::is_same_v<T, bool>) {
    out += fmt::format("solver.{}={}\n", key, value ? 1 : 0);
  } else if constexpr (std::is_same_v<T, std::string>) {
    out += fmt::format("solver.{}={}\n", key, escape(value, false));
  } else {
    for (const auto& [name, text] : value) {
      out += fmt::format("solver.{}.{}={}\n", key, escape(name, true), escape(text, false));
    }
  }
}

}  // namespace

std::string canonical_solver(const SolverSettings& s) {
  std::string out;
  for (const SolverSettingField& field : solver_setting_fields().fields) {
    if (field.in_id == InScenarioId::kNever) continue;
    if (field.in_id == InScenarioId::kUnlessDefault && holds_default(field, s)) continue;
    std::visit([&](auto member) { append_setting(out, field.key, s.*member); }, field.member);
  }
  return out;
}

}  // namespace tcbench::detail
