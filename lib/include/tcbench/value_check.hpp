#pragma once
/// \file value_check.hpp
/// Checks of one stored value that say what is wrong with it ("must be >= 2, got 1"), shared by the
/// tables that declare their fields once: the strategies' options (terminal/option_table.hpp) and
/// the solver settings (ocp/solver_setting_fields.hpp), so that both word a complaint alike.

#include <fmt/format.h>

#include <cmath>
#include <functional>
#include <optional>
#include <string>

namespace tcbench {

/// What is wrong with a value ("must be >= 2, got 1"), nullopt when nothing is.
using Complaint = std::optional<std::string>;

/// A check of one stored value.
template <class T>
using ValueCheck = std::function<Complaint(const T& value)>;

inline ValueCheck<int> at_least(int min) {
  return [min](const int& v) -> Complaint {
    if (v >= min) return std::nullopt;
    return fmt::format("must be >= {}, got {}", min, v);
  };
}

inline ValueCheck<int> in_range(int min, int max) {
  return [min, max](const int& v) -> Complaint {
    if (v >= min && v <= max) return std::nullopt;
    return fmt::format("must be in {}..{}, got {}", min, max, v);
  };
}

/// Finite and > 0.
inline ValueCheck<double> positive() {
  return [](const double& v) -> Complaint {
    if (v > 0.0 && std::isfinite(v)) return std::nullopt;
    return fmt::format("must be positive, got {}", v);
  };
}

/// > 0, infinity included (a limit that is no limit).
inline ValueCheck<double> positive_or_infinite() {
  return [](const double& v) -> Complaint {
    if (v > 0.0) return std::nullopt;
    return fmt::format("must be positive, got {}", v);
  };
}

inline ValueCheck<double> inside_unit_interval() {
  return [](const double& v) -> Complaint {
    if (v > 0.0 && v < 1.0) return std::nullopt;
    return fmt::format("must lie in (0, 1), got {}", v);
  };
}

}  // namespace tcbench
