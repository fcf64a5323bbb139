#pragma once
/// \file plural.hpp
/// Counts in messages: "1 entry", "3 entries". Private to the library and the command line.

#include <fmt/format.h>

#include <string>
#include <string_view>

namespace tcbench {

/// "N ONE" for n == 1, else "N MANY" (any integer type: sizes, Eigen indices, counts).
template <class Int>
std::string counted(Int n, std::string_view one, std::string_view many) {
  return fmt::format("{} {}", n, n == 1 ? one : many);
}

}  // namespace tcbench
