#pragma once
// Private: the parameters of the orbital model and of its linearisation ("orbital" and
// "linear-orbital" share them), declared once in orbital.cpp: the catalog lists them and both
// factories read them from the same table, so a key cannot be spelt two ways.

#include <vector>

#include "tcbench/systems/catalog.hpp"

namespace tcbench::detail {

struct OrbitalParameters {
  double dt = 0.0;     ///< Euler step
  double x_max = 0.0;  ///< state box half-width
  double u_max = 0.0;  ///< input box half-width
  double q = 0.0;      ///< Q = q I
  double r = 0.0;      ///< R = r I
};

/// Name, default, meaning and kind of each, in the order of `tcbench list`.
std::vector<ParameterInfo> orbital_parameter_infos();
/// The resolved values (every key present: resolve_parameters fills in the defaults).
OrbitalParameters orbital_parameters(const ResolvedParameters& p);

}  // namespace tcbench::detail
