#pragma once
/// \file ocp/mumps_lock.hpp
/// Statistics of the process-wide lock that serialises MUMPS.
///
/// tcbench defines dmumps_c itself: the dynamic linker binds Ipopt's import of dmumps_c to it, and it
/// forwards each call, under one mutex, to the real MUMPS found with dlsym(RTLD_NEXT). MUMPS 5.5.1
/// (sequential) keeps Fortran module state that two concurrent calls corrupt; Ipopt 3.14 takes the
/// same lock internally, 3.11 does not.

#include <cstdint>

namespace tcbench {

struct MumpsLockStats {
  std::uint64_t calls = 0;
  double wait_s = 0.0;  ///< total wall time spent waiting to acquire the lock
  double held_s = 0.0;  ///< total wall time inside MUMPS while holding it
};

/// Totals over the whole process.
MumpsLockStats mumps_lock_stats_process();
/// Totals for the calling thread (what a solve subtracts to get its own waiting time).
MumpsLockStats mumps_lock_stats_thread();

}  // namespace tcbench
