#pragma once
// Private: factories of the nonlinear benchmark models, each taking its resolved parameters.

#include <map>
#include <memory>
#include <string>

#include "tcbench/problem.hpp"

namespace tcbench::detail {

using ResolvedParameters = std::map<std::string, double>;

Problem make_orbital(const ResolvedParameters& p);
Problem make_chen_allgower(const ResolvedParameters& p);
Problem make_nevistic_primbs(const ResolvedParameters& p);
Problem make_quadruple_tank(const ResolvedParameters& p);
Problem make_linear_scalar(const ResolvedParameters& p);
Problem make_double_integrator(const ResolvedParameters& p);
Problem make_linear_orbital(const ResolvedParameters& p);

}  // namespace tcbench::detail
