// A forced Van der Pol oscillator sampled by RK4 under a zero-order hold.
#include <cmath>
#include <cstdlib>
#include <limits>
#include <string>
#include <tcbench/program.hpp>
#include <tcbench/systems/autodiff_system.hpp>
#include <tcbench/systems/catalog.hpp>
#include <vector>

#include "additions.hpp"

namespace vdp {
namespace {

struct VanDerPol {
  double mu;
  double nan_above;  // the broken variant's x1 beyond which f is NaN; +inf for the sound one
  tcbench::ZeroOrderHoldRk4 hold;

  template <class T>
  void operator()(const Eigen::Matrix<T, 2, 1>& x, const Eigen::Matrix<T, 1, 1>& u,
                  Eigen::Matrix<T, 2, 1>& out) const {
    const T m(mu);
    auto rhs = [&](const Eigen::Matrix<T, 2, 1>& s, const Eigen::Matrix<T, 1, 1>& v) {
      Eigen::Matrix<T, 2, 1> ds;
      ds(0) = s(1);
      ds(1) = m * (T(1.0) - s(0) * s(0)) * s(1) - s(0) + v(0);
      return ds;
    };
    out = hold(rhs, x, u);
    if (x(0) > T(nan_above)) out(0) = T(std::numeric_limits<double>::quiet_NaN());
  }
};

tcbench::Problem make(const std::string& name, const tcbench::ResolvedParameters& p, double nan_above) {
  const VanDerPol dynamics{p.at("mu"), nan_above,
                           tcbench::ZeroOrderHoldRk4(p.at("dt"), static_cast<int>(p.at("substeps")))};
  const tcbench::Box state_box = tcbench::Box::uniform(2, -p.at("x_max"), p.at("x_max"));
  const tcbench::Box input_box = tcbench::Box::uniform(1, -p.at("u_max"), p.at("u_max"));
  return {
      tcbench::make_autodiff_system<2, 1>(name, dynamics, state_box, input_box, tcbench::parameter_list(p)),
      tcbench::StageCost(tcbench::Matrix::Identity(2, 2), p.at("r") * tcbench::Matrix::Identity(1, 1))};
}

std::vector<tcbench::ParameterInfo> parameters() {
  using tcbench::ParameterKind;
  return {{"mu", 0.5, "nonlinear damping", ParameterKind::kReal},
          {"dt", 0.1, "sampling time", ParameterKind::kPositive},
          {"substeps", 2, "RK4 sub-steps per sample", ParameterKind::kPositiveInteger},
          {"x_max", 3.0, "state box |x_i| <= x_max", ParameterKind::kPositive},
          {"u_max", 2.0, "input box |u| <= u_max", ParameterKind::kPositive},
          {"r", 0.1, "R = r (Q = I)", ParameterKind::kPositive}};
}

}  // namespace

void register_van_der_pol() {
  tcbench::register_system(
      {"van-der-pol", "forced Van der Pol oscillator (held-out project)", parameters(), "1.0"},
      [](const tcbench::ResolvedParameters& p) {
        return make("van-der-pol", p, std::numeric_limits<double>::infinity());
      });
  tcbench::register_system(
      {"van-der-pol-broken", "Van der Pol with f NaN for x1 > 1.9 (a model bug)", parameters(), "1.0"},
      [](const tcbench::ResolvedParameters& p) { return make("van-der-pol-broken", p, 1.9); });
}

void setup() {
  // VDP_TCBENCH_VERSION lets tools/check-out-of-tree.sh play a new release of this program without a
  // second build (a real project would change the string).
  const char* version = std::getenv("VDP_TCBENCH_VERSION");
  tcbench::declare_program({"vdp-tcbench", version != nullptr ? version : "1.0.0"});
  register_van_der_pol();
  register_lyapunov_quadratic();
}

}  // namespace vdp
