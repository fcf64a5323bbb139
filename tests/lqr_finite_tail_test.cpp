// Strategy "lqr-tail" (theory §4): exact derivatives of the finite-tail cost, the closed form for linear
// models, thread safety and allocation-free evaluation, the local LQR analysis helpers and the certificate.
#include "tcbench/terminal/lqr_finite_tail_cost.hpp"
#include "tcbench/terminal/lqr_finite_tail_strategy.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <thread>
#include <vector>

#include "strategy_test_support.hpp"
#include "tcbench/error.hpp"
#include "tcbench/horizon.hpp"
#include "tcbench/lqr.hpp"
#include "tcbench/random.hpp"
#include "tcbench/systems/catalog.hpp"
#include "tcbench/terminal/local_lqr_analysis.hpp"
#include "tcbench/terminal/option_reader.hpp"

// ---------------------------------------------------------------------------------------------
// Heap-allocation counter: glibc lets the executable replace malloc and friends; the replacements
// forward to glibc's own implementation. Not under sanitizers, which interpose malloc themselves.
#if defined(__GLIBC__) && !defined(TCBENCH_SANITIZED)
#define TCBENCH_COUNT_MALLOC 1
extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* __libc_memalign(std::size_t, std::size_t);
void __libc_free(void*);
}
namespace {
std::atomic<bool> g_counting{false};
std::atomic<long> g_allocations{0};
void note_allocation() {
  if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1, std::memory_order_relaxed);
}
}  // namespace
extern "C" {
void* malloc(std::size_t n) {
  note_allocation();
  return __libc_malloc(n);
}
void* calloc(std::size_t a, std::size_t b) {
  note_allocation();
  return __libc_calloc(a, b);
}
void* realloc(void* p, std::size_t n) {
  note_allocation();
  return __libc_realloc(p, n);
}
void* memalign(std::size_t alignment, std::size_t n) {
  note_allocation();
  return __libc_memalign(alignment, n);
}
int posix_memalign(void** out, std::size_t alignment, std::size_t n) {
  note_allocation();
  *out = __libc_memalign(alignment, n);
  return *out != nullptr ? 0 : 12;  // ENOMEM
}
void* aligned_alloc(std::size_t alignment, std::size_t n) {
  note_allocation();
  return __libc_memalign(alignment, n);
}
void free(void* p) { __libc_free(p); }
}
#endif

namespace tcbench {
namespace {

using Rng = SeededGenerator;
using test::constant;

Vector random_point(const Vector& half_width, Rng& rng) {
  Vector x(half_width.size());
  for (int i = 0; i < x.size(); ++i) x(i) = rng.symmetric(half_width(i));
  return x;
}

// Half-widths of the region in which the derivative tests sample x (inside the model's domain and where
// the K-trajectories stay meaningful).
Vector test_region(const std::string& name, int nx) {
  if (name == "orbital") return Vector::Constant(nx, 0.3);
  // The unconstrained LQR loop of chen-allgower diverges from |x_i| ~ 0.4 (the -4(1 - mu) x_2 u term).
  if (name == "chen-allgower") return Vector::Constant(nx, 0.3);
  if (name == "nevistic-primbs") return Vector::Constant(nx, 1.0);
  return Vector::Constant(nx, 0.5);
}

LqrFiniteTailCost make_tail_cost(const Problem& p, int M) {
  return LqrFiniteTailCost(p.system, p.cost, lqr_at_origin(p).K, M);
}

// Straightforward reference: the rollout with StageCost::value.
double reference_value(const Problem& p, const Matrix& K, const Vector& x, int M) {
  Vector xi = x;
  double v = 0.0;
  for (int k = 0; k < M; ++k) {
    const Vector u = K * xi;
    v += p.cost.value(xi, u);
    xi = p.system->f(xi, u);
  }
  return v;
}

class TailDerivatives : public ::testing::TestWithParam<std::string> {};

TEST_P(TailDerivatives, ValueMatchesPlainRollout) {
  const Problem p = make_problem(GetParam());
  const Matrix K = lqr_at_origin(p).K;
  const LqrFiniteTailCost V(p.system, p.cost, K, 14);
  Rng rng(3);
  for (int trial = 0; trial < 10; ++trial) {
    const Vector x = random_point(test_region(GetParam(), p.nx()), rng);
    const double ref = reference_value(p, K, x, 14);
    EXPECT_NEAR(V.value(x), ref, 1e-12 * (1.0 + std::abs(ref)));
  }
}

TEST_P(TailDerivatives, GradientMatchesFiniteDifferences) {
  const Problem p = make_problem(GetParam());
  const int n = p.nx();
  for (int M : {1, 2, 14}) {
    const LqrFiniteTailCost V = make_tail_cost(p, M);
    Rng rng(5 + M);
    for (int trial = 0; trial < 8; ++trial) {
      const Vector x = random_point(test_region(GetParam(), n), rng);
      Vector g(n);
      V.gradient(x, g);
      const double h = 1e-6;
      Vector fd(n);
      for (int j = 0; j < n; ++j) {
        Vector xp = x, xm = x;
        xp(j) += h;
        xm(j) -= h;
        fd(j) = (V.value(xp) - V.value(xm)) / (2 * h);
      }
      EXPECT_LE((g - fd).norm(), 1e-6 * (1.0 + g.norm()))
          << GetParam() << " M=" << M << " x=" << x.transpose();
    }
  }
}

TEST_P(TailDerivatives, HessianMatchesFiniteDifferencesOfGradient) {
  const Problem p = make_problem(GetParam());
  const int n = p.nx();
  for (int M : {1, 2, 3, 14}) {
    const LqrFiniteTailCost V = make_tail_cost(p, M);
    Rng rng(17 + M);
    for (int trial = 0; trial < 5; ++trial) {
      const Vector x = random_point(test_region(GetParam(), n), rng);
      Matrix H(n, n);
      V.hessian(x, H);
      EXPECT_EQ((H - H.transpose()).norm(), 0.0);
      const double h = 1e-5;
      Matrix fd(n, n);
      for (int j = 0; j < n; ++j) {
        Vector xp = x, xm = x, gp(n), gm(n);
        xp(j) += h;
        xm(j) -= h;
        V.gradient(xp, gp);
        V.gradient(xm, gm);
        fd.col(j) = (gp - gm) / (2 * h);
      }
      EXPECT_LE((H - fd).norm(), 1e-6 * (1.0 + H.norm()))
          << GetParam() << " M=" << M << " x=" << x.transpose();
    }
  }
}

// The second-order term T'H(z; p)T is what distinguishes the exact Hessian from Gauss-Newton; make sure
// the test points actually exercise it (otherwise the Hessian test above could not catch its absence).
TEST_P(TailDerivatives, SecondOrderAdjointTermMatters) {
  const Problem p = make_problem(GetParam());
  const int n = p.nx();
  const LqrFiniteTailCost V = make_tail_cost(p, 14);
  Rng rng(23);
  const Vector x = random_point(test_region(GetParam(), n), rng);
  Matrix H(n, n);
  V.hessian(x, H);
  // Gauss-Newton part only: sum_k S_k' 2W S_k.
  Matrix S = Matrix::Identity(n, n), gn = Matrix::Zero(n, n);
  Vector xi = x, next(n);
  Matrix A(n, n), B(n, p.nu());
  for (int k = 0; k < 14; ++k) {
    gn += S.transpose() * 2.0 * V.W() * S;
    const Vector u = V.K() * xi;
    p.system->linearize(xi, u, next, A, B);
    S = ((A + B * V.K()) * S).eval();
    xi = next;
  }
  EXPECT_GT((H - gn).norm(), 1e-4 * H.norm()) << GetParam();
}

INSTANTIATE_TEST_SUITE_P(Nonlinear, TailDerivatives,
                         ::testing::Values("orbital", "chen-allgower", "nevistic-primbs", "quadruple-tank"));

// Theory §4.1: on a linear model V_f = x'P_M x with P_M = sum_{k<M} (A_K')^k (Q + K'RK) A_K^k.
class TailLinear : public ::testing::TestWithParam<std::string> {};

TEST_P(TailLinear, EqualsQuadraticFormOfPartialLyapunovSum) {
  const Problem p = make_problem(GetParam());
  const int n = p.nx();
  const LqrSolution lqr = lqr_at_origin(p);
  auto [A, B] = linearize_at_origin(*p.system);
  const Matrix A_K = A + B * lqr.K;
  const Matrix W = p.cost.Q() + lqr.K.transpose() * p.cost.R() * lqr.K;
  Rng rng(29);
  for (int M : {1, 2, 5, 14, 40}) {
    Matrix PM = Matrix::Zero(n, n), Ak = Matrix::Identity(n, n);
    for (int k = 0; k < M; ++k) {
      PM += Ak.transpose() * W * Ak;
      Ak = (A_K * Ak).eval();
    }
    const LqrFiniteTailCost V(p.system, p.cost, lqr.K, M);
    for (int trial = 0; trial < 5; ++trial) {
      const Vector x = random_point(Vector::Constant(n, 0.4), rng);
      const double ref = x.dot(PM * x);
      EXPECT_NEAR(V.value(x), ref, 1e-12 * (1.0 + ref));
      Vector g(n);
      V.gradient(x, g);
      EXPECT_LE((g - 2.0 * PM * x).norm(), 1e-11 * (1.0 + g.norm()));
      Matrix H(n, n);
      V.hessian(x, H);
      EXPECT_LE((H - 2.0 * PM).norm(), 1e-11 * PM.norm()) << "M=" << M;
    }
  }
}

TEST_P(TailLinear, TendsToDareSolutionAsTailGrows) {
  const Problem p = make_problem(GetParam());
  const int n = p.nx();
  const LqrSolution lqr = lqr_at_origin(p);
  const Vector x0 = Vector::Zero(n);
  double previous_gap = std::numeric_limits<double>::infinity();
  for (int M : {1, 10, 100, 1000}) {
    const LqrFiniteTailCost V(p.system, p.cost, lqr.K, M);
    Matrix H(n, n);
    V.hessian(x0, H);
    const Matrix PM = 0.5 * H;
    // P_M increases monotonically to P: P - P_M = (A_K')^M P A_K^M is positive semidefinite.
    const double gap_min = Eigen::SelfAdjointEigenSolver<Matrix>(lqr.P - PM).eigenvalues().minCoeff();
    EXPECT_GE(gap_min, -1e-9 * lqr.P.norm()) << "M=" << M;
    const double gap = (lqr.P - PM).norm();
    if (previous_gap > 1e-12 * lqr.P.norm()) {
      EXPECT_LT(gap, previous_gap) << "M=" << M;
    }
    previous_gap = gap;
  }
  EXPECT_LE(previous_gap, 1e-9 * lqr.P.norm());
}

INSTANTIATE_TEST_SUITE_P(Linear, TailLinear, ::testing::Values("linear-orbital", "double-integrator"));

TEST(LqrFiniteTailCost, ConcurrentEvaluationsAgreeWithSequentialOnes) {
  const Problem orbital = make_problem("orbital");
  const Problem chen = make_problem("chen-allgower");
  const LqrFiniteTailCost Vo = make_tail_cost(orbital, 14);
  const LqrFiniteTailCost Vc = make_tail_cost(chen, 20);  // different sizes share the per-thread buffer
  constexpr int kPoints = 12;
  std::vector<Vector> xo, xc;
  Rng rng(31);
  for (int i = 0; i < kPoints; ++i) {
    xo.push_back(random_point(Vector::Constant(4, 0.3), rng));
    xc.push_back(random_point(Vector::Constant(2, 0.2), rng));
  }
  struct Result {
    std::vector<double> v;
    std::vector<Vector> g;
    std::vector<Matrix> H;
  };
  auto evaluate = [&](Result& r) {
    for (int i = 0; i < kPoints; ++i) {
      Vector go(4), gc(2);
      Matrix Ho(4, 4), Hc(2, 2);
      r.v.push_back(Vo.value(xo[i]));
      Vo.gradient(xo[i], go);
      r.v.push_back(Vc.value(xc[i]));
      Vc.hessian(xc[i], Hc);
      Vo.hessian(xo[i], Ho);
      Vc.gradient(xc[i], gc);
      r.g.push_back(go);
      r.g.push_back(gc);
      r.H.push_back(Ho);
      r.H.push_back(Hc);
    }
  };
  Result sequential;
  evaluate(sequential);
  for (double v : sequential.v) ASSERT_TRUE(std::isfinite(v));
  std::vector<Result> parallel(4);
  std::vector<std::thread> threads;
  for (auto& r : parallel) threads.emplace_back([&evaluate, &r] { evaluate(r); });
  for (auto& t : threads) t.join();
  for (const auto& r : parallel) {
    ASSERT_EQ(r.v.size(), sequential.v.size());
    for (std::size_t i = 0; i < r.v.size(); ++i) {
      EXPECT_EQ(r.v[i], sequential.v[i]);
      EXPECT_EQ(r.g[i], sequential.g[i]);
      EXPECT_EQ(r.H[i], sequential.H[i]);
    }
  }
}

#ifdef TCBENCH_COUNT_MALLOC
TEST(LqrFiniteTailCost, EvaluationsDoNotAllocateAfterTheFirst) {
  for (const char* name : {"orbital", "chen-allgower", "linear-orbital"}) {
    const Problem p = make_problem(name);
    const LqrFiniteTailCost V = make_tail_cost(p, 14);
    const int n = p.nx();
    const Vector x = Vector::Constant(n, 0.1);
    Vector g(n);
    Matrix H(n, n);
    // First use on this thread sizes the buffer.
    (void)V.value(x);
    V.gradient(x, g);
    V.hessian(x, H);
    g_allocations = 0;
    g_counting = true;
    double sink = 0.0;
    for (int i = 0; i < 5; ++i) {
      sink += V.value(x);
      V.gradient(x, g);
      V.hessian(x, H);
    }
    g_counting = false;
    EXPECT_EQ(g_allocations.load(), 0) << name;
    EXPECT_TRUE(std::isfinite(sink));
  }
}

TEST(LqrFiniteTailCost, AllocationCounterWorks) {
  g_allocations = 0;
  g_counting = true;
  Vector* v = new Vector(100);
  v->setZero();
  g_counting = false;
  delete v;
  EXPECT_GE(g_allocations.load(), 1);
}
#endif

TEST(LqrFiniteTailCost, RejectsBadArguments) {
  const Problem p = make_problem("orbital");
  const Matrix K = lqr_at_origin(p).K;
  EXPECT_THROW(LqrFiniteTailCost(p.system, p.cost, K, 0), Error);
  EXPECT_THROW(LqrFiniteTailCost(p.system, p.cost, K.transpose(), 5), Error);
  EXPECT_THROW(LqrFiniteTailCost(nullptr, p.cost, K, 5), Error);
}

// ---------------------------------------------------------------------------------------------
// lqr_local helpers

TEST(LqrLocal, ProbesLieInTheUnitEllipsoid) {
  const Problem p = make_problem("orbital");
  const LqrSolution lqr = lqr_at_origin(p);
  const Matrix& Q = p.cost.Q();
  const Matrix probes = lqr_local::unit_ellipsoid_probes(p.cost, lqr.K, 101, 9, true);
  const int fixed = 2 * (4 + 2 + 1);
  ASSERT_EQ(probes.cols(), fixed + 101);
  for (int j = 0; j < probes.cols(); ++j) {
    const double q = probes.col(j).dot(Q * probes.col(j));
    EXPECT_LE(q, 1.0 + 1e-12);
    if (j < fixed || (j - fixed) % 2 == 0) {
      EXPECT_NEAR(q, 1.0, 1e-12) << j;
    }
  }
  // The last extremal pair attains max x'Wx / x'Qx = lambda_max(Q^-1 W).
  const Matrix W = Q + lqr.K.transpose() * p.cost.R() * lqr.K;
  const double top = lqr_local::max_generalized_eigenvalue(W, Q);
  const Vector v = probes.col(fixed - 1);
  EXPECT_NEAR(v.dot(W * v), top, 1e-10 * top);
  // The K-row maximisers attain sqrt(K_r Q^-1 K_r') on the boundary.
  const Matrix Qinv = Q.inverse();
  for (int r = 0; r < 2; ++r) {
    const Vector x = probes.col(2 * 4 + 2 * r);
    EXPECT_NEAR((lqr.K.row(r) * x)(0), std::sqrt((lqr.K.row(r) * Qinv * lqr.K.row(r).transpose())(0)), 1e-12);
  }
}

TEST(LqrLocal, ClosedFormEpsilonsOfTheOrbitalProblem) {
  // Theory §4.2: one-step input admissibility of the l-ball 1.468, invariant ellipsoid 0.542.
  const Problem p = make_problem("orbital");
  const LqrSolution lqr = lqr_at_origin(p);
  const Box& X = p.system->state_box();
  const Box& U = p.system->input_box();
  EXPECT_NEAR(lqr_local::epsilon_one_step(p.cost.Q(), lqr.K, X, U), 1.468, 5e-4);
  EXPECT_NEAR(lqr_local::epsilon_invariant_ellipsoid(p.cost.Q(), lqr.P, lqr.K, X, U), 0.542, 5e-4);
  // Theory §5.3: the l-ball in Omega = [-0.12, 0.12]^4 has eps_Omega = 50 * 0.12^2 = 0.72.
  EXPECT_NEAR(lqr_local::epsilon_in_box(p.cost.Q(), Box::uniform(4, -0.12, 0.12)), 0.72, 1e-12);
  // Theory §4.4 / §9 item 1: max over X of l(x, 0) = 50.
  EXPECT_NEAR(lqr_local::max_state_cost(p.cost.Q(), X), 50.0, 1e-12);
  // gamma of the LQR cost: lambda_max(P) / 50 = 29.09 (theory §5.3).
  EXPECT_NEAR(lqr_local::max_generalized_eigenvalue(lqr.P, p.cost.Q()), 1454.52 / 50.0, 5e-3);
}

TEST(LqrLocal, OneStepEpsilonIsTightOnTheBoundary) {
  // The maximiser of |(Kx)_r| on B_eps with eps = epsilon_one_step hits the input bound exactly (or a
  // state bound binds); slightly larger eps makes some extremal point inadmissible.
  const Problem p = make_problem("orbital");
  const LqrSolution lqr = lqr_at_origin(p);
  const double eps =
      lqr_local::epsilon_one_step(p.cost.Q(), lqr.K, p.system->state_box(), p.system->input_box());
  const Matrix probes = lqr_local::unit_ellipsoid_probes(p.cost, lqr.K, 0, 1, true);
  double worst = 0.0;
  for (int j = 0; j < probes.cols(); ++j) {
    const Vector x = std::sqrt(eps) * probes.col(j);
    worst = std::max({worst, (lqr.K * x).cwiseAbs().maxCoeff() / 2.0, x.cwiseAbs().maxCoeff() / 0.5});
  }
  EXPECT_NEAR(worst, 1.0, 1e-12);
}

TEST(LqrLocal, MinTailOfTheSeedConstantsIs14) {
  // Theory §4.4: C rho^M <= 1 iff M >= 14 for C = 3.66, rho = 0.91.
  EXPECT_EQ(lqr_local::min_tail(3.66, 0.91), 14);
  EXPECT_GT(3.66 * std::pow(0.91, 13), 1.0);
  EXPECT_EQ(lqr_local::min_tail(1.0, 0.5), 0);
  EXPECT_EQ(lqr_local::min_tail(2.0, 0.5), 1);
}

TEST(LqrLocal, DecayConstantAndFit) {
  // Ratios exactly 2 * 0.8^k: C(rho) = 2 for rho >= 0.8 and grows like (0.8 / rho)^199 below, so
  // gamma = C / (1 - rho) is smallest at rho = 0.8, a point of the grid over (0.64, 1).
  std::vector<double> r;
  for (int k = 0; k < 200; ++k) r.push_back(2.0 * std::pow(0.8, k));
  EXPECT_NEAR(lqr_local::decay_constant(r, 0.9), 2.0, 1e-12);
  EXPECT_NEAR(lqr_local::decay_constant(r, 0.8), 2.0, 1e-12);
  EXPECT_NEAR(lqr_local::decay_constant(r, 0.7), 2.0 * std::pow(0.8 / 0.7, 199),
              1e-6 * std::pow(0.8 / 0.7, 199));
  const auto fit = lqr_local::fit_decay(r, 0.64, 359);  // grid step 0.001
  EXPECT_NEAR(fit.rho, 0.8, 1e-9);
  EXPECT_NEAR(fit.C, 2.0, 1e-9);
  EXPECT_NEAR(fit.gamma, 10.0, 1e-7);
}

TEST(LqrLocal, SimulationCountsViolationsAndDecay) {
  const Problem p = make_problem("orbital");
  const LqrSolution lqr = lqr_at_origin(p);
  Matrix pts(4, 3);
  pts.col(0) = Vector::Constant(4, 0.01);
  pts.col(1) = Vector::Zero(4);            // skipped (l = 0)
  pts.col(2) = Vector::Constant(4, 0.45);  // K x is far outside U = [-2, 2]^2
  lqr_local::RolloutSettings s;
  const auto sum = lqr_local::simulate_lqr(p, lqr.K, pts, s);
  EXPECT_EQ(sum.trajectories, 2);
  EXPECT_EQ(sum.inadmissible, 1);
  EXPECT_EQ(sum.nonfinite, 0);
  EXPECT_GT(sum.max_violation, 1.0);
  EXPECT_GE(sum.max_ratio.at(0), 1.0);
  s.max_steps = 5;
  EXPECT_EQ(lqr_local::simulate_lqr(p, lqr.K, pts.leftCols(1), s).undecayed, 1);
}

// ---------------------------------------------------------------------------------------------
// Strategy and certificate

LqrFiniteTailStrategy::Options fast_options() {
  LqrFiniteTailStrategy::Options o;
  o.samples = 150;
  o.check_samples = 150;
  return o;
}

TEST(LqrFiniteTailStrategy, LinearOrbitalCertificateMatchesClosedForms) {
  const Problem p = make_problem("linear-orbital");
  const LqrFiniteTailStrategy strategy(fast_options());
  const TrainedTerminal t = strategy.train(p);
  const Certificate& c = t.certificate;
  EXPECT_EQ(t.strategy, "lqr-tail");
  const double C = constant(c, "C"), rho = constant(c, "rho"), eps = constant(c, "epsilon");
  // Sampled C never exceeds the exact linear value, and reaches its k = 0 term (the extremal probe).
  EXPECT_LE(C, constant(c, "C_linear") * (1 + 1e-12));
  const LqrSolution lqr = lqr_at_origin(p);
  const Matrix W = p.cost.Q() + lqr.K.transpose() * p.cost.R() * lqr.K;
  EXPECT_GE(C, lqr_local::max_generalized_eigenvalue(W, p.cost.Q()) * (1 - 1e-12));
  EXPECT_GT(rho, constant(c, "rho_min"));
  EXPECT_LT(rho, 1.0);
  EXPECT_NEAR(constant(c, "gamma"), C / (1 - rho), 1e-12 * C / (1 - rho));
  // Trajectories from the invariant ellipsoid's ball are admissible, so the bisection ends above it; and
  // trajectory admissibility implies one-step admissibility.
  EXPECT_GE(eps, constant(c, "epsilon_invariant_ellipsoid") * (1 - 1e-3));
  EXPECT_LE(eps, constant(c, "epsilon_one_step"));
  const double vbar = constant(c, "vbar");
  EXPECT_DOUBLE_EQ(vbar, 50.0);
  ASSERT_TRUE(c.horizon.has_value());
  EXPECT_EQ(*c.horizon, horizon::ka_horizon(C, rho, eps, vbar, static_cast<int>(constant(c, "tail"))));
  EXPECT_EQ(constant(c, "n0"), horizon::n0(C / (1 - rho), eps, vbar));
  EXPECT_TRUE(c.checks_passed());
  // Its own two checks, then the three every strategy gets (the bound applies, V_f >= 0 on X, gamma
  // bounds the value functions).
  ASSERT_EQ(c.checks.size(), 4U);
  EXPECT_GE(c.checks[0].worst_margin, 0.0);
  EXPECT_EQ(c.checks[2].name, "horizon_bound_applies");
  EXPECT_EQ(c.checks[3].name, "vf_nonnegative_on_x");
  ASSERT_EQ(c.audits.size(), 1U);
  EXPECT_EQ(c.audits[0].name, "gamma_bounds_value_functions");
  // Linear model: V_f = x'P_14 x.
  const Vector x = Vector::Constant(4, 0.1);
  EXPECT_GT(t.cost->value(x), 0.0);
}

TEST(LqrFiniteTailStrategy, OrbitalConstantsAgreeWithTheoryNote) {
  const Problem p = make_problem("orbital");
  const TrainedTerminal t = LqrFiniteTailStrategy(fast_options()).train(p);
  const Certificate& c = t.certificate;
  // Theory §1 / §4.2: rho(A_K)^2 = 0.9061, C about 3.67-3.74 for rho in [0.907, 0.95], the exact
  // linear C = 3.738 (k = 0 term), eps 1.468 (one step) and 0.542 (invariant ellipsoid).
  EXPECT_NEAR(constant(c, "rho_min"), 0.9061, 1e-4);
  EXPECT_GT(constant(c, "rho"), 0.9061);
  EXPECT_LT(constant(c, "rho"), 0.95);
  EXPECT_GT(constant(c, "C"), 3.6);
  EXPECT_LT(constant(c, "C"), 3.8);
  EXPECT_NEAR(constant(c, "C_linear"), 3.738, 1e-3);
  EXPECT_NEAR(constant(c, "epsilon_one_step"), 1.468, 5e-4);
  EXPECT_NEAR(constant(c, "epsilon_invariant_ellipsoid"), 0.542, 5e-4);
  EXPECT_LE(constant(c, "epsilon"), constant(c, "epsilon_one_step"));
  EXPECT_GT(constant(c, "epsilon"), 0.0);
  EXPECT_NEAR(constant(c, "gamma"), 40.2, 0.8);
  EXPECT_TRUE(c.horizon.has_value());
  EXPECT_TRUE(c.checks_passed()) << c.checks[0].detail << " / " << c.checks[1].detail;
}

TEST(LqrFiniteTailStrategy, SameSeedGivesIdenticalCertificates) {
  const Problem p = make_problem("orbital");
  auto o = fast_options();
  o.samples = 40;
  o.check_samples = 40;
  o.epsilon_tol = 1e-2;
  const Certificate a = LqrFiniteTailStrategy(o).train(p).certificate;
  const Certificate b = LqrFiniteTailStrategy(o).train(p).certificate;
  ASSERT_EQ(a.constants.size(), b.constants.size());
  for (std::size_t i = 0; i < a.constants.size(); ++i) {
    EXPECT_EQ(a.constants[i].name, b.constants[i].name);
    EXPECT_EQ(a.constants[i].value, b.constants[i].value) << a.constants[i].name;
  }
  EXPECT_EQ(a.horizon, b.horizon);
}

TEST(LqrFiniteTailStrategy, InvariantEllipsoidSourceUsesThatEpsilon) {
  const Problem p = make_problem("orbital");
  auto o = fast_options();
  o.epsilon_source = "invariant-ellipsoid";
  const Certificate c = LqrFiniteTailStrategy(o).train(p).certificate;
  EXPECT_EQ(constant(c, "epsilon"), constant(c, "epsilon_invariant_ellipsoid"));
  ASSERT_TRUE(c.horizon.has_value());
  EXPECT_EQ(*c.horizon, horizon::ka_horizon(constant(c, "C"), constant(c, "rho"), constant(c, "epsilon"),
                                            constant(c, "vbar"), static_cast<int>(constant(c, "tail"))));
}

TEST(LqrFiniteTailStrategy, OptionsAreReadAndValidated) {
  const auto& infos = LqrFiniteTailStrategy::option_infos();
  const auto defaults = LqrFiniteTailStrategy::from(OptionReader("lqr-tail", {}, infos));
  EXPECT_FALSE(defaults.tail.has_value());  // auto (docs/theory.md §8.2)
  EXPECT_FALSE(defaults.vbar.has_value());
  EXPECT_EQ(defaults.samples, LqrFiniteTailStrategy::Options{}.samples);
  EXPECT_EQ(defaults.epsilon_source, "sampled");
  const auto custom = LqrFiniteTailStrategy::from(
      OptionReader("lqr-tail", {{"tail", "20"}, {"vbar", "50.5"}, {"seed", "7"}}, infos));
  EXPECT_EQ(custom.tail, 20);
  EXPECT_EQ(custom.vbar, 50.5);
  EXPECT_EQ(custom.seed, 7U);
  test::expect_rejected_naming_the_key<LqrFiniteTailStrategy>(
      "tail=0 vbar=-1 vbar=lots decay=2 seed=-3 epsilon_source=guess no_such_option=1");
  test::expect_construction_rejects<LqrFiniteTailStrategy>([](auto& bad) { bad.rho_grid = 0; });
}

}  // namespace
}  // namespace tcbench
