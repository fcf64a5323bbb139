#pragma once
// Which executable is running, for the environment manifest (tcbench/report/environment.hpp): a
// user's program is code tcbench cannot name by its own commit, so the manifest records the file
// itself. Private.

#include <cstdint>
#include <string>

namespace tcbench::detail {

struct ExecutableIdentity {
  /// /proc/self/exe resolved, relative to the working directory when it lies under it (a report
  /// committed with the repository names `build/release/tools/tcbench`, not one machine's checkout);
  /// empty when it cannot be read.
  std::string path;
  std::uint64_t size = 0;  ///< bytes
  /// The linker's NT_GNU_BUILD_ID note of the running program (GCC and Clang on Linux write one, a
  /// hash of the linked output), in hex as `readelf -n` and `file` print it; empty without one.
  std::string build_id;
  /// 16 hex digits of FNV-1a 64 over the file's bytes (what any toolchain's output has; 60 ms for the
  /// 5.6 MB stock binary on a loaded machine, once per run); empty when the file cannot be read.
  std::string fnv1a64;
};

/// Never throws: what cannot be found out stays empty.
ExecutableIdentity this_executable();

}  // namespace tcbench::detail
