#pragma once
/// \file terminal/learned_terminal_options.hpp
/// The options the two learned strategies, "avi" (approximate_value_iteration.hpp) and "adp-pi"
/// (adp_policy_iteration.hpp), have in common: the monomial basis, the sample sets, the probes of the
/// certificate (theory §5.3) and the greedy law's Newton solver. Each strategy's Options derives
/// from LearnedTerminalOptions and adds its iteration's own (tolerance, iteration limit, ...).

#include <cstdint>
#include <memory>
#include <optional>
#include <string_view>
#include <vector>

#include "tcbench/basis.hpp"
#include "tcbench/linalg.hpp"
#include "tcbench/terminal/greedy_policy.hpp"
#include "tcbench/terminal/option_reader.hpp"
#include "tcbench/terminal/strategy.hpp"

namespace tcbench {

struct LearnedTerminalOptions {
  std::vector<int> degrees{2, 3};  ///< exact monomial degrees of the basis
  bool scale_features = true;      ///< scale features by omega^-degree
  double omega = 0.12;             ///< Omega = [-omega, omega]^nx
  int train_samples = 80;
  int eval_samples = 1000;
  int sphere_samples = 50;  ///< per sphere radius (1e-3 and 1e-2), added to E
  std::uint64_t seed = 1;
  int rollout_steps = 100;        ///< gamma rollout length (theory §5.3)
  int epsilon_directions = 1000;  ///< probe directions of the eps_D bisection (theory §5.3)
  std::optional<double> vbar;     ///< nullopt: max over X of l(x, 0)
  GreedySettings greedy;

  /// Throws tcbench::Error "strategy 'STRATEGY': option 'KEY' ..." naming the first invalid field.
  void validate_shared(std::string_view strategy) const;
  /// Sets the shared fields from `reader` (the keys of learned_option_infos()).
  void read_shared(std::string_view strategy, const OptionReader& reader);

  /// The monomial basis on `nx` states. Throws tcbench::Error when train_samples is below its
  /// number of functions (the least-squares fit would be ill-posed).
  [[nodiscard]] std::shared_ptr<const MonomialBasis> make_basis(std::string_view strategy, int nx) const;
  /// The training set S and the evaluation set E (then the points on the spheres ||x|| = 1e-3 and
  /// 1e-2 appended to E), drawn in this order from one generator seeded with `seed` (theory §1).
  void draw_samples(int nx, Matrix& train, Matrix& eval) const;
};

/// What a learned strategy's option table says of the keys that differ between the two.
struct LearnedOptionTexts {
  std::string_view train_samples;  ///< meaning of train_samples
  std::string_view eval_samples;   ///< meaning of eval_samples
  std::string_view newton_max;     ///< meaning of newton_max_iterations
};

/// The option table of a learned strategy: the shared keys with their defaults and meanings, and the
/// strategy's `own` keys after `seed` (so `tcbench list` and error messages read basis and samples,
/// then the iteration, then the certificate's probes and the Newton solver).
[[nodiscard]] std::vector<OptionInfo> learned_option_infos(const LearnedOptionTexts& texts,
                                                           const std::vector<OptionInfo>& own);

}  // namespace tcbench
