#pragma once
/// \file allocation_settings.hpp
/// The glibc malloc settings of a tcbench process. An MPC step allocates and frees the same few
/// megabytes (Ipopt's and MUMPS's work arrays) again and again; with glibc's defaults the heap top is
/// trimmed back to the kernel and large blocks are mmap'ed and unmapped every time, so a step pays
/// for brk/mmap calls and page faults. Keeping the memory (a high trim and mmap threshold, a top pad)
/// cut the per-step solve time at N = 40 by about a quarter with identical numbers
/// (docs/allocation.md, tools/allocation-benchmark.sh).
///
/// The environment variable TCBENCH_MALLOC chooses: unset or "tuned" applies the settings,
/// "default" leaves glibc's defaults; anything else is an error.

#include <string>

namespace tcbench {

/// Applies the settings TCBENCH_MALLOC asks for (see the file comment) and returns what was
/// applied, as allocation_settings() will say it. Throws tcbench::Error for another value of
/// TCBENCH_MALLOC. Call it first thing in main, before the allocations it is meant for (tcbench::main
/// does).
std::string apply_allocation_settings();

/// What the process runs with, for environment.json: "tuned: M_TRIM_THRESHOLD=512 MiB,
/// M_TOP_PAD=64 MiB, M_MMAP_THRESHOLD=512 MiB", "glibc defaults (TCBENCH_MALLOC=default)", or, when
/// apply_allocation_settings() was never called, "glibc defaults (not set by this program)".
std::string allocation_settings();

}  // namespace tcbench
