#include "tcbench/random.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "tcbench/error.hpp"

namespace tcbench {
namespace {

void require_bounded(const Box& box, const char* who) {
  if (!box.lower.allFinite() || !box.upper.allFinite() || box.upper.size() != box.lower.size()) {
    throw Error(fmt::format("{}: the box must be bounded", who));
  }
  for (int i = 0; i < box.dim(); ++i) {
    if (box.lower(i) > box.upper(i))
      throw Error(fmt::format("{}: empty box in coordinate {} (of 1..{})", who, i + 1, box.dim()));
  }
}

// The point's coordinates, drawn in turn; the box is already checked.
void draw_point(SeededGenerator& generator, const Box& box, VectorOut out) {
  for (int i = 0; i < box.dim(); ++i) out(i) = generator.uniform(box.lower(i), box.upper(i));
}

}  // namespace

double SeededGenerator::uniform(double lo, double hi) { return std::clamp(lo + (hi - lo) * unit(), lo, hi); }

double SeededGenerator::normal() {
  if (has_spare_) {
    has_spare_ = false;
    return spare_;
  }
  double u1 = 0.0;
  do {
    u1 = unit();
  } while (u1 <= 0.0);
  const double u2 = unit();
  const double r = std::sqrt(-2.0 * std::log(u1));
  const double t = 2.0 * std::numbers::pi * u2;
  spare_ = r * std::sin(t);
  has_spare_ = true;
  return r * std::cos(t);
}

Vector uniform_point(SeededGenerator& generator, const Box& box) {
  require_bounded(box, "uniform_point");
  Vector x(box.dim());
  draw_point(generator, box, x);
  return x;
}

Matrix uniform_points(SeededGenerator& generator, const Box& box, int count) {
  require_bounded(box, "uniform_points");
  if (count < 0) throw Error(fmt::format("uniform_points: negative count {}", count));
  Matrix out(box.dim(), count);
  for (int j = 0; j < count; ++j) draw_point(generator, box, out.col(j));
  return out;
}

Matrix uniform_cube_points(SeededGenerator& generator, int dim, double half_width, int count) {
  if (dim < 0 || count < 0 || !(std::isfinite(half_width) && half_width >= 0.0)) {
    throw Error(
        fmt::format("uniform_cube_points: invalid dim={} half_width={} count={}", dim, half_width, count));
  }
  Matrix out(dim, count);
  for (int j = 0; j < count; ++j) {
    for (int i = 0; i < dim; ++i) out(i, j) = generator.symmetric(half_width);
  }
  return out;
}

}  // namespace tcbench
