#pragma once
/// \file terminal/sampling.hpp
/// Reproducible sample sets for the learning-based strategies (theory §1: i.i.d. uniform training and
/// evaluation samples on Omega with a fixed seed; theory §2.1 step 4 and §5.3: points on small spheres
/// and the box vertices as extra probes).
///
/// Portability: the generator is std::mt19937_64, whose output sequence the C++ standard fixes, and
/// the mapping to [0, 1) is done here ((bits >> 11) * 2^-53) instead of by
/// std::uniform_real_distribution, whose algorithm differs between standard libraries. The same seed
/// therefore gives bit-identical samples on every platform.

#include <cstdint>
#include <random>

#include "tcbench/box.hpp"
#include "tcbench/linalg.hpp"

namespace tcbench {

class UniformSampler {
 public:
  explicit UniformSampler(std::uint64_t seed) : rng_(seed) {}
  /// Uniform on [0, 1) with 53 random bits.
  double unit() { return static_cast<double>(rng_() >> 11) * 0x1.0p-53; }
  /// Uniform on [lo, hi).
  double uniform(double lo, double hi) { return lo + (hi - lo) * unit(); }
  /// `count` i.i.d. uniform points of a bounded box, one per column (nx x count), drawn column by
  /// column, coordinate by coordinate. Throws tcbench::Error on an unbounded box or count < 0.
  Matrix box(const Box& box, int count);
  /// `count` points on the sphere ||x||_2 = radius: the 2 nx points +-radius e_i first, then directions
  /// drawn uniformly (rejection from the cube, then normalised). count >= 2 nx is not required; the
  /// first `count` of that sequence are returned.
  Matrix sphere(int nx, double radius, int count);

 private:
  std::mt19937_64 rng_;
};

/// The 2^nx vertices of a bounded box, one per column; vertex j takes the upper bound in coordinate i
/// iff bit i of j is set. Throws tcbench::Error for nx > 20 or an unbounded box.
Matrix box_vertices(const Box& box);

}  // namespace tcbench
