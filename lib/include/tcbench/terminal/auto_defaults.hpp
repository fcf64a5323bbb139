#pragma once
/// \file terminal/auto_defaults.hpp
/// Defaults derived from the problem rather than from one system (docs/theory.md §8.2). The option
/// `omega` of "none", "lqr", "adp-pi" and "avi" (Omega = [-omega, omega]^nx, where their constants
/// are measured) defaults to `auto`: the smallest box [-w, w]^nx around the largest ball
/// B_eps = {x'Qx <= eps} on which the LQR law u = Kx of the linearisation stays admissible and
/// converges on the model. A user's strategy can take the same rule (examples/scaled_lqr.cpp).

#include <optional>
#include <string_view>

#include "tcbench/problem.hpp"

namespace tcbench {

/// The rule as `tcbench list` states it (the start of the option's meaning).
inline constexpr std::string_view kAutoOmegaRule =
    "auto: smallest box around the largest B_eps on which u = Kx stays admissible, docs/theory.md §8.2";

/// The probes of the B_eps search: those of "lqr-tail" with its default options (1000 random points and
/// the extremal ones, seed 1, trajectories of at most 10000 steps until their cost has decayed by 1e-12,
/// bisection to a relative 1e-3), so that its default B_eps and the auto Omega's are the same ball.
inline constexpr int kAutoOmegaProbes = 1000;

struct AutoOmega {
  double omega = 0.0;    ///< half-width w of Omega = [-w, w]^nx
  double epsilon = 0.0;  ///< the eps of the ball B_eps it is built around
  /// w is the smallest half-width of X rather than the ball's extent (an X narrower in some
  /// coordinate than the ball's bounding box)
  bool clipped_to_x = false;
};

/// omega = auto [D]: eps is the largest value whose sampled LQR trajectories from B_eps stay in
/// X x U and decay (lqr_local::bisect_epsilon from epsilon_one_step, the exact one-step bound), and
/// w = sqrt(eps max_i (Q^-1)_ii), the half-width of the smallest box [-w, w]^nx containing B_eps,
/// clipped to the smallest half-width of X. Then B_eps lies in Omega (epsilon_omega >= eps unless
/// clipped): Omega does not cap the eps of the certificates, and it reaches no further than the ball
/// on which the local law their constants rest on works. Throws tcbench::Error "omega = auto ...; set
/// omega" when Q is not positive definite, the linearisation is not stabilisable, a box is unbounded
/// or no eps > 0 is admissible.
AutoOmega auto_omega(const Problem& problem);

/// The half-width of Omega a strategy uses: the option, or auto_omega(problem).omega when it is
/// "auto" (nullopt). `automatic` says which.
struct OmegaChoice {
  double omega = 0.0;
  bool automatic = false;
};

/// Throws tcbench::Error "strategy 'STRATEGY': omega = auto ..." where auto_omega does.
OmegaChoice choose_omega(const Problem& problem, const std::optional<double>& option,
                         std::string_view strategy);

}  // namespace tcbench
