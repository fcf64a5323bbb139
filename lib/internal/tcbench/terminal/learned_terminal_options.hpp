#pragma once
/// \file terminal/learned_terminal_options.hpp
/// The options the two learned strategies, "avi" (approximate_value_iteration.hpp) and "adp-pi"
/// (adp_policy_iteration.hpp), have in common: the monomial basis, the sample sets, the probes of the
/// certificate (theory §5.3) and the greedy law's Newton solver. Each strategy's Options derives
/// from LearnedTerminalOptions and adds its iteration's own (tolerance, iteration limit, ...); its
/// option table (learned_option_table) holds the shared keys and its own.

#include <algorithm>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "tcbench/basis.hpp"
#include "tcbench/linalg.hpp"
#include "tcbench/problem.hpp"
#include "tcbench/terminal/auto_defaults.hpp"
#include "tcbench/terminal/greedy_policy.hpp"
#include "tcbench/terminal/learned_certificate.hpp"
#include "tcbench/terminal/option_table.hpp"

namespace tcbench {

/// The shared fields; their defaults and meanings: learned_option_specs().
struct LearnedTerminalOptions {
  std::vector<int> degrees;     ///< exact monomial degrees of the basis
  bool scale_features;          ///< scale features by omega^-degree
  std::optional<double> omega;  ///< Omega = [-omega, omega]^nx; nullopt: auto (auto_defaults.hpp)
  int train_samples;
  int eval_samples;
  int sphere_samples;  ///< per sphere radius (1e-3 and 1e-2), added to E
  std::uint64_t seed;
  int rollout_steps;           ///< gamma rollout length (theory §5.3)
  int epsilon_directions;      ///< probe directions of the eps_D bisection (theory §5.3)
  std::optional<double> vbar;  ///< nullopt: max over X of l(x, 0)
  GreedySettings greedy;

  /// The half-width of Omega on this problem: the option, or the auto rule (throws tcbench::Error
  /// "strategy 'STRATEGY': omega = auto ..." where that fails). A run resolves it once and keeps it.
  [[nodiscard]] OmegaChoice omega_on(const Problem& problem, std::string_view strategy) const;
  /// The monomial basis on `nx` states (features scaled by the half-width `omega` of Omega when
  /// scale_features is set). Throws tcbench::Error when train_samples is below its number of
  /// functions (the least-squares fit would be ill-posed).
  [[nodiscard]] std::shared_ptr<const MonomialBasis> make_basis(std::string_view strategy, int nx,
                                                                double omega) const;
  /// The training set S and the evaluation set E on [-omega, omega]^nx (then the points on the spheres
  /// ||x|| = 1e-3 and 1e-2 appended to E), drawn in this order from one generator seeded with `seed`
  /// (theory §1).
  void draw_samples(int nx, double omega, Matrix& train, Matrix& eval) const;
  /// The certification step's settings on `nx` states and Omega = [-omega, omega]^nx (probes, vbar,
  /// Newton solver).
  [[nodiscard]] CertificationSettings certification(int nx, double omega) const;

 protected:
  /// The fields are set by the deriving strategy's option table.
  LearnedTerminalOptions() = default;
};

/// What a learned strategy's option table says of the keys that differ between the two.
struct LearnedOptionTexts {
  std::string_view train_samples;  ///< meaning of train_samples
  std::string_view eval_samples;   ///< meaning of eval_samples
  std::string_view newton_max;     ///< meaning of newton_max_iterations
};

/// The shared keys, in the order in which they are read and checked.
[[nodiscard]] std::vector<OptionSpec<LearnedTerminalOptions>> learned_option_specs(
    const LearnedOptionTexts& texts);

/// The option table of a learned strategy: the shared keys, then the strategy's `own` keys, are read
/// and checked in turn; `tcbench list` shows the own keys after `seed` (basis and samples, then the
/// iteration, then the certificate's probes and the Newton solver). Messages name the key as
/// "option 'KEY'".
template <class O>
OptionTable<O> learned_option_table(std::string strategy, std::string description,
                                    const LearnedOptionTexts& texts, std::vector<OptionSpec<O>> own) {
  std::vector<OptionSpec<O>> specs;
  for (auto& s : learned_option_specs(texts)) {
    OptionSpec<O> widened{s.name, s.default_text, s.meaning, nullptr, nullptr};
    widened.read = [read = s.read](const OptionReader& r, const std::string& key, O& o) {
      return read(r, key, o);
    };
    if (s.check) widened.check = [check = s.check](const O& o) { return check(o); };
    specs.push_back(std::move(widened));
  }
  std::vector<std::string> listing;
  for (const auto& s : specs) listing.push_back(s.name);
  auto at = std::find(listing.begin(), listing.end(), "seed") + 1;
  for (auto& s : own) {
    at = listing.insert(at, s.name) + 1;
    specs.push_back(std::move(s));
  }
  return OptionTable<O>(std::move(strategy), std::move(description), std::move(specs), listing);
}

}  // namespace tcbench
