// The hot paths of the learned terminal costs do not allocate: BasisTerminalCost value/gradient/Hessian
// (evaluated inside the OCP solver callbacks, tcbench/terminal/terminal_cost.hpp) and the greedy Newton
// solve with a prepared workspace. Heap allocations are counted by interposing malloc (glibc only:
// Eigen allocates through malloc directly, so counting operator new would miss it). Not under the
// sanitizers (TCBENCH_SANITIZED, set by CMake), whose allocators replace malloc themselves.
#include <gtest/gtest.h>

#include <cstddef>
#include <memory>

#include "tcbench/basis.hpp"
#include "tcbench/lqr.hpp"
#include "tcbench/systems/catalog.hpp"
#include "tcbench/terminal/basis_terminal_cost.hpp"
#include "tcbench/terminal/greedy_policy.hpp"

#if defined(__GLIBC__) && !defined(TCBENCH_SANITIZED)
#define TCBENCH_COUNT_MALLOC 1
extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t n, std::size_t size);
void* __libc_realloc(void* p, std::size_t size);
void __libc_free(void* p);
}

namespace {
// Plain globals (not thread_local: TLS initialisation could itself allocate); the counted regions
// run on the test's thread only.
bool g_counting = false;
long g_allocations = 0;
}  // namespace

extern "C" {
void* malloc(std::size_t size) noexcept {
  if (g_counting) ++g_allocations;
  return __libc_malloc(size);
}
void* calloc(std::size_t n, std::size_t size) noexcept {
  if (g_counting) ++g_allocations;
  return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t size) noexcept {
  if (g_counting) ++g_allocations;
  return __libc_realloc(p, size);
}
void free(void* p) noexcept { __libc_free(p); }
}
#endif

namespace tcbench {
namespace {

#ifdef TCBENCH_COUNT_MALLOC
template <class F>
long allocations_in(F&& f) {
  g_allocations = 0;
  g_counting = true;
  f();
  g_counting = false;
  return g_allocations;
}

TEST(NoAllocation, CounterSeesEigenAllocations) {
  // The counter itself works: a dynamic Eigen vector allocates.
  long n = allocations_in([] {
    Vector v(100);
    v.setZero();
    EXPECT_EQ(v.sum(), 0.0);
  });
  EXPECT_GE(n, 1);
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
  // Only BasisTerminalCost here: QuadraticTerminalCost::value (x.dot(P * x)) creates an Eigen temporary.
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
