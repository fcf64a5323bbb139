#include "tcbench/terminal/sampling.hpp"

#include <fmt/format.h>

#include <cmath>

#include "tcbench/error.hpp"

namespace tcbench {

Matrix sphere_points(SeededGenerator& generator, int nx, double radius, int count) {
  if (nx < 1 || count < 0 || !(radius > 0.0)) {
    throw Error(fmt::format("sphere_points: invalid nx={} radius={} count={}", nx, radius, count));
  }
  Matrix out(nx, count);
  Vector d(nx);
  for (int j = 0; j < count; ++j) {
    if (j < 2 * nx) {
      d.setZero();
      d(j / 2) = (j % 2 == 0) ? 1.0 : -1.0;
    } else {
      double n2 = 0.0;
      do {
        for (int i = 0; i < nx; ++i) d(i) = generator.uniform(-1.0, 1.0);
        n2 = d.squaredNorm();
      } while (n2 > 1.0 || n2 < 1e-6);
      d /= std::sqrt(n2);
    }
    out.col(j) = radius * d;
  }
  return out;
}

Matrix box_vertices(const Box& box) {
  if (!box.lower.allFinite() || !box.upper.allFinite() || box.upper.size() != box.lower.size()) {
    throw Error("box_vertices: the box must be bounded");
  }
  const int n = box.dim();
  for (int i = 0; i < n; ++i) {
    if (box.lower(i) > box.upper(i))
      throw Error(fmt::format("box_vertices: empty box in coordinate {} (of 1..{})", i + 1, n));
  }
  if (n > 20) throw Error(fmt::format("box_vertices: 2^{} vertices are too many", n));
  const long count = 1L << n;
  Matrix out(n, count);
  for (long j = 0; j < count; ++j) {
    for (int i = 0; i < n; ++i) out(i, j) = ((j >> i) & 1L) != 0 ? box.upper(i) : box.lower(i);
  }
  return out;
}

}  // namespace tcbench
