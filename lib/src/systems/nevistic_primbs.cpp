// Nevistic & Primbs (1996) system with a known continuous-time value function V*(x) = x1^2/2 + x2^2
// (theory §7.3), RK4 under zero-order hold; stage cost dt * (x'x + u^2).
#include <cmath>

#include "systems/autodiff_system.hpp"
#include "systems/models.hpp"

namespace tcbench::detail {
namespace {

class NevisticPrimbs final : public AutoDiffSystem<NevisticPrimbs, 2, 1> {
 public:
  NevisticPrimbs(double dt, int substeps, double x_max, double u_max)
      : AutoDiffSystem(
            2, 1, Box::uniform(2, -x_max, x_max), Box::uniform(1, -u_max, u_max),
            {{"dt", dt}, {"substeps", static_cast<double>(substeps)}, {"x_max", x_max}, {"u_max", u_max}}),
        h_(dt / substeps),
        substeps_(substeps) {}

  [[nodiscard]] std::string name() const override { return "nevistic-primbs"; }

  template <class T>
  void dynamics(const Eigen::Matrix<T, 2, 1>& x, const Eigen::Matrix<T, 1, 1>& u,
                Eigen::Matrix<T, 2, 1>& out) const {
    using std::cos;
    const T half(0.5), two(2.0), one(1.0);
    auto rhs = [&](const Eigen::Matrix<T, 2, 1>& s, const Eigen::Matrix<T, 1, 1>& v) {
      const T c = cos(two * s(0)) + two;
      Eigen::Matrix<T, 2, 1> d;
      d(0) = -s(0) + s(1);
      d(1) = -half * s(0) - half * s(1) * (one - c * c) + c * v(0);
      return d;
    };
    out = x;
    for (int i = 0; i < substeps_; ++i) out = rk4_step(rhs, out, u, h_);
  }

 private:
  double h_;
  int substeps_;
};

}  // namespace

Problem make_nevistic_primbs(const ResolvedParameters& p) {
  const double dt = p.at("dt");
  auto system =
      std::make_shared<NevisticPrimbs>(dt, static_cast<int>(p.at("substeps")), p.at("x_max"), p.at("u_max"));
  return Problem{system, StageCost(dt * Matrix::Identity(2, 2), dt * Matrix::Identity(1, 1))};
}

}  // namespace tcbench::detail
