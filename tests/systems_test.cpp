// Every registered system: exact derivatives against central finite differences at random points.
#include <gtest/gtest.h>

#include <random>

#include "tcbench/error.hpp"
#include "tcbench/systems/catalog.hpp"

namespace tcbench {
namespace {

// Random point strictly inside the boxes (shrunk so that finite-difference probes stay in the domain).
Vector random_in(const Box& box, std::mt19937& rng, double shrink = 0.8) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  Vector z(box.dim());
  for (int i = 0; i < box.dim(); ++i) {
    const double lo = std::max(box.lower(i), -10.0), hi = std::min(box.upper(i), 10.0);
    const double mid = 0.5 * (lo + hi), half = 0.5 * (hi - lo) * shrink;
    z(i) = mid + half * unit(rng);
  }
  return z;
}

// The probes of a central difference in component j of z = (x, u): z + h e_j and z - h e_j.
struct Probes {
  Vector xp, up, xm, um;
};
Probes central_probes(const Vector& x, const Vector& u, int j, double h) {
  Probes p{x, u, x, u};
  const auto nx = static_cast<int>(x.size());
  if (j < nx) {
    p.xp(j) += h;
    p.xm(j) -= h;
  } else {
    p.up(j - nx) += h;
    p.um(j - nx) -= h;
  }
  return p;
}

class SystemDerivatives : public ::testing::TestWithParam<std::string> {};

TEST_P(SystemDerivatives, JacobiansMatchFiniteDifferences) {
  const Problem p = make_problem(GetParam());
  const System& s = *p.system;
  const int nx = s.nx(), nu = s.nu();
  std::mt19937 rng(7);
  for (int trial = 0; trial < 20; ++trial) {
    const Vector x = random_in(s.state_box(), rng), u = random_in(s.input_box(), rng);
    Vector fx(nx);
    Matrix A(nx, nx), B(nx, nu);
    s.linearize(x, u, fx, A, B);
    EXPECT_LE((fx - s.f(x, u)).norm(), 1e-14 * (1 + fx.norm()));
    const double h = 1e-6;
    for (int j = 0; j < nx + nu; ++j) {
      const auto [xp, up, xm, um] = central_probes(x, u, j, h);
      const Vector fd = (s.f(xp, up) - s.f(xm, um)) / (2 * h);
      const Vector exact = j < nx ? Vector(A.col(j)) : Vector(B.col(j - nx));
      EXPECT_LE((fd - exact).norm(), 1e-6 * (1 + exact.norm())) << GetParam() << " column " << j;
    }
  }
}

TEST_P(SystemDerivatives, LambdaHessianMatchesFiniteDifferencesOfJacobian) {
  const Problem p = make_problem(GetParam());
  const System& s = *p.system;
  const int nx = s.nx(), nu = s.nu(), nz = nx + nu;
  std::mt19937 rng(11);
  std::normal_distribution<double> normal;
  for (int trial = 0; trial < 10; ++trial) {
    const Vector x = random_in(s.state_box(), rng), u = random_in(s.input_box(), rng);
    Vector lambda(nx);
    for (int i = 0; i < nx; ++i) lambda(i) = normal(rng);
    Matrix H(nz, nz);
    s.lambda_hessian(x, u, lambda, H);
    EXPECT_LE((H - H.transpose()).norm(), 1e-10 * (1 + H.norm()));
    // d/dz_j of the gradient lambda' [A B] by central differences.
    const double h = 1e-5;
    Matrix fd(nz, nz);
    for (int j = 0; j < nz; ++j) {
      const auto [xp, up, xm, um] = central_probes(x, u, j, h);
      auto grad = [&](const Vector& xx, const Vector& uu) {
        Vector fx(nx);
        Matrix A(nx, nx), B(nx, nu);
        s.linearize(xx, uu, fx, A, B);
        Vector g(nz);
        g << A.transpose() * lambda, B.transpose() * lambda;
        return g;
      };
      fd.col(j) = (grad(xp, up) - grad(xm, um)) / (2 * h);
    }
    EXPECT_LE((fd - H).norm(), 1e-5 * (1 + H.norm())) << GetParam() << "\nexact\n" << H << "\nfd\n" << fd;
  }
}

TEST_P(SystemDerivatives, OriginIsAnEquilibrium) {
  const Problem p = make_problem(GetParam());
  const Vector f0 = p.system->f(Vector::Zero(p.nx()), Vector::Zero(p.nu()));
  EXPECT_LE(f0.norm(), 1e-12);
  EXPECT_TRUE(p.system->state_box().contains(Vector::Zero(p.nx())));
}

INSTANTIATE_TEST_SUITE_P(AllSystems, SystemDerivatives, ::testing::ValuesIn(system_names()),
                         [](const auto& param_info) {
                           std::string n = param_info.param;
                           for (auto& c : n) {
                             if (c == '-') c = '_';
                           }
                           return n;
                         });

TEST(SystemCatalog, RejectsUnknownNamesAndParameters) {
  EXPECT_THROW(make_problem("no-such-system"), Error);
  EXPECT_THROW(make_problem("orbital", {{"no_such_parameter", 1.0}}), Error);
  EXPECT_THROW(make_problem("orbital", {{"dt", -1.0}}), Error);
  EXPECT_NO_THROW(make_problem("orbital", {{"dt", 0.01}}));
}

TEST(Orbital, MatchesSeedModel) {
  // theory §1: x+ = x + dt [x3, x4, 2x4 - (1+x1)(r^-3 - 1) + u1, -2x3 - x2(r^-3 - 1) + u2].
  const Problem p = make_problem("orbital");
  Vector x(4), u(2);
  x << 0.1, -0.2, 0.3, -0.05;
  u << 0.5, -1.0;
  const double dt = 0.05, r = std::sqrt(1.1 * 1.1 + 0.04), g = 1 / (r * r * r) - 1;
  Vector expected(4);
  expected << 0.1 + dt * 0.3, -0.2 + dt * -0.05, 0.3 + dt * (2 * -0.05 - 1.1 * g + 0.5),
      -0.05 + dt * (-2 * 0.3 + 0.2 * g - 1.0);
  EXPECT_LE((p.system->f(x, u) - expected).norm(), 1e-15);
  EXPECT_DOUBLE_EQ(p.cost.Q()(0, 0), 50.0);
  EXPECT_DOUBLE_EQ(p.cost.R()(1, 1), 1.0);
  EXPECT_DOUBLE_EQ(p.system->state_box().upper(3), 0.5);
  EXPECT_DOUBLE_EQ(p.system->input_box().lower(0), -2.0);
}

}  // namespace
}  // namespace tcbench
