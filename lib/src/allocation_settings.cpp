#include "tcbench/allocation_settings.hpp"

#include <fmt/format.h>

#include <cstdlib>
#include <mutex>
#include <string_view>

#include "one_line.hpp"
#include "tcbench/error.hpp"

#ifdef __GLIBC__
#include <malloc.h>
#endif

namespace tcbench {
namespace {

constexpr int kMiB = 1024 * 1024;

std::mutex g_mutex;
std::string g_applied = "glibc defaults (not set by this program)";

#ifdef __GLIBC__
struct Setting {
  int param;
  const char* name;
  int mib;
};
constexpr Setting kTuned[] = {
    {M_TRIM_THRESHOLD, "M_TRIM_THRESHOLD", 512},
    {M_TOP_PAD, "M_TOP_PAD", 64},
    {M_MMAP_THRESHOLD, "M_MMAP_THRESHOLD", 512},
};

std::string apply_tuned() {
  std::string applied;
  for (const Setting& s : kTuned) {
    // mallopt says 0 for a value this glibc does not accept: record only what took effect.
    if (mallopt(s.param, s.mib * kMiB) == 0) {
      applied += fmt::format("{}{} refused", applied.empty() ? "" : ", ", s.name);
    } else {
      applied += fmt::format("{}{}={} MiB", applied.empty() ? "" : ", ", s.name, s.mib);
    }
  }
  return "tuned: " + applied;
}
#else
std::string apply_tuned() { return "system allocator defaults (not glibc: nothing to tune)"; }
#endif

}  // namespace

std::string apply_allocation_settings() {
  const char* value = std::getenv("TCBENCH_MALLOC");
  const std::string_view choice = value == nullptr ? "tuned" : value;
  std::string applied;
  if (choice == "tuned") {
    applied = apply_tuned();
  } else if (choice == "default") {
    applied = "glibc defaults (TCBENCH_MALLOC=default)";
  } else {
    throw Error(fmt::format("TCBENCH_MALLOC='{}': expected 'tuned' (the same as unset) or 'default'",
                            one_line(choice)));
  }
  const std::lock_guard lock(g_mutex);
  g_applied = applied;
  return applied;
}

std::string allocation_settings() {
  const std::lock_guard lock(g_mutex);
  return g_applied;
}

}  // namespace tcbench
