// Serialises MUMPS for Ipopt 3.11 (see tcbench/ocp/mumps_lock.hpp for the why).
#include "tcbench/ocp/mumps_lock.hpp"

#include <dlfcn.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <mutex>

namespace tcbench {
namespace {

using DmumpsFn = void (*)(void*);
using Clock = std::chrono::steady_clock;

std::mutex& mumps_mutex() {
  static std::mutex m;
  return m;
}

DmumpsFn real_dmumps() {
  static const DmumpsFn fn = [] {
    auto* sym = reinterpret_cast<DmumpsFn>(dlsym(RTLD_NEXT, "dmumps_c"));
    if (sym == nullptr) {
      // Without the real MUMPS no solve can proceed; this is a broken installation, not a user error.
      std::fputs("tcbench: cannot find the real dmumps_c (is libdmumps_seq installed?)\n", stderr);
      std::abort();
    }
    return sym;
  }();
  return fn;
}

std::atomic<std::uint64_t> g_calls{0};
std::atomic<std::int64_t> g_wait_ns{0};
std::atomic<std::int64_t> g_held_ns{0};
thread_local MumpsLockStats t_stats;

}  // namespace

MumpsLockStats mumps_lock_stats_process() {
  return {g_calls.load(), static_cast<double>(g_wait_ns.load()) * 1e-9,
          static_cast<double>(g_held_ns.load()) * 1e-9};
}

MumpsLockStats mumps_lock_stats_thread() { return t_stats; }

}  // namespace tcbench

// The interposer. The parameter is DMUMPS_STRUC_C*; we only forward it, so its layout does not matter here.
extern "C" __attribute__((visibility("default"))) void dmumps_c(void* mumps_struct) {
  using namespace tcbench;
  const DmumpsFn real = real_dmumps();
  const auto t0 = Clock::now();
  std::lock_guard<std::mutex> lock(mumps_mutex());
  const auto t1 = Clock::now();
  real(mumps_struct);
  const auto t2 = Clock::now();
  const auto wait = std::chrono::duration_cast<std::chrono::nanoseconds>(t1 - t0).count();
  const auto held = std::chrono::duration_cast<std::chrono::nanoseconds>(t2 - t1).count();
  g_calls.fetch_add(1, std::memory_order_relaxed);
  g_wait_ns.fetch_add(wait, std::memory_order_relaxed);
  g_held_ns.fetch_add(held, std::memory_order_relaxed);
  t_stats.calls += 1;
  t_stats.wait_s += static_cast<double>(wait) * 1e-9;
  t_stats.held_s += static_cast<double>(held) * 1e-9;
}
