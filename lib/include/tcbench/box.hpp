#pragma once
/// \file box.hpp
/// Axis-aligned box {z : lower <= z <= upper}, used for the state set X and the input set U.

#include <string>

#include "tcbench/linalg.hpp"

namespace tcbench {

struct Box {
  Vector lower;
  Vector upper;

  [[nodiscard]] int dim() const { return static_cast<int>(lower.size()); }
  /// Largest amount by which z leaves the box (0 when inside). NaN components count as infinite.
  [[nodiscard]] double violation(const VectorView& z) const;
  [[nodiscard]] bool contains(const VectorView& z, double tol = 0.0) const { return violation(z) <= tol; }
  /// Box with the same bounds in every coordinate.
  static Box uniform(int dim, double lo, double hi);
};

}  // namespace tcbench
