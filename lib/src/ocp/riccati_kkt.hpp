#pragma once
// Private: the Riccati recursion that solves the condensed KKT system of problem (7),
//
//   [H  J'] [dz     ]     [gradient]
//   [J  0 ] [lambda+] = - [g       ],   H = blockdiag(H_0, ..., H_{N-1}, H_N),
//
// as the equality-constrained LQ problem  min sum_k 1/2 [dx;du]' H_k [dx;du] + gradient' dz  subject to
// dx_{k+1} = A_k dx_k + B_k du_k + g_k, dx_0 = 0 (x_0 is data). Backward, with (P, p) the cost-to-go of
// node k+1:
//
//   Rt = H_uu + B'PB,  St = H_ux + B'PA,  Rt = L L' (Cholesky),  Y = L^{-1} St,  y = L^{-1} (r + B'(p + P
//   g_k)) P_k = H_xx + A'PA - Y'Y,  p_k = q + A'(p + P g_k) - Y'y
//
// and forward du_k = -L^{-T} (Y dx_k + y), dx_{k+1} = A dx_k + B du_k + g_k, lambda+_k = P_{k+1} dx_{k+1} +
// p_{k+1} (the multiplier of g_k is the gradient of the cost-to-go at x_{k+1}). With x_0 fixed and x_N
// free, the KKT matrix has inertia (n, m, 0) exactly when every Rt is positive definite, so a failed
// Cholesky is the inertia test. H_0's x-blocks and P_0 are never needed (dx_0 = 0).
//
// Template parameters are the compile-time sizes (Eigen::Dynamic for any); storage is allocated in the
// constructor only, and the sweeps run on fixed-size matrices when the sizes are known.

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <vector>

namespace tcbench::detail {

/// Sizes and the offsets of the flat layout z = [u_0, x_1, u_1, ..., u_{N-1}, x_N], g = [g_0, ..., g_{N-1}].
struct StageLayout {
  int nx = 0;
  int nu = 0;
  int horizon = 0;
  [[nodiscard]] int nb() const { return nx + nu; }
  [[nodiscard]] int u_index(int k) const { return k * nb(); }
  [[nodiscard]] int x_index(int k) const { return (k - 1) * nb() + nu; }  // k >= 1
  [[nodiscard]] int g_index(int k) const { return k * nx; }
};

/// Lower Cholesky factor of the symmetric matrix `a` in place (the upper triangle is left as it was).
/// False when a pivot is not positive, relative to the largest diagonal entry: the matrix is then not
/// (numerically) positive definite. NaN pivots fail too.
template <class M>
bool cholesky_in_place(M& a) {
  const Eigen::Index n = a.rows();
  double scale = 0.0;
  for (Eigen::Index j = 0; j < n; ++j) scale = std::max(scale, std::abs(a(j, j)));
  const double tiny = 1e-14 * scale;
  for (Eigen::Index j = 0; j < n; ++j) {
    double d = a(j, j);
    for (Eigen::Index k = 0; k < j; ++k) d -= a(j, k) * a(j, k);
    if (!(d > tiny)) return false;
    const double l = std::sqrt(d);
    a(j, j) = l;
    for (Eigen::Index i = j + 1; i < n; ++i) {
      double v = a(i, j);
      for (Eigen::Index k = 0; k < j; ++k) v -= a(i, k) * a(j, k);
      a(i, j) = v / l;
    }
  }
  return true;
}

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
  /// by the owner; L, Y, y, P, p are the recursion's (P, p: cost-to-go of node k, for k >= 1).
  struct Stage {
    MatX A;
    MatXU B;
    MatZ W;
    MatU L;
    MatUX Y;
    VecU y;
    MatX P;
    VecX p;
  };

  explicit RiccatiKkt(const StageLayout& layout)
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

  /// Backward matrix recursion for H = W + diag(sigma) + delta I (or H = I). False on wrong inertia.
  bool factor(const Eigen::VectorXd& sigma, double delta, bool identity) {
    const int N = lay_.horizon, nx = lay_.nx, nu = lay_.nu;
    if (identity) {
      PN_.setIdentity();
    } else {
      PN_ = WN_;
      PN_.diagonal() += sigma.template segment<NX>(lay_.x_index(N), nx);
      PN_.diagonal().array() += delta;
    }
    for (int k = N - 1; k >= 0; --k) {
      Stage& s = stage(k);
      const MatX& P = (k + 1 == N) ? PN_ : stage(k + 1).P;
      PB_.noalias() = P * s.B;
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
      reduce_node(s, P, sigma, delta, identity, k);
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
      const bool last = (k + 1 == N);
      s_ = last ? pN_ : stage(k + 1).p;
      s_.noalias() += (last ? PN_ : stage(k + 1).P) * g.template segment<NX>(lay_.g_index(k), nx);
      s.y = grad.template segment<NU>(lay_.u_index(k), nu);
      s.y.noalias() += s.B.transpose() * s_;
      s.L.template triangularView<Eigen::Lower>().solveInPlace(s.y);
      if (k == 0) break;
      s.p = grad.template segment<NX>(lay_.x_index(k), nx);
      s.p.noalias() += s.A.transpose() * s_;
      s.p.noalias() -= s.Y.transpose() * s.y;
    }
    dx_.setZero();
    for (int k = 0; k < N; ++k) {
      const Stage& s = stage(k);
      du_ = s.y;
      if (k > 0) du_.noalias() += s.Y * dx_;
      s.L.template triangularView<Eigen::Lower>().transpose().solveInPlace(du_);
      du_ = -du_;
      dz.template segment<NU>(lay_.u_index(k), nu) = du_;
      dxn_ = g.template segment<NX>(lay_.g_index(k), nx);
      if (k > 0) dxn_.noalias() += s.A * dx_;
      dxn_.noalias() += s.B * du_;
      dz.template segment<NX>(lay_.x_index(k + 1), nx) = dxn_;
      const bool last = (k + 1 == N);
      auto lam = lambda_plus.template segment<NX>(lay_.g_index(k), nx);
      lam = last ? pN_ : stage(k + 1).p;
      lam.noalias() += (last ? PN_ : stage(k + 1).P) * dxn_;
      dx_ = dxn_;
    }
  }

 private:
  static Stage make_stage(int nx, int nu) {
    return Stage{MatX(nx, nx),  MatXU(nx, nu), MatZ(nx + nu, nx + nu), MatU(nu, nu),
                 MatUX(nu, nx), VecU(nu),      MatX(nx, nx),           VecX(nx)};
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
    s.L.template triangularView<Eigen::Lower>().solveInPlace(s.Y);
    s.P.noalias() += s.A.transpose() * PA_;
    s.P.noalias() -= s.Y.transpose() * s.Y;
    // Rounding makes P slightly unsymmetric; the recursion assumes symmetry.
    PA_ = s.P.transpose();
    s.P = 0.5 * (s.P + PA_);
  }

  StageLayout lay_;
  std::vector<Stage> stages_;
  MatX WN_, PN_;
  VecX pN_;
  // Workspace of the sweeps.
  MatX PA_;
  MatXU PB_;
  MatU Rt_;
  VecX s_, dx_, dxn_;
  VecU du_;
};

}  // namespace tcbench::detail
