#pragma once
// Private: factories of the built-in benchmark models, each taking its resolved parameters.

#include <vector>

#include "tcbench/problem.hpp"
#include "tcbench/systems/catalog.hpp"

namespace tcbench::detail {

/// The parameters as the system echoes them (System::parameters), by name.
using ::tcbench::parameter_list;

Problem make_orbital(const ResolvedParameters& p);
Problem make_chen_allgower(const ResolvedParameters& p);
Problem make_nevistic_primbs(const ResolvedParameters& p);
Problem make_quadruple_tank(const ResolvedParameters& p);
Problem make_linear_scalar(const ResolvedParameters& p);
Problem make_double_integrator(const ResolvedParameters& p);
Problem make_linear_orbital(const ResolvedParameters& p);

}  // namespace tcbench::detail
