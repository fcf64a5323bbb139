// Chen & Allgower (1998) quasi-infinite-horizon example (theory §7.1), integrated with RK4 under
// zero-order hold. The stage cost is the sampled continuous cost delta * (x'Qx + u'Ru).
#include "systems/autodiff_system.hpp"
#include "systems/models.hpp"

namespace tcbench::detail {
namespace {

class ChenAllgower final : public AutoDiffSystem<ChenAllgower, 2, 1> {
 public:
  ChenAllgower(double mu, double delta, int substeps, double x_max, double u_max)
      : AutoDiffSystem(2, 1, Box::uniform(2, -x_max, x_max), Box::uniform(1, -u_max, u_max),
                       {{"mu", mu},
                        {"delta", delta},
                        {"substeps", static_cast<double>(substeps)},
                        {"x_max", x_max},
                        {"u_max", u_max}}),
        mu_(mu),
        h_(delta / substeps),
        substeps_(substeps) {}

  [[nodiscard]] std::string name() const override { return "chen-allgower"; }

  template <class T>
  void dynamics(const Eigen::Matrix<T, 2, 1>& x, const Eigen::Matrix<T, 1, 1>& u,
                Eigen::Matrix<T, 2, 1>& out) const {
    const T mu(mu_), one_minus_mu(1.0 - mu_), four(4.0);
    auto rhs = [&](const Eigen::Matrix<T, 2, 1>& s, const Eigen::Matrix<T, 1, 1>& v) {
      Eigen::Matrix<T, 2, 1> d;
      d(0) = s(1) + v(0) * (mu + one_minus_mu * s(0));
      d(1) = s(0) + v(0) * (mu - four * one_minus_mu * s(1));
      return d;
    };
    out = x;
    for (int i = 0; i < substeps_; ++i) out = rk4_step(rhs, out, u, h_);
  }

 private:
  double mu_;
  double h_;
  int substeps_;
};

}  // namespace

Problem make_chen_allgower(const ResolvedParameters& p) {
  const double delta = p.at("delta");
  auto system = std::make_shared<ChenAllgower>(p.at("mu"), delta, static_cast<int>(p.at("substeps")),
                                               p.at("x_max"), p.at("u_max"));
  return Problem{system, StageCost(delta * 0.5 * Matrix::Identity(2, 2), delta * Matrix::Identity(1, 1))};
}

}  // namespace tcbench::detail
