#pragma once
// Private: the Riccati recursion that solves the condensed KKT system of problem (7),
//
//   [H  J'] [dz     ]     [gradient]
//   [J  -D] [lambda+] = - [g       ],   H = blockdiag(H_0, ..., H_{N-1}, H_N),  D >= 0 diagonal,
//
// as an LQ problem in (dx_k, du_k) with the linearised dynamics dx_{k+1} = A_k dx_k + B_k du_k + g_k - D_k
// lambda+_k and dx_0 = 0 (x_0 is data). D = 0 is the Newton system of the interior-point method; D > 0
// comes from the restoration phase, whose slacks p, n on the dynamics are eliminated into it.
//
// Backward, with (P, p) the cost-to-go of node k+1:
//
//   (D > 0 only)  S = D_k^{1/2},  M = I + S P S = Lm Lm',  P <- S^{-1} M^{-1} S P,  p <- S^{-1} M^{-1} S p
//   Rt = H_uu + B'PB,  St = H_ux + B'PA,  Rt = L L',  Y = L^{-1} St,  y = L^{-1} (r + B'(p + P g_k))
//   P_k = H_xx + A'PA - Y'Y,  p_k = q + A'(p + P g_k) - Y'y
//
// and forward du_k = -L^{-T} (Y dx_k + y), a = A dx_k + B du_k + g_k, lambda+_k = P a + p (the multiplier
// of g_k is the gradient of the cost-to-go at node k+1), dx_{k+1} = a - D_k lambda+_k. (With D > 0 the
// cost-to-go is minimised over a slack w in dx_{k+1} = a + w penalised by w'D^{-1}w/2: (I + P D)^{-1} P,
// written so that nothing cancels, as D spans many orders of magnitude.) With x_0 fixed and x_N free the
// KKT matrix has inertia (n, m, 0) exactly when every Rt (and every M) is positive definite, so a failed
// Cholesky is the inertia test. H_0's x-blocks and P_0 are never needed (dx_0 = 0).
//
// Template parameters are the compile-time sizes (Eigen::Dynamic for any); storage is allocated in the
// constructor only, and the sweeps run on fixed-size matrices when the sizes are known.

#include <Eigen/Core>

#include <vector>

#include "ocp/ocp_layout.hpp"
#include "small_cholesky.hpp"

namespace tcbench::detail {

template <int NX, int NU>
class RiccatiKkt {
 public:
  static constexpr int kNz = (NX == Eigen::Dynamic || NU == Eigen::Dynamic) ? Eigen::Dynamic : NX + NU;
  using MatX = Eigen::Matrix<double, NX, NX>;
  using MatXU = Eigen::Matrix<double, NX, NU>;
  using MatU = Eigen::Matrix<double, NU, NU>;
  using MatUX = Eigen::Matrix<double, NU, NX>;
  using MatZ = Eigen::Matrix<double, kNz, kNz>;
  using VecX = Eigen::Matrix<double, NX, 1>;
  using VecU = Eigen::Matrix<double, NU, 1>;

  /// Stage k: inputs A, B (linearised dynamics) and W (Hessian of the Lagrangian in (x_k, u_k)) are set
  /// by the owner; the rest is the recursion's: L, Y, y of the stage, P, p the cost-to-go of node k
  /// (k >= 1), and with D > 0 the regularised cost-to-go Pt, pt of node k+1, sd = D_k^{1/2} and the
  /// Cholesky factor Lm of M.
  struct Stage {
    MatX A;
    MatXU B;
    MatZ W;
    MatU L;
    MatUX Y;
    VecU y;
    MatX P;
    VecX p;
    MatX Pt;
    VecX pt;
    MatX Lm;
    VecX sd;
  };

  explicit RiccatiKkt(const OcpLayout& layout)
      : lay_(layout),
        stages_(static_cast<std::size_t>(layout.horizon), make_stage(layout.nx, layout.nu)),
        WN_(layout.nx, layout.nx),
        PN_(layout.nx, layout.nx),
        pN_(layout.nx),
        PA_(layout.nx, layout.nx),
        PB_(layout.nx, layout.nu),
        Rt_(layout.nu, layout.nu),
        s_(layout.nx),
        dx_(layout.nx),
        dxn_(layout.nx),
        du_(layout.nu) {}

  Stage& stage(int k) { return stages_[static_cast<std::size_t>(k)]; }
  [[nodiscard]] const Stage& stage(int k) const { return stages_[static_cast<std::size_t>(k)]; }
  /// Hessian of the terminal cost (scaled), set by the owner.
  MatX& terminal_hessian() { return WN_; }
  [[nodiscard]] const MatX& terminal_hessian() const { return WN_; }

  /// Backward matrix recursion for H = W + diag(sigma) + delta I (or H = I) and the dual regularisation
  /// D (nullptr: D = 0; otherwise D > 0). False on wrong inertia.
  bool factor(const Eigen::VectorXd& sigma, double delta, bool identity, const Eigen::VectorXd* D) {
    const int N = lay_.horizon, nx = lay_.nx, nu = lay_.nu;
    regularized_ = D != nullptr;
    if (identity) {
      PN_.setIdentity();
    } else {
      PN_ = WN_;
      PN_.diagonal() += sigma.template segment<NX>(lay_.x_index(N), nx);
      PN_.diagonal().array() += delta;
    }
    for (int k = N - 1; k >= 0; --k) {
      Stage& s = stage(k);
      const MatX* P = (k + 1 == N) ? &PN_ : &stage(k + 1).P;
      if (regularized_) {
        if (!regularize_node(s, *P, *D, k)) return false;
        P = &s.Pt;
      }
      PB_.noalias() = *P * s.B;
      if (identity) {
        Rt_.setIdentity();
      } else {
        Rt_ = s.W.template block<NU, NU>(nx, nx, nu, nu);
        Rt_.diagonal() += sigma.template segment<NU>(lay_.u_index(k), nu);
        Rt_.diagonal().array() += delta;
      }
      Rt_.noalias() += s.B.transpose() * PB_;
      if (!cholesky_in_place(Rt_)) return false;
      s.L = Rt_;
      if (k == 0) break;  // x_0 is data: node 0 has no cost-to-go to compute
      reduce_node(s, *P, sigma, delta, identity, k);
    }
    return true;
  }

  /// Vector recursion and forward rollout with the last factorisation (see the file comment).
  void solve(const Eigen::VectorXd& grad, const Eigen::VectorXd& g, Eigen::VectorXd& dz,
             Eigen::VectorXd& lambda_plus) {
    const int N = lay_.horizon, nx = lay_.nx, nu = lay_.nu;
    pN_ = grad.template segment<NX>(lay_.x_index(N), nx);
    for (int k = N - 1; k >= 0; --k) {
      Stage& s = stage(k);
      if (regularized_) {
        s.pt = s.sd.cwiseProduct(next_p(k));
        solve_lower(s.Lm, s.pt);
        solve_lower_transposed(s.Lm, s.pt);
        s.pt = s.pt.cwiseQuotient(s.sd);
      }
      s_ = next_p_used(k);
      s_.noalias() += next_P_used(k) * g.template segment<NX>(lay_.g_index(k), nx);
      s.y = grad.template segment<NU>(lay_.u_index(k), nu);
      s.y.noalias() += s.B.transpose() * s_;
      solve_lower(s.L, s.y);
      if (k == 0) break;
      s.p = grad.template segment<NX>(lay_.x_index(k), nx);
      s.p.noalias() += s.A.transpose() * s_;
      s.p.noalias() -= s.Y.transpose() * s.y;
    }
    forward(g, dz, lambda_plus);
  }

 private:
  static Stage make_stage(int nx, int nu) {
    return Stage{MatX(nx, nx), MatXU(nx, nu), MatZ(nx + nu, nx + nu), MatU(nu, nu), MatUX(nu, nx), VecU(nu),
                 MatX(nx, nx), VecX(nx),      MatX(nx, nx),           VecX(nx),     MatX(nx, nx),  VecX(nx)};
  }

  // The cost-to-go of node k+1 as stage k sees it: regularised by D_k, or as computed.
  const VecX& next_p(int k) const { return k + 1 == lay_.horizon ? pN_ : stage(k + 1).p; }
  const VecX& next_p_used(int k) const { return regularized_ ? stage(k).pt : next_p(k); }
  const MatX& next_P_used(int k) const {
    if (regularized_) return stage(k).Pt;
    return k + 1 == lay_.horizon ? PN_ : stage(k + 1).P;
  }

  // Pt = S^{-1} M^{-1} S P with S = D_k^{1/2}, M = I + S P S. (Equal to P - (S P)' M^{-1} (S P), which
  // cancels when S P S is large.) False when M is not positive definite.
  bool regularize_node(Stage& s, const MatX& P, const Eigen::VectorXd& D, int k) {
    s.sd = D.template segment<NX>(lay_.g_index(k), lay_.nx).cwiseSqrt();
    s.Pt = s.sd.asDiagonal() * P;  // S P
    s.Lm = s.Pt * s.sd.asDiagonal();
    s.Lm.diagonal().array() += 1.0;
    if (!cholesky_in_place(s.Lm)) return false;
    solve_lower(s.Lm, s.Pt);
    solve_lower_transposed(s.Lm, s.Pt);
    s.Pt = s.sd.cwiseInverse().asDiagonal() * s.Pt;
    PA_ = s.Pt.transpose();
    s.Pt = 0.5 * (s.Pt + PA_);
    return true;
  }

  // P_k = H_xx + A'PA - Y'Y with Y = L^{-1} St, St = H_ux + B'PA (PB_ already holds P B).
  void reduce_node(Stage& s, const MatX& P, const Eigen::VectorXd& sigma, double delta, bool identity,
                   int k) {
    const int nx = lay_.nx, nu = lay_.nu;
    PA_.noalias() = P * s.A;
    if (identity) {
      s.Y.setZero();
      s.P.setIdentity();
    } else {
      s.Y = s.W.template block<NU, NX>(nx, 0, nu, nx);
      s.P = s.W.template block<NX, NX>(0, 0, nx, nx);
      s.P.diagonal() += sigma.template segment<NX>(lay_.x_index(k), nx);
      s.P.diagonal().array() += delta;
    }
    s.Y.noalias() += s.B.transpose() * PA_;
    solve_lower(s.L, s.Y);
    s.P.noalias() += s.A.transpose() * PA_;
    s.P.noalias() -= s.Y.transpose() * s.Y;
    // Rounding makes P slightly unsymmetric; the recursion assumes symmetry.
    PA_ = s.P.transpose();
    s.P = 0.5 * (s.P + PA_);
  }

  void forward(const Eigen::VectorXd& g, Eigen::VectorXd& dz, Eigen::VectorXd& lambda_plus) {
    const int N = lay_.horizon, nx = lay_.nx, nu = lay_.nu;
    dx_.setZero();
    for (int k = 0; k < N; ++k) {
      const Stage& s = stage(k);
      du_ = s.y;
      if (k > 0) du_.noalias() += s.Y * dx_;
      solve_lower_transposed(s.L, du_);
      du_ = -du_;
      dz.template segment<NU>(lay_.u_index(k), nu) = du_;
      dxn_ = g.template segment<NX>(lay_.g_index(k), nx);
      if (k > 0) dxn_.noalias() += s.A * dx_;
      dxn_.noalias() += s.B * du_;
      auto lam = lambda_plus.template segment<NX>(lay_.g_index(k), nx);
      lam = next_p_used(k);
      lam.noalias() += next_P_used(k) * dxn_;
      if (regularized_) dxn_ -= s.sd.cwiseProduct(s.sd).cwiseProduct(lam);
      dz.template segment<NX>(lay_.x_index(k + 1), nx) = dxn_;
      dx_ = dxn_;
    }
  }

  OcpLayout lay_;
  std::vector<Stage> stages_;
  MatX WN_, PN_;
  VecX pN_;
  bool regularized_ = false;
  // Workspace of the sweeps.
  MatX PA_;
  MatXU PB_;
  MatU Rt_;
  VecX s_, dx_, dxn_;
  VecU du_;
};

}  // namespace tcbench::detail
