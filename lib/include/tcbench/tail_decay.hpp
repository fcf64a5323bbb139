#pragma once
/// \file tail_decay.hpp
/// How ||x(k)|| falls at the end of a closed loop that ran all its steps without reaching the
/// convergence tolerance: what tells a slow loop (still falling geometrically, it would reach the
/// tolerance with more steps) from one that does not converge (it stalls away from 0, or grows).
///
/// The last quarter of the loop is cut into three segments of L = floor(K / 12) steps, and each
/// segment's largest ||x(k)|| is its peak p1, p2, p3. Peaks rather than single states, so that a loop
/// spiralling in (||x|| not monotone, its envelope geometric) is judged by its envelope. The loop
/// decreases geometrically when p1 > p2 > p3 and the last segment's decrease is at least half the one
/// before (log(p3 / p2) <= log(p2 / p1) / 2): a loop settling on a state away from 0 decreases ever
/// more slowly and fails that test. Its rate is (p3 / p2)^(1 / L) per step, and at that rate
/// ||x(K)|| reaches the tolerance after log(tol / ||x(K)||) / log(rate) more steps.

#include <optional>

#include "tcbench/linalg.hpp"

namespace tcbench {

struct TailDecay {
  int segment = 0;          ///< L, steps per segment
  double rate = 0.0;        ///< (p3 / p2)^(1 / L): the factor ||x|| changes by per step at the end
  bool decreasing = false;  ///< p1 > p2 > p3 and the decrease did not slow by more than half
  /// Steps beyond K that ||x(K)|| needs at `rate` to fall below the tolerance (0 when it is below
  /// already); -1 unless `decreasing`. Capped at the largest int.
  int more_steps = -1;
};

/// Segments shorter than this (loops of fewer than 12 * kMinTailSegment steps) judge nothing.
inline constexpr int kMinTailSegment = 3;

/// The tail of the states x(0..K) (one per column), judged against `tolerance`; nothing when the loop
/// is too short or a state is not finite.
std::optional<TailDecay> tail_decay(const Matrix& states, double tolerance);

}  // namespace tcbench
