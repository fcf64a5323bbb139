// The malloc settings (tcbench/allocation_settings.hpp): TCBENCH_MALLOC chooses them, what was applied
// is recorded for environment.json, and a value that is neither "tuned" nor "default" is refused.
#include "tcbench/allocation_settings.hpp"

#include <gtest/gtest.h>

#include <cstdlib>

#include "tcbench/error.hpp"
#include "tcbench/report/environment.hpp"

namespace tcbench {
namespace {

constexpr const char* kTuned = "tuned: M_TRIM_THRESHOLD=512 MiB, M_TOP_PAD=64 MiB, M_MMAP_THRESHOLD=512 MiB";

TEST(AllocationSettings, NotAppliedUntilAsked) {
  EXPECT_EQ(allocation_settings(), "glibc defaults (not set by this program)");
}

TEST(AllocationSettings, TunedUnlessTcbenchMallocIsDefault) {
  ::setenv("TCBENCH_MALLOC", "default", 1);
  EXPECT_EQ(apply_allocation_settings(), "glibc defaults (TCBENCH_MALLOC=default)");
  EXPECT_EQ(allocation_settings(), "glibc defaults (TCBENCH_MALLOC=default)");
  EXPECT_EQ(collect_environment(1, "t").allocation, "glibc defaults (TCBENCH_MALLOC=default)");

  ::setenv("TCBENCH_MALLOC", "tuned", 1);
  EXPECT_EQ(apply_allocation_settings(), kTuned);
  ::unsetenv("TCBENCH_MALLOC");
  EXPECT_EQ(apply_allocation_settings(), kTuned);
  EXPECT_EQ(collect_environment(1, "t").allocation, kTuned);
}

TEST(AllocationSettings, AnotherValueIsRefusedAndChangesNothing) {
  ::unsetenv("TCBENCH_MALLOC");
  (void)apply_allocation_settings();
  ::setenv("TCBENCH_MALLOC", "fast\n", 1);
  try {
    (void)apply_allocation_settings();
    FAIL() << "accepted TCBENCH_MALLOC=fast";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()),
              "TCBENCH_MALLOC='fast\\n': expected 'tuned' (the same as unset) or 'default'");
  }
  EXPECT_EQ(allocation_settings(), kTuned);
  ::unsetenv("TCBENCH_MALLOC");
}

}  // namespace
}  // namespace tcbench
