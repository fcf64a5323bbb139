// The costs' hot paths do not allocate: the stage cost and the quadratic terminal cost (evaluated in every
// OCP iteration), BasisTerminalCost value/gradient/Hessian (inside the OCP solver callbacks,
// tcbench/terminal/terminal_cost.hpp) and the greedy Newton solve with a prepared workspace. Heap
// allocations are counted by interposing malloc (malloc_counter.hpp).
#include <gtest/gtest.h>

#include <memory>

#include "malloc_counter.hpp"
#include "tcbench/basis.hpp"
#include "tcbench/lqr.hpp"
#include "tcbench/quadratic_form.hpp"
#include "tcbench/systems/catalog.hpp"
#include "tcbench/terminal/basis_terminal_cost.hpp"
#include "tcbench/terminal/greedy_policy.hpp"
#include "tcbench/terminal/terminal_cost.hpp"

namespace tcbench {
namespace {

#ifdef TCBENCH_COUNT_MALLOC
using test::allocations_in;

TEST(NoAllocation, CounterSeesEigenAllocations) { test::expect_counter_sees_eigen_allocations(); }

TEST(NoAllocation, StageAndQuadraticTerminalCostEvaluation) {
  const Problem p = make_problem("orbital");
  const QuadraticTerminalCost V(lqr_at_origin(p).P);
  Vector x(4), u(2), g(4);
  x << 0.1, -0.05, 0.02, 0.03;
  u << 0.2, -0.1;
  Matrix H(4, 4);
  double l = 0.0, l0 = 0.0, v = 0.0;
  EXPECT_EQ(allocations_in([&] {
              l = p.cost.value(x, u);
              l0 = p.cost.state_part(x);
              v = V.value(x);
              V.gradient(x, g);
              V.hessian(x, H);
            }),
            0);
  // The same numbers, to the last bit, as the expressions with a heap temporary.
  EXPECT_EQ(l, x.dot(p.cost.Q() * x) + u.dot(p.cost.R() * u));
  EXPECT_EQ(l0, x.dot(p.cost.Q() * x));
  EXPECT_EQ(v, x.dot(V.P() * x));
  const Vector big = Vector::LinSpaced(kQuadraticFormStackSize + 1, -1.0, 1.0);
  const Matrix P = Matrix::Identity(big.size(), big.size());
  EXPECT_DOUBLE_EQ(quadratic_form(P, big), big.squaredNorm());  // beyond the stack size: the heap fallback
}

TEST(NoAllocation, BasisTerminalCostEvaluation) {
  auto basis = std::make_shared<MonomialBasis>(4, std::vector<int>{2, 3}, 0.12);
  Vector w(basis->size());
  for (int k = 0; k < basis->size(); ++k) w(k) = 1.0 + 0.1 * k;
  const BasisTerminalCost V(basis, w);
  Vector x(4), g(4);
  x << 0.1, -0.05, 0.02, 0.03;
  Matrix H(4, 4);
  double v = 0.0;
  EXPECT_EQ(allocations_in([&] {
              v = V.value(x);
              V.gradient(x, g);
              V.hessian(x, H);
            }),
            0);
  EXPECT_GT(v, 0.0);
}

TEST(NoAllocation, GreedySolveWithWorkspace) {
  for (const std::string name : {"linear-orbital", "orbital"}) {
    const Problem p = make_problem(name);
    const Matrix P = lqr_at_origin(p).P;
    auto basis = std::make_shared<MonomialBasis>(4, std::vector<int>{2, 3}, 0.12);
    // V = x'Px plus a small cubic part, in the scaled features (omega^-2 resp. omega^-3).
    Vector w = Vector::Zero(basis->size());
    for (int k = 0; k < basis->size(); ++k) {
      int a = -1, b = -1;
      for (int j = 0; j < 4; ++j) {
        for (int e = 0; e < basis->exponents()(k, j); ++e) (a < 0 ? a : b) = j;
      }
      w(k) = basis->degree(k) == 2 ? (a == b ? 1.0 : 2.0) * P(a, b) * 0.12 * 0.12 : 0.5;
    }
    const BasisTerminalCost V(basis, w);
    const GreedySolver solver(p, V);
    GreedyWorkspace ws(4, 2);
    Vector x(4), u = Vector::Zero(2);
    x << 0.1, -0.05, 0.02, 0.03;
    GreedyResult r;
    EXPECT_EQ(allocations_in([&] { r = solver.solve(x, u, ws); }), 0) << name;
    EXPECT_TRUE(r.converged()) << name;
    EXPECT_GE(r.iterations, 2) << name;
  }
}
#else
TEST(NoAllocation, SkippedWithoutGlibcOrUnderSanitizers) {
  GTEST_SKIP() << "malloc interposition needs glibc and no sanitizer allocator";
}
#endif

}  // namespace
}  // namespace tcbench
