#pragma once
/// \file systems/catalog.hpp
/// The name registry of benchmark problems, used by the CLI and the suite parser.
///
/// Every problem has named scalar parameters with documented defaults; overrides name them.
/// Unknown names throw tcbench::Error listing the valid choices.

#include <map>
#include <string>
#include <vector>

#include "tcbench/problem.hpp"

namespace tcbench {

struct ParameterInfo {
  std::string name;
  double default_value;
  std::string meaning;
};

struct SystemInfo {
  std::string name;
  std::string description;
  std::vector<ParameterInfo> parameters;
};

using ParameterOverrides = std::map<std::string, double>;

/// All registered problems, in a fixed order.
const std::vector<SystemInfo>& system_catalog();
/// Names of the registered problems, for error messages.
std::vector<std::string> system_names();

/// Builds a problem by name with parameter overrides. Throws tcbench::Error on an unknown name,
/// an unknown parameter, or a parameter value outside its valid range.
Problem make_problem(const std::string& name, const ParameterOverrides& overrides = {});

}  // namespace tcbench
