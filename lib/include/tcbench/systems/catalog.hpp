#pragma once
/// \file systems/catalog.hpp
/// The name registry of benchmark problems, used by the CLI and the suite parser: the built-in ones
/// and every one a user registers (register_system), which then appear in `tcbench list`, suites,
/// certificates.csv and reports exactly like the built-ins.
///
/// Every problem has named scalar parameters with documented defaults; overrides name them.
/// Unknown names throw tcbench::Error listing the valid choices.

#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "tcbench/problem.hpp"

namespace tcbench {

/// What values a parameter admits; make_problem checks every override against it.
enum class ParameterKind {
  kReal,             ///< any finite number
  kPositive,         ///< > 0
  kPositiveInteger,  ///< 1, 2, 3, ...
};

struct ParameterInfo {
  std::string name;
  double default_value;
  std::string meaning;
  ParameterKind kind = ParameterKind::kReal;
};

struct SystemInfo {
  std::string name;
  std::string description;
  std::vector<ParameterInfo> parameters;
  /// The version of the model's code, e.g. "1.2" (of [A-Za-z0-9_.+-]); empty for none (the built-ins).
  /// A non-empty version enters the ids of every scenario on this system (suite/scenario.hpp): rows of
  /// an older model then do not count as rows of this one, and `tcbench run --resume` refuses a directory
  /// that holds them. Raise it when the dynamics, cost or boxes change.
  std::string version = {};
};

using ParameterOverrides = std::map<std::string, double>;
/// Every parameter of a problem: the defaults with the overrides applied, checked.
using ResolvedParameters = std::map<std::string, double>;
/// Builds the problem from its resolved parameters; may throw tcbench::Error for a combination of
/// values it cannot model (with a message naming the parameter as "parameter 'NAME'").
///
/// The contract of a factory (docs/extending.md): it is called with every parameter present and of
/// its kind; the Problem it returns is immutable and shared read-only by every thread of a sweep
/// (the System's evaluations are const and thread-safe and write into the caller's storage without
/// allocating: make_autodiff_system gives all of that); the same parameters give the same problem;
/// the System's name is the registered name; the stage cost's Q and R are nx x nx and nu x nu.
using SystemFactory = std::function<Problem(const ResolvedParameters&)>;

/// Adds a problem to the registry. Thread-safe. Throws tcbench::Error when the name is empty, not of
/// [A-Za-z0-9_.-], or already registered, when a parameter name is empty or repeated, or when a
/// default is not finite or not of its own kind, or when the version is neither empty nor of
/// [A-Za-z0-9_.+-]; nothing is registered then.
void register_system(SystemInfo info, SystemFactory make);

/// The parameters as a System echoes them in reports (System::parameters), in name order.
std::vector<Parameter> parameter_list(const ResolvedParameters& parameters);

/// All registered problems: the built-ins in a fixed order, then the user's in registration order.
std::vector<SystemInfo> system_catalog();
/// Names of the registered problems, for error messages.
std::vector<std::string> system_names();
/// The registered problem of that name, or nothing.
std::optional<SystemInfo> find_system(const std::string& name);
/// SystemInfo::version of the registered problem of that name; "" when it has none or is unknown.
std::string system_version(const std::string& name);

/// Builds a problem by name with parameter overrides. Throws tcbench::Error on an unknown name,
/// an unknown parameter, or a parameter value outside its valid range.
Problem make_problem(const std::string& name, const ParameterOverrides& overrides = {});

/// Every parameter of the problem: its defaults with the overrides applied, checked as make_problem
/// checks them (what a suite's scenarios carry and a saved terminal cost records).
ResolvedParameters resolve_parameters(const std::string& name, const ParameterOverrides& overrides = {});

}  // namespace tcbench
