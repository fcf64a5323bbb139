// A user's system: an inverted pendulum, theta measured from upright, driven by a torque at the pivot,
//   theta'' = (g / l) sin(theta) - d / (m l^2) theta' + u / (m l^2),
// sampled with RK4 under a zero-order hold. Only the dynamics are written, once for any scalar type:
// make_autodiff_system derives the exact Jacobians and Hessians from them
// (tcbench/systems/autodiff_system.hpp).
#include <fmt/format.h>

#include <cmath>
#include <numbers>
#include <tcbench/extend.hpp>

#include "extensions.hpp"

namespace example {
namespace {

struct PendulumDynamics {
  double g_over_l;         // g / l
  double damping_gain;     // d / (m l^2)
  double inverse_inertia;  // 1 / (m l^2)
  tcbench::ZeroOrderHoldRk4 hold;

  template <class T>
  void operator()(const Eigen::Matrix<T, 2, 1>& x, const Eigen::Matrix<T, 1, 1>& u,
                  Eigen::Matrix<T, 2, 1>& out) const {
    const T a(g_over_l), d(damping_gain), b(inverse_inertia);
    auto rhs = [&](const Eigen::Matrix<T, 2, 1>& s, const Eigen::Matrix<T, 1, 1>& v) {
      using std::sin;  // AutoDiff scalars find their sin by argument-dependent lookup
      Eigen::Matrix<T, 2, 1> ds;
      ds(0) = s(1);
      ds(1) = a * sin(s(0)) - d * s(1) + b * v(0);
      return ds;
    };
    out = hold(rhs, x, u);
  }
};

// The factory: every parameter is there and of its kind (the registry checked); what only the model
// knows is checked here, naming the parameter as "parameter 'NAME'" so that a suite points at it.
tcbench::Problem make_pendulum(const tcbench::ResolvedParameters& p) {
  const double m = p.at("mass"), l = p.at("length"), theta_max = p.at("theta_max");
  if (theta_max >= std::numbers::pi / 2) {
    throw tcbench::Error(
        fmt::format("system 'pendulum': parameter 'theta_max' must be < pi/2 (the box must keep the bob "
                    "above the pivot), "
                    "got {}",
                    theta_max));
  }
  const double inertia = m * l * l;
  const PendulumDynamics dynamics{p.at("gravity") / l, p.at("damping") / inertia, 1.0 / inertia,
                                  tcbench::ZeroOrderHoldRk4(p.at("dt"), static_cast<int>(p.at("substeps")))};
  tcbench::Vector upper(2);
  upper << theta_max, p.at("omega_max");
  const tcbench::Box state_box{-upper, upper};
  const tcbench::Box input_box = tcbench::Box::uniform(1, -p.at("u_max"), p.at("u_max"));
  tcbench::Matrix Q = tcbench::Matrix::Zero(2, 2);
  Q.diagonal() << p.at("q_theta"), p.at("q_omega");
  return {tcbench::make_autodiff_system<2, 1>("pendulum", dynamics, state_box, input_box,
                                              tcbench::parameter_list(p)),
          tcbench::StageCost(Q, p.at("r") * tcbench::Matrix::Identity(1, 1))};
}

}  // namespace

void register_pendulum() {
  using tcbench::ParameterKind;
  tcbench::register_system(
      {"pendulum",
       "inverted pendulum with a torque limit, RK4 under zero-order hold (tcbench's examples/pendulum.cpp)",
       {{"mass", 1.0, "bob mass, kg", ParameterKind::kPositive},
        {"length", 1.0, "rod length, m", ParameterKind::kPositive},
        {"damping", 0.1, "viscous friction at the pivot, N m s", ParameterKind::kReal},
        {"gravity", 9.81, "gravitational acceleration, m/s^2", ParameterKind::kPositive},
        {"dt", 0.05, "sampling time, s", ParameterKind::kPositive},
        {"substeps", 2, "RK4 sub-steps per sample", ParameterKind::kPositiveInteger},
        {"theta_max", 0.8, "state box |theta| <= theta_max, rad (< pi/2)", ParameterKind::kPositive},
        {"omega_max", 3.0, "state box |theta'| <= omega_max, rad/s", ParameterKind::kPositive},
        {"u_max", 6.0, "torque limit |u| <= u_max, N m", ParameterKind::kPositive},
        {"q_theta", 1.0, "Q = diag(q_theta, q_omega)", ParameterKind::kPositive},
        {"q_omega", 0.1, "Q = diag(q_theta, q_omega)", ParameterKind::kPositive},
        {"r", 0.01, "R = r", ParameterKind::kPositive}}},
      make_pendulum);
}

}  // namespace example
