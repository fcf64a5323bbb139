#include "tcbench/terminal/learned_terminal_options.hpp"

#include <fmt/format.h>

#include <charconv>
#include <string>

#include "tcbench/box.hpp"
#include "tcbench/error.hpp"
#include "tcbench/random.hpp"
#include "tcbench/terminal/sampling.hpp"
#include "terminal/learning_common.hpp"

namespace tcbench {
namespace {

using L = LearnedTerminalOptions;

// "2,3" -> {2, 3}: the degrees as they are read.
Complaint read_degrees(const OptionReader& reader, const std::string& key, L& o) {
  const std::string text = reader.text(key);
  o.degrees.clear();
  std::size_t pos = 0;
  while (pos <= text.size()) {
    const std::size_t comma = std::min(text.find(',', pos), text.size());
    const std::string item = text.substr(pos, comma - pos);
    int v = 0;
    auto [end, ec] = std::from_chars(item.data(), item.data() + item.size(), v);
    if (item.empty() || ec != std::errc() || end != item.data() + item.size()) {
      return fmt::format("must be a comma-separated list of integers, got '{}'", text);
    }
    o.degrees.push_back(v);
    pos = comma + 1;
  }
  return std::nullopt;
}

Complaint check_degrees(const L& o) {
  if (o.degrees.empty()) return "must list at least one degree";
  for (std::size_t i = 0; i < o.degrees.size(); ++i) {
    if (!(o.degrees[i] >= 1 && o.degrees[i] <= 10))
      return fmt::format("must lie in [1, 10], got {}", o.degrees[i]);
    if (i > 0 && !(o.degrees[i] > o.degrees[i - 1])) return "must be strictly increasing";
  }
  return std::nullopt;
}

Complaint read_flag(const OptionReader& reader, const std::string& key, L& o) {
  const int v = reader.integer(key);
  if (v != 0 && v != 1) return fmt::format("must be 0 or 1, got {}", v);
  o.scale_features = v == 1;
  return std::nullopt;
}

// The Newton solver's keys, stored into GreedySettings (whose defaults they show).
std::vector<OptionSpec<L>> newton_specs(const LearnedOptionTexts& texts) {
  const GreedySettings defaults;
  OptionSpec<L> max_iterations{"newton_max_iterations", fmt::format("{}", defaults.max_iterations),
                               std::string(texts.newton_max), nullptr, nullptr};
  max_iterations.read = [](const OptionReader& r, const std::string& key, L& o) -> Complaint {
    o.greedy.max_iterations = r.integer(key);
    return std::nullopt;
  };
  max_iterations.check = [](const L& o) { return at_least(1)(o.greedy.max_iterations); };
  OptionSpec<L> tol{"newton_tol", fmt::format("{}", defaults.step_tol),
                    "Newton stops at ||du|| <= newton_tol (1 + ||u||)", nullptr, nullptr};
  tol.read = [](const OptionReader& r, const std::string& key, L& o) -> Complaint {
    o.greedy.step_tol = r.number(key);
    return std::nullopt;
  };
  tol.check = [](const L& o) { return positive()(o.greedy.step_tol); };
  return {max_iterations, tol};
}

}  // namespace

std::vector<OptionSpec<L>> learned_option_specs(const LearnedOptionTexts& texts) {
  std::vector<OptionSpec<L>> specs = {
      {"degrees", "2,3", "exact monomial degrees of the basis (docs/theory.md §1.1)", read_degrees,
       check_degrees},
      {"scale_features", "1", "1: scale feature k by omega^-degree for conditioning, 0: plain monomials",
       read_flag, nullptr},
      auto_option<L>("omega", fmt::format("{}; training domain Omega = [-omega, omega]^n", kAutoOmegaRule),
                     &L::omega, positive()),
      integer_option<L>("train_samples", "80", std::string(texts.train_samples), &L::train_samples,
                        at_least(1)),
      integer_option<L>("eval_samples", "1000", std::string(texts.eval_samples), &L::eval_samples,
                        at_least(1)),
      integer_option<L>("sphere_samples", "50",
                        "extra evaluation points on each sphere ||x|| = 1e-3 and 1e-2", &L::sphere_samples,
                        at_least(0)),
      seed_option<L>("seed", "1", "seed of the std::mt19937_64 sample generator", &L::seed),
      integer_option<L>("rollout_steps", "100",
                        "length T of the greedy rollouts behind gamma (docs/theory.md §5.3)",
                        &L::rollout_steps, at_least(0)),
      integer_option<L>("epsilon_directions", "1000",
                        "probe directions of the eps_D bisection (docs/theory.md §5.3)",
                        &L::epsilon_directions, at_least(0)),
      vbar_option<L>("vbar",
                     "vbar of docs/theory.md §5.1; auto = max over X of l(x,0) (docs/theory.md §9 item 1)",
                     &L::vbar,
                     /*says_value=*/false),
  };
  for (auto& s : newton_specs(texts)) specs.push_back(std::move(s));
  return specs;
}

OmegaChoice LearnedTerminalOptions::omega_on(const Problem& problem, std::string_view strategy) const {
  return choose_omega(problem, omega, strategy);
}

std::shared_ptr<const MonomialBasis> LearnedTerminalOptions::make_basis(std::string_view strategy, int nx,
                                                                        double omega_half_width) const {
  auto basis = std::make_shared<const MonomialBasis>(nx, degrees, scale_features ? omega_half_width : 1.0);
  if (train_samples < basis->size()) {
    throw Error(
        fmt::format("strategy '{}': option 'train_samples' ({}) must be >= the number of basis "
                    "functions ({}) for a well-posed fit",
                    strategy, train_samples, basis->size()));
  }
  return basis;
}

void LearnedTerminalOptions::draw_samples(int nx, double omega_half_width, Matrix& train,
                                          Matrix& eval) const {
  SeededGenerator generator(seed);
  const Box box = Box::uniform(nx, -omega_half_width, omega_half_width);
  train = uniform_points(generator, box, train_samples);
  eval = uniform_points(generator, box, eval_samples);
  for (const double radius : {1e-3, 1e-2})
    eval = detail::hcat(eval, sphere_points(generator, nx, radius, sphere_samples));
}

CertificationSettings LearnedTerminalOptions::certification(int nx, double omega_half_width) const {
  CertificationSettings cs;
  cs.omega = Box::uniform(nx, -omega_half_width, omega_half_width);
  cs.rollout_steps = rollout_steps;
  cs.epsilon_directions = epsilon_directions;
  cs.seed = seed;
  cs.vbar = vbar;
  cs.greedy = greedy;
  return cs;
}

}  // namespace tcbench
