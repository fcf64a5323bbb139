#pragma once
// Helpers shared by the tests of the terminal strategies: reading a certificate, printing it, the
// error message of a set of options, and the thread-count determinism check.

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "tcbench/basis.hpp"
#include "tcbench/error.hpp"
#include "tcbench/horizon.hpp"
#include "tcbench/problem.hpp"
#include "tcbench/terminal/basis_terminal_cost.hpp"
#include "tcbench/terminal/option_reader.hpp"
#include "tcbench/terminal/strategy.hpp"

namespace tcbench::test {

#ifdef NDEBUG
constexpr bool kOptimised = true;
#else
constexpr bool kOptimised = false;
#endif

/// The certificate's constant `name`; a missing one fails the test and reads as NaN.
inline double constant(const Certificate& c, const std::string& name) {
  const auto v = c.get(name);
  EXPECT_TRUE(v.has_value()) << name;
  return v.value_or(std::nan(""));
}

/// The certificate's self-check `name`, nullptr when there is none.
inline const SelfCheck* find_check(const Certificate& c, const std::string& name) {
  const auto it =
      std::find_if(c.checks.begin(), c.checks.end(), [&](const SelfCheck& s) { return s.name == name; });
  return it == c.checks.end() ? nullptr : &*it;
}

/// The certificate's self-check `name`; throws tcbench::Error when there is none.
inline const SelfCheck& check(const Certificate& c, const std::string& name) {
  const SelfCheck* found = find_check(c, name);
  if (found == nullptr) throw Error("no check " + name);
  return *found;
}

/// The certificate's audit `name` (Certificate::audits); throws tcbench::Error when there is none.
inline const SelfCheck& audit(const Certificate& c, const std::string& name) {
  const auto it =
      std::find_if(c.audits.begin(), c.audits.end(), [&](const SelfCheck& s) { return s.name == name; });
  if (it == c.audits.end()) throw Error("no audit " + name);
  return *it;
}

/// Prints the offline times, horizon, constants and checks as "[ info ]" lines.
inline void print_certificate(const TrainedTerminal& t) {
  std::printf("[ info ] %s: offline %.2f s (cpu of the calling thread %.2f s), horizon %d (%s)\n",
              t.strategy.c_str(), t.offline_time_s, t.offline_cpu_s, t.certificate.horizon.value_or(-1),
              t.certificate.horizon_source.c_str());
  for (const auto& c : t.certificate.constants) {
    std::printf("[ info ]   %-20s = %-12.6g %s\n", c.name.c_str(), c.value, c.how.c_str());
  }
  for (const auto& c : t.certificate.checks) {
    std::printf("[ info ]   check %-26s %s margin %.3g: %s\n", c.name.c_str(), c.passed ? "PASS" : "FAIL",
                c.worst_margin, c.detail.c_str());
  }
}

/// The message with which strategy S rejects `given`, or "no error".
template <class S>
std::string option_error(const StrategyOptions& given) {
  try {
    (void)S::from(OptionReader(S::option_table().strategy(), given, S::option_infos()));
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

/// The Options strategy S reads from `given` (and its defaults for the keys not given).
template <class S>
typename S::Options parsed(const StrategyOptions& given) {
  return S::from(OptionReader(S::option_table().strategy(), given, S::option_infos()));
}

/// Strategy S refuses to be constructed from its default Options changed by `change`.
template <class S, class Change>
void expect_construction_rejects(Change change) {
  typename S::Options bad;
  change(bad);
  EXPECT_THROW(S{bad}, Error);
}

/// A learned strategy's options read from no key: the shared defaults that `tcbench list` shows and
/// its Options struct has (the basis degrees, the sample counts, the tolerance, vbar = auto).
template <class S>
typename S::Options expect_learned_defaults() {
  const typename S::Options o = parsed<S>({});
  const typename S::Options d;
  EXPECT_EQ(o.degrees, d.degrees);
  EXPECT_EQ(o.train_samples, 80);
  EXPECT_EQ(o.eval_samples, 1000);
  EXPECT_EQ(o.tolerance, d.tolerance);
  EXPECT_FALSE(o.vbar.has_value());
  return o;
}

/// Each key=value of `bad` (separated by spaces), given alone, is rejected by strategy S with a
/// message naming the key.
template <class S>
void expect_rejected_naming_the_key(const std::string& bad) {
  std::istringstream in(bad);
  for (std::string item; in >> item;) {
    const std::string key = item.substr(0, item.find('='));
    const std::string value = item.substr(std::min(item.size(), key.size() + 1));
    EXPECT_NE(option_error<S>({{key, value}}).find(key), std::string::npos) << item;
  }
}

/// Sizes of a learned strategy's run for tests; the fields left empty keep their value.
struct LearnedTestSizes {
  std::optional<int> max_iterations{}, train_samples{}, eval_samples{}, sphere_samples{}, rollout_steps{},
      epsilon_directions{};
};

/// `o` with the given sizes.
template <class O>
O resized(O o, const LearnedTestSizes& s) {
  if (s.max_iterations) o.max_iterations = *s.max_iterations;
  if (s.train_samples) o.train_samples = *s.train_samples;
  if (s.eval_samples) o.eval_samples = *s.eval_samples;
  if (s.sphere_samples) o.sphere_samples = *s.sphere_samples;
  if (s.rollout_steps) o.rollout_steps = *s.rollout_steps;
  if (s.epsilon_directions) o.epsilon_directions = *s.epsilon_directions;
  return o;
}

/// A learned strategy's options for the orbital certificate tests: its defaults in optimised
/// builds; in debug builds, ~200x slower (nested AutoDiff of the orbital model), fewer samples,
/// rollout steps and probe directions.
template <class O>
O orbital_test_options(O o) {
  if (kOptimised) return o;
  return resized(o, {.train_samples = 40,
                     .eval_samples = 30,
                     .sphere_samples = 3,
                     .rollout_steps = 5,
                     .epsilon_directions = 4});
}

/// A learned strategy's options for a quick run.
template <class O>
O quick_test_options(O o) {
  return resized(o, {.max_iterations = 3,
                     .eval_samples = 16,
                     .sphere_samples = 1,
                     .rollout_steps = 2,
                     .epsilon_directions = 2});
}

/// The seed formula's constants of a learned certificate with constant c: gamma bounds V/l (the
/// N' = 0 term), epsilon = min(eps_Omega, eps_D), n0 and the horizons of readings A and B.
inline void expect_seed_horizons(const Certificate& cert, double c) {
  const double gamma = constant(cert, "gamma"), eps = constant(cert, "epsilon"),
               vbar = constant(cert, "vbar");
  EXPECT_GE(gamma, constant(cert, "v_over_l_max"));
  EXPECT_EQ(eps, std::min(constant(cert, "epsilon_omega"), constant(cert, "epsilon_d")));
  EXPECT_EQ(constant(cert, "n0"), horizon::n0(gamma, eps, vbar));
  EXPECT_EQ(constant(cert, "horizon_a"), horizon::seed_horizon(gamma, eps, vbar, c, horizon::Reading::kA));
  ASSERT_TRUE(cert.horizon.has_value());
  EXPECT_EQ(*cert.horizon, horizon::seed_horizon(gamma, eps, vbar, c, horizon::Reading::kB));
}

/// Split unscaled weights into the symmetric matrix of the quadratic part and the largest |weight| of
/// the other degrees.
inline std::pair<Matrix, double> quadratic_part(const MonomialBasis& basis, const Vector& w_scaled) {
  const Vector w = basis.unscaled_weights(w_scaled);
  const int n = basis.nx();
  Matrix P = Matrix::Zero(n, n);
  double other = 0.0;
  for (int k = 0; k < basis.size(); ++k) {
    if (basis.degree(k) != 2) {
      other = std::max(other, std::abs(w(k)));
      continue;
    }
    int a = -1, b = -1;
    for (int j = 0; j < n; ++j) {
      for (int e = 0; e < basis.exponents()(k, j); ++e) (a < 0 ? a : b) = j;
    }
    if (a == b) {
      P(a, a) = w(k);
    } else {
      P(a, b) = P(b, a) = 0.5 * w(k);
    }
  }
  return {P, other};
}

/// max |M - ref| / max |ref|.
inline double max_rel(const Matrix& M, const Matrix& ref) {
  return (M - ref).cwiseAbs().maxCoeff() / ref.cwiseAbs().maxCoeff();
}

/// Training at one and at two threads gives the same weights, constants (timings aside) and margins.
inline void expect_same_at_one_and_two_threads(const Strategy& strategy, const Problem& p) {
  auto run_with = [&](int threads) {
    const tbb::global_control limit(tbb::global_control::max_allowed_parallelism,
                                    static_cast<std::size_t>(threads));
    return strategy.train(p);
  };
  const TrainedTerminal a = run_with(1), b = run_with(2);
  EXPECT_EQ(dynamic_cast<const BasisTerminalCost&>(*a.cost).weights(),
            dynamic_cast<const BasisTerminalCost&>(*b.cost).weights());
  ASSERT_EQ(a.certificate.constants.size(), b.certificate.constants.size());
  for (std::size_t i = 0; i < a.certificate.constants.size(); ++i) {
    const auto& ca = a.certificate.constants[i];
    if (ca.name.ends_with("time_s")) continue;
    EXPECT_EQ(ca.value, b.certificate.constants[i].value) << ca.name;
  }
  ASSERT_EQ(a.certificate.checks.size(), b.certificate.checks.size());
  for (std::size_t i = 0; i < a.certificate.checks.size(); ++i) {
    EXPECT_EQ(a.certificate.checks[i].worst_margin, b.certificate.checks[i].worst_margin);
  }
}

}  // namespace tcbench::test
