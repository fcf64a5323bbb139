#pragma once
// Counts heap allocations by interposing malloc, calloc and realloc (glibc only: Eigen allocates through
// malloc directly, so counting operator new would miss it). Not under the sanitizers (TCBENCH_SANITIZED,
// set by CMake), whose allocators replace malloc themselves; TCBENCH_COUNT_MALLOC says whether counting
// is available. The replacements are definitions: include this header in exactly one file of a test
// executable (every tests/*_test.cpp is its own executable).

#include <gtest/gtest.h>

#include <cstddef>

#include "tcbench/linalg.hpp"

#if defined(__GLIBC__) && !defined(TCBENCH_SANITIZED)
#define TCBENCH_COUNT_MALLOC 1
extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t n, std::size_t size);
void* __libc_realloc(void* p, std::size_t size);
void __libc_free(void* p);
}

namespace tcbench::test {
// Plain globals (not thread_local: TLS initialisation could itself allocate); the counted regions run on
// the test's thread only.
inline bool g_counting = false;
inline long g_allocations = 0;

/// Heap allocations made while f() runs.
template <class F>
long allocations_in(F&& f) {
  g_allocations = 0;
  g_counting = true;
  f();
  g_counting = false;
  return g_allocations;
}

/// The counter itself works: a dynamic Eigen vector allocates.
inline void expect_counter_sees_eigen_allocations() {
  const long n = allocations_in([] {
    Vector v(100);
    v.setZero();
    EXPECT_EQ(v.sum(), 0.0);
  });
  EXPECT_GE(n, 1);
}
}  // namespace tcbench::test

extern "C" {
void* malloc(std::size_t size) noexcept {
  if (tcbench::test::g_counting) ++tcbench::test::g_allocations;
  return __libc_malloc(size);
}
void* calloc(std::size_t n, std::size_t size) noexcept {
  if (tcbench::test::g_counting) ++tcbench::test::g_allocations;
  return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t size) noexcept {
  if (tcbench::test::g_counting) ++tcbench::test::g_allocations;
  return __libc_realloc(p, size);
}
void free(void* p) noexcept { __libc_free(p); }
}
#endif
