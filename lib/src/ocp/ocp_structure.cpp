// Problem (7) evaluated stage by stage for the interior-point method (ocp/ocp_structure.hpp): function
// values, derivatives written straight into the Riccati recursion's stage storage, and the KKT solves.
#include "ocp/ocp_structure.hpp"

#include "ocp/non_finite_probe.hpp"
#include "ocp/riccati_kkt.hpp"

namespace tcbench::detail {
namespace {

template <int NX, int NU>
class StagedOcp final : public OcpStructure {
  using Kkt = RiccatiKkt<NX, NU>;
  using MatX = typename Kkt::MatX;
  using MatU = typename Kkt::MatU;
  using VecX = typename Kkt::VecX;
  using VecU = typename Kkt::VecU;

 public:
  explicit StagedOcp(const OcpLayout& layout)
      : lay_(layout),
        kkt_(layout),
        sigma_(layout.num_variables()),
        Q_(layout.nx, layout.nx),
        R_(layout.nu, layout.nu),
        x0_(layout.nx),
        fx_(layout.nx) {}

  [[nodiscard]] int num_variables() const override { return lay_.num_variables(); }
  [[nodiscard]] int num_constraints() const override { return lay_.num_constraints(); }

  void bind(const Problem& problem, const TerminalCost& terminal, const VectorView& x0) override {
    system_ = problem.system.get();
    cost_ = &problem.cost;
    terminal_ = &terminal;
    Q_ = problem.cost.Q();
    R_ = problem.cost.R();
    x0_ = x0;
    problem_ = &problem;
    non_finite_.reset();
  }

  bool values(const Vector& z, Vector& g, double& objective) override {
    double total = 0.0;
    for (int k = 0; k < lay_.horizon; ++k) {
      const auto x = state(z, k);
      const auto u = input(z, k);
      system_->step(x, u, fx_);
      g.template segment<NX>(lay_.g_index(k), lay_.nx) = fx_ - state(z, k + 1);
      total += cost_->value(x, u);
    }
    objective = total + terminal_->value(state(z, lay_.horizon));
    return finite_or_noted(
        std::isfinite(objective) && g.allFinite(), z, nullptr,
        bit(ModelFunction::kDynamics) | bit(ModelFunction::kStageCost) | bit(ModelFunction::kTerminalCost));
  }

  bool first_order(const Vector& z, Vector& g, double& objective, Vector& gradient) override {
    double total = 0.0;
    bool finite = true;
    for (int k = 0; k < lay_.horizon; ++k) {
      auto& s = kkt_.stage(k);
      const auto x = state(z, k);
      const auto u = input(z, k);
      system_->linearize(x, u, fx_, s.A, s.B);
      finite = finite && s.A.allFinite() && s.B.allFinite();
      g.template segment<NX>(lay_.g_index(k), lay_.nx) = fx_ - state(z, k + 1);
      total += cost_->value(x, u);
      gradient.template segment<NU>(lay_.u_index(k), lay_.nu).noalias() = 2.0 * (R_ * u);
      if (k > 0) gradient.template segment<NX>(lay_.x_index(k), lay_.nx).noalias() = 2.0 * (Q_ * x);
    }
    const auto xN = state(z, lay_.horizon);
    objective = total + terminal_->value(xN);
    terminal_->gradient(xN, gradient.segment(lay_.x_index(lay_.horizon), lay_.nx));
    return finite_or_noted(finite && std::isfinite(objective) && g.allFinite() && gradient.allFinite(), z,
                           nullptr, kFirstOrder);
  }

  void jacobian_transpose_times(const Vector& y, Vector& out) const override {
    const int N = lay_.horizon, nx = lay_.nx, nu = lay_.nu;
    for (int k = 0; k < N; ++k) {
      const auto& s = kkt_.stage(k);
      const auto yk = y.template segment<NX>(lay_.g_index(k), nx);
      out.template segment<NU>(lay_.u_index(k), nu).noalias() = s.B.transpose() * yk;
      if (k > 0) {
        auto ox = out.template segment<NX>(lay_.x_index(k), nx);
        ox.noalias() = s.A.transpose() * yk;
        ox -= y.template segment<NX>(lay_.g_index(k - 1), nx);
      }
    }
    out.template segment<NX>(lay_.x_index(N), nx) = -y.template segment<NX>(lay_.g_index(N - 1), nx);
  }

  bool hessian(const Vector& z, const Vector& lambda, double objective_factor) override {
    const int nx = lay_.nx, nu = lay_.nu;
    bool finite = true;
    for (int k = 0; k < lay_.horizon; ++k) {
      auto& W = kkt_.stage(k).W;
      const Eigen::Map<const VecX> lam(lambda.data() + lay_.g_index(k), nx);
      system_->lambda_hessian(state(z, k), input(z, k), lam, W);
      W.template block<NX, NX>(0, 0, nx, nx) += (2.0 * objective_factor) * Q_;
      W.template block<NU, NU>(nx, nx, nu, nu) += (2.0 * objective_factor) * R_;
      finite = finite && W.allFinite();
    }
    MatX& WN = kkt_.terminal_hessian();
    terminal_->hessian(state(z, lay_.horizon), WN);
    WN *= objective_factor;
    return finite_or_noted(finite && WN.allFinite(), z, &lambda,
                           bit(ModelFunction::kLambdaHessian) | bit(ModelFunction::kTerminalHessian));
  }

  bool factor(const Vector& sigma, double delta_w, bool identity_hessian,
              const Vector* dual_regularization) override {
    sigma_ = sigma;  // kept for multiply()
    delta_ = delta_w;
    identity_ = identity_hessian;
    return kkt_.factor(sigma, delta_w, identity_hessian, dual_regularization);
  }

  void solve(const Vector& gradient, const Vector& g, Vector& dz, Vector& lambda_plus) override {
    kkt_.solve(gradient, g, dz, lambda_plus);
  }

  void multiply(const Vector& dz, const Vector& lambda, Vector& out_z, Vector& out_g) const override {
    const int N = lay_.horizon, nx = lay_.nx, nu = lay_.nu;
    for (int k = 0; k < N; ++k) {
      const auto& s = kkt_.stage(k);
      const auto du = dz.template segment<NU>(lay_.u_index(k), nu);
      const auto lam = lambda.template segment<NX>(lay_.g_index(k), nx);
      auto ou = out_z.template segment<NU>(lay_.u_index(k), nu);
      auto og = out_g.template segment<NX>(lay_.g_index(k), nx);
      if (identity_) {
        ou = du;
      } else {
        ou.noalias() = s.W.template block<NU, NU>(nx, nx, nu, nu) * du;
      }
      ou.noalias() += s.B.transpose() * lam;
      og.noalias() = s.B * du;
      og -= dz.template segment<NX>(lay_.x_index(k + 1), nx);
      if (k == 0) continue;  // dx_0 = 0
      const auto dx = dz.template segment<NX>(lay_.x_index(k), nx);
      auto ox = out_z.template segment<NX>(lay_.x_index(k), nx);
      if (identity_) {
        ox = dx;
      } else {
        ox.noalias() = s.W.template block<NX, NX>(0, 0, nx, nx) * dx;
        ox.noalias() += s.W.template block<NX, NU>(0, nx, nx, nu) * du;
        ou.noalias() += s.W.template block<NU, NX>(nx, 0, nu, nx) * dx;
      }
      ox.noalias() += s.A.transpose() * lam;
      ox -= lambda.template segment<NX>(lay_.g_index(k - 1), nx);
      og.noalias() += s.A * dx;
    }
    const auto dxN = dz.template segment<NX>(lay_.x_index(N), nx);
    auto oN = out_z.template segment<NX>(lay_.x_index(N), nx);
    if (identity_) {
      oN = dxN;
    } else {
      oN.noalias() = kkt_.terminal_hessian() * dxN;
    }
    oN -= lambda.template segment<NX>(lay_.g_index(N - 1), nx);
    if (!identity_) out_z.array() += (sigma_.array() + delta_) * dz.array();
  }

 private:
  static constexpr ModelFunctions kFirstOrder =
      bit(ModelFunction::kDynamics) | bit(ModelFunction::kJacobian) | bit(ModelFunction::kStageCost) |
      bit(ModelFunction::kTerminalCost) | bit(ModelFunction::kTerminalGradient);

  // `finite`; when false, remembers the first non-finite value among `which` at z (and the dynamics'
  // multipliers `lambda`, for the Hessian), unless one was found since bind().
  bool finite_or_noted(bool finite, const Vector& z, const Vector* lambda, ModelFunctions which) {
    if (finite || non_finite_) return finite;
    non_finite_ = first_non_finite_in_ocp(
        *problem_, *terminal_, lay_.horizon,
        [&](int k) {
          OcpPoint p;
          p.x = state(z, k);
          if (k == lay_.horizon) return p;
          p.u = input(z, k);
          if (lambda != nullptr) p.lambda = lambda->segment(lay_.g_index(k), lay_.nx);
          return p;
        },
        which);
    return finite;
  }

  // x_k (x_0 is data, not a variable) and u_k as fixed-size views into z.
  Eigen::Map<const VecX> state(const Vector& z, int k) const {
    return {k == 0 ? x0_.data() : z.data() + lay_.x_index(k), lay_.nx};
  }
  Eigen::Map<const VecU> input(const Vector& z, int k) const { return {z.data() + lay_.u_index(k), lay_.nu}; }

  OcpLayout lay_;
  Kkt kkt_;
  const Problem* problem_ = nullptr;
  const System* system_ = nullptr;
  const StageCost* cost_ = nullptr;
  const TerminalCost* terminal_ = nullptr;
  Vector sigma_;  // of the last factorisation
  double delta_ = 0.0;
  bool identity_ = false;
  MatX Q_;
  MatU R_;
  VecX x0_, fx_;
};

}  // namespace

std::unique_ptr<OcpStructure> make_ocp_structure(int nx, int nu, int horizon) {
  const OcpLayout layout{nx, nu, horizon};
  if (nx == 4 && nu == 2) return std::make_unique<StagedOcp<4, 2>>(layout);
  if (nx == 2 && nu == 1) return std::make_unique<StagedOcp<2, 1>>(layout);
  if (nx == 1 && nu == 1) return std::make_unique<StagedOcp<1, 1>>(layout);
  return std::make_unique<StagedOcp<Eigen::Dynamic, Eigen::Dynamic>>(layout);
}

}  // namespace tcbench::detail
