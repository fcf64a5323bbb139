// Orbital rendezvous (seed paper, Sec. 4; theory §1): planar relative motion about a circular
// orbit of radius 1 in normalised units, explicit Euler with step dt.
#include "systems/orbital_parameters.hpp"

#include <array>
#include <cmath>

#include "systems/models.hpp"
#include "tcbench/systems/autodiff_system.hpp"

namespace tcbench::detail {
namespace {

struct OrbitalDynamics {
  double dt;

  template <class T>
  void operator()(const Eigen::Matrix<T, 4, 1>& x, const Eigen::Matrix<T, 2, 1>& u,
                  Eigen::Matrix<T, 4, 1>& out) const {
    using std::sqrt;
    const T one(1.0);
    const T h(dt);
    const T px = one + x(0);
    const T r = sqrt(px * px + x(1) * x(1));
    // r^-3 - 1; r = 0 (x1 = -1) is the model's only singularity, far outside X.
    const T g = one / (r * r * r) - one;
    out(0) = x(0) + h * x(2);
    out(1) = x(1) + h * x(3);
    out(2) = x(2) + h * (T(2.0) * x(3) - px * g + u(0));
    out(3) = x(3) + h * (T(-2.0) * x(2) - x(1) * g + u(1));
  }
};

struct OrbitalKey {
  const char* name;
  double OrbitalParameters::*member;
  double default_value;
  const char* meaning;
};

// The one declaration of the keys; every one is positive.
constexpr std::array<OrbitalKey, 5> kOrbitalKeys{{
    {"dt", &OrbitalParameters::dt, 0.05, "Euler step"},
    {"x_max", &OrbitalParameters::x_max, 0.5, "state box half-width"},
    {"u_max", &OrbitalParameters::u_max, 2.0, "input box half-width"},
    {"q", &OrbitalParameters::q, 50.0, "Q = q I"},
    {"r", &OrbitalParameters::r, 1.0, "R = r I"},
}};

}  // namespace

std::vector<ParameterInfo> orbital_parameter_infos() {
  std::vector<ParameterInfo> out;
  for (const OrbitalKey& k : kOrbitalKeys)
    out.push_back({k.name, k.default_value, k.meaning, ParameterKind::kPositive});
  return out;
}

OrbitalParameters orbital_parameters(const ResolvedParameters& p) {
  OrbitalParameters out;
  for (const OrbitalKey& k : kOrbitalKeys) out.*k.member = p.at(k.name);
  return out;
}

Problem make_orbital(const ResolvedParameters& resolved) {
  const OrbitalParameters p = orbital_parameters(resolved);
  return {make_autodiff_system<4, 2>("orbital", OrbitalDynamics{p.dt}, Box::uniform(4, -p.x_max, p.x_max),
                                     Box::uniform(2, -p.u_max, p.u_max), parameter_list(resolved)),
          StageCost(p.q * Matrix::Identity(4, 4), p.r * Matrix::Identity(2, 2))};
}

}  // namespace tcbench::detail
