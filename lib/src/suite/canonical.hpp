#pragma once
// Canonical text of scenario content, shared by the parser (duplicate detection) and the expansion
// (ids). Changing anything here changes every scenario id: bump the version line in scenario.cpp.

#include <string>
#include <string_view>

#include "tcbench/io/terminal_file.hpp"
#include "tcbench/linalg.hpp"
#include "tcbench/ocp/ocp_solver.hpp"
#include "tcbench/systems/catalog.hpp"
#include "tcbench/terminal/strategy.hpp"

namespace tcbench::detail {

/// Shortest round-trip text of a double (fmt "{}"), with -0 printed as 0.
std::string canonical_double(double value);
/// Components joined by ',', each canonical_double.
std::string canonical_vector(const VectorView& x);
/// Escapes '\\', '\n', '\r' (and '=' when `is_key`) so that "key=value" lines are unambiguous.
std::string escape(std::string_view text, bool is_key);

/// "system.name=...\nsystem.param.K=V\n..." with the parameters in name order, and
/// "system.version=V" after the name when the registered system declares a version (SystemInfo).
std::string canonical_system(const std::string& name, const ParameterOverrides& params);
/// "terminal.name=...\nterminal.option.K=V\n..." with the options in name order (and
/// "terminal.version=V" after the name when the strategy declares a version); for a cost read
/// from a terminal file, then "terminal.cost=DIGEST" (TerminalFile::cost_digest).
std::string canonical_terminal(const std::string& name, const StrategyOptions& options,
                               const TerminalFile* file = nullptr);
/// "solver.KEY=VALUE\n" per SolverSettings field in declaration order (solver_setting_fields()), as
/// its InScenarioId says (not print_level, the back end only when not the default), Ipopt options in
/// name order.
std::string canonical_solver(const SolverSettings& settings);

}  // namespace tcbench::detail
