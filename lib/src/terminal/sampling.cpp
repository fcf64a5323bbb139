#include "tcbench/terminal/sampling.hpp"

#include <fmt/format.h>

#include <cmath>

#include "tcbench/error.hpp"

namespace tcbench {
namespace {

void require_bounded(const Box& box, const char* who) {
  if (!box.lower.allFinite() || !box.upper.allFinite() || box.upper.size() != box.lower.size()) {
    throw Error(fmt::format("{}: the box must be bounded", who));
  }
  for (int i = 0; i < box.dim(); ++i) {
    if (box.lower(i) > box.upper(i)) throw Error(fmt::format("{}: empty box in coordinate {}", who, i));
  }
}

}  // namespace

Matrix UniformSampler::box(const Box& b, int count) {
  require_bounded(b, "UniformSampler::box");
  if (count < 0) throw Error(fmt::format("UniformSampler::box: negative count {}", count));
  Matrix out(b.dim(), count);
  for (int j = 0; j < count; ++j) {
    for (int i = 0; i < b.dim(); ++i) out(i, j) = uniform(b.lower(i), b.upper(i));
  }
  return out;
}

Matrix UniformSampler::sphere(int nx, double radius, int count) {
  if (nx < 1 || count < 0 || !(radius > 0.0)) {
    throw Error(fmt::format("UniformSampler::sphere: invalid nx={} radius={} count={}", nx, radius, count));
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
        for (int i = 0; i < nx; ++i) d(i) = uniform(-1.0, 1.0);
        n2 = d.squaredNorm();
      } while (n2 > 1.0 || n2 < 1e-6);
      d /= std::sqrt(n2);
    }
    out.col(j) = radius * d;
  }
  return out;
}

Matrix box_vertices(const Box& box) {
  require_bounded(box, "box_vertices");
  const int n = box.dim();
  if (n > 20) throw Error(fmt::format("box_vertices: 2^{} vertices are too many", n));
  const long count = 1L << n;
  Matrix out(n, count);
  for (long j = 0; j < count; ++j) {
    for (int i = 0; i < n; ++i) out(i, j) = ((j >> i) & 1L) != 0 ? box.upper(i) : box.lower(i);
  }
  return out;
}

}  // namespace tcbench
