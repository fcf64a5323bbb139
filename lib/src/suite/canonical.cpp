#include "suite/canonical.hpp"

#include <fmt/format.h>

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

std::string canonical_solver(const SolverSettings& s) {
  std::string out;
  // Only a back end other than the default enters, so that the ids of every suite written before back
  // ends could be chosen stay as they were.
  if (s.backend != kDefaultOcpBackend) out += fmt::format("solver.backend={}\n", to_string(s.backend));
  out += fmt::format("solver.tol={}\n", canonical_double(s.tol));
  out += fmt::format("solver.acceptable_tol={}\n", canonical_double(s.acceptable_tol));
  out += fmt::format("solver.max_iter={}\n", s.max_iter);
  out += fmt::format("solver.max_cpu_time={}\n", canonical_double(s.max_cpu_time));
  out += fmt::format("solver.mu_strategy={}\n", escape(s.mu_strategy, false));
  out += fmt::format("solver.warm_start_mu_init={}\n", canonical_double(s.warm_start_mu_init));
  out += fmt::format("solver.warm_start_bound_push={}\n", canonical_double(s.warm_start_bound_push));
  out += fmt::format("solver.reuse_structure={}\n", s.reuse_structure ? 1 : 0);
  out += fmt::format("solver.min_refinement_steps={}\n", s.min_refinement_steps);
  out += fmt::format("solver.mumps_scaling={}\n", s.mumps_scaling ? 1 : 0);
  for (const auto& [key, value] : s.ipopt_options) {
    out += fmt::format("solver.ipopt.{}={}\n", escape(key, true), escape(value, false));
  }
  return out;
}

}  // namespace tcbench::detail
