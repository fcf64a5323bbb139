// A system's initial states: a list, a grid or seeded samples.
#include "suite/sections.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <map>
#include <random>

#include "plural.hpp"
#include "suite/canonical.hpp"
#include "tcbench/non_finite.hpp"
#include "tcbench/suite/scenario.hpp"

namespace tcbench::detail {
namespace {

// One state: nx finite numbers inside the state box.
[[nodiscard]] Vector parse_state(const TomlReader& r, const toml::node& node, const std::string& path,
                                 const Problem& problem) {
  const int nx = problem.nx();
  const toml::array& a = r.expect_array(node, path, "numbers");
  if (static_cast<int>(a.size()) != nx) {
    r.fail(r.at(node),
           fmt::format("'{}' has {}, but system '{}' has {}", path, counted(a.size(), "entry", "entries"),
                       problem.name(), counted(nx, "state", "states")));
  }
  const Box& box = problem.system->state_box();
  Vector x(nx);
  for (int i = 0; i < nx; ++i) {
    const toml::node& e = *a.get(static_cast<std::size_t>(i));
    const std::string epath = element(path, static_cast<std::size_t>(i));
    x[i] = r.expect_number(e, epath);
    if (!(x[i] >= box.lower[i] && x[i] <= box.upper[i])) {
      r.fail(r.at(e),
             fmt::format("'{}' = {} is outside the state box X of system '{}' (x{} must lie in [{}, {}])",
                         epath, x[i], problem.name(), i + 1, box.lower[i], box.upper[i]));
    }
  }
  return x;
}

// f, its derivatives and l at the initial state x, with the input nearest 0 in U (lambda = 1 for the
// Hessian of lambda'f): a model that is not finite there fails every closed loop from x at its first
// solve, so the suite is refused at the state, with the function and the component.
void check_model_at(const TomlReader& r, const SourceLocation& where, const std::string& what,
                    const Problem& problem, const Vector& x) {
  const Vector u = admissible_input(*problem.system);
  if (const auto bad = first_non_finite_at(problem, x, u, Vector::Ones(problem.nx()))) {
    r.fail(where, fmt::format("{}: the model of system '{}' is not finite at this initial state: {} (u: the "
                              "input nearest 0 in U)",
                              what, problem.name(), describe(*bad)));
  }
}

// lower and upper of a grid or samples table, lower <= upper componentwise.
void parse_bounds(const TomlReader& r, const toml::table& t, const std::string& path, const Problem& problem,
                  InitialStateSpec& out) {
  out.lower = parse_state(r, r.require(t, path, "lower"), child(path, "lower"), problem);
  const toml::node& upper_node = r.require(t, path, "upper");
  out.upper = parse_state(r, upper_node, child(path, "upper"), problem);
  for (int i = 0; i < problem.nx(); ++i) {
    if (out.upper[i] < out.lower[i]) {
      r.fail(r.at(*upper_node.as_array()->get(static_cast<std::size_t>(i))),
             fmt::format("'{}.upper[{}]' = {} must be >= lower[{}] = {}", path, i, out.upper[i], i,
                         out.lower[i]));
    }
  }
}

void parse_grid(const TomlReader& r, const toml::node& node, const std::string& path, const Problem& problem,
                InitialStateSpec& out) {
  const toml::table& t = r.expect_table(node, path);
  r.check_keys(t, path, {"lower", "upper", "points"});
  out.kind = InitialStateKind::kGrid;
  parse_bounds(r, t, path, problem, out);
  const toml::node& points_node = r.require(t, path, "points");
  const std::string ppath = child(path, "points");
  const toml::array& pts = r.expect_array(points_node, ppath, "integers");
  const int nx = problem.nx();
  if (static_cast<int>(pts.size()) != nx) {
    r.fail(r.at(points_node),
           fmt::format("'{}' has {}, but system '{}' has {}", ppath, counted(pts.size(), "entry", "entries"),
                       problem.name(), counted(nx, "state", "states")));
  }
  std::size_t total = 1;
  for (int i = 0; i < nx; ++i) {
    const toml::node& e = *pts.get(static_cast<std::size_t>(i));
    const std::string epath = element(ppath, static_cast<std::size_t>(i));
    const int p = r.expect_int(e, epath, 1, static_cast<std::int64_t>(kMaxInitialStatesPerSystem));
    if (p > 1 && out.lower[i] == out.upper[i]) {
      r.fail(r.at(e),
             fmt::format("'{}' = {} would repeat one value: lower[{}] == upper[{}] (use 1)", epath, p, i, i));
    }
    out.points.push_back(p);
    total *= static_cast<std::size_t>(p);
    if (total > kMaxInitialStatesPerSystem) {
      r.fail(r.at(points_node), fmt::format("'{}' makes more than {} grid points (the per-system limit)",
                                            ppath, kMaxInitialStatesPerSystem));
    }
  }
  // Coordinate values; the last coordinate varies fastest.
  std::vector<std::vector<double>> values(static_cast<std::size_t>(nx));
  for (int i = 0; i < nx; ++i) {
    const int p = out.points[static_cast<std::size_t>(i)];
    auto& v = values[static_cast<std::size_t>(i)];
    if (p == 1) {
      v.push_back(0.5 * (out.lower[i] + out.upper[i]));
      continue;
    }
    for (int k = 0; k < p; ++k) {
      v.push_back(k == p - 1 ? out.upper[i] : out.lower[i] + (out.upper[i] - out.lower[i]) * k / (p - 1));
    }
  }
  std::vector<std::size_t> index(static_cast<std::size_t>(nx), 0);
  for (std::size_t n = 0; n < total; ++n) {
    Vector x(nx);
    for (int i = 0; i < nx; ++i)
      x[i] = values[static_cast<std::size_t>(i)][index[static_cast<std::size_t>(i)]];
    out.states.push_back(std::move(x));
    for (int i = nx - 1; i >= 0; --i) {
      const auto ui = static_cast<std::size_t>(i);
      if (++index[ui] < values[ui].size()) break;
      index[ui] = 0;
    }
  }
}

void parse_samples(const TomlReader& r, const toml::node& node, const std::string& path,
                   const Problem& problem, std::uint64_t base_seed, InitialStateSpec& out) {
  const toml::table& t = r.expect_table(node, path);
  r.check_keys(t, path, {"lower", "upper", "count", "seed"});
  out.kind = InitialStateKind::kSamples;
  parse_bounds(r, t, path, problem, out);
  out.count = r.expect_int(r.require(t, path, "count"), child(path, "count"), 1,
                           static_cast<std::int64_t>(kMaxInitialStatesPerSystem));
  out.seed = base_seed;
  if (const auto* n = t.get("seed"))
    out.seed = static_cast<std::uint64_t>(r.expect_integer(*n, child(path, "seed"), 0, kInt64Max));
  // Documented in docs/suite-format.md: keep in step.
  std::mt19937_64 generator(fnv1a64(fmt::format("tcbench.initial_states.samples:{}", out.seed)));
  const int nx = problem.nx();
  for (int n = 0; n < out.count; ++n) {
    Vector x(nx);
    for (int i = 0; i < nx; ++i) {
      const double u = static_cast<double>(generator() >> 11) * 0x1.0p-53;  // [0, 1), 53 random bits
      const double v = out.lower[i] + u * (out.upper[i] - out.lower[i]);
      x[i] = std::clamp(v, out.lower[i], out.upper[i]);
    }
    out.states.push_back(std::move(x));
  }
}

}  // namespace

// Initial states

InitialStateSpec parse_initial_states(const TomlReader& r, const toml::node& node, const std::string& path,
                                      const Problem& problem, std::uint64_t base_seed) {
  InitialStateSpec out;
  out.location = r.at(node);
  if (const toml::array* a = node.as_array()) {
    out.kind = InitialStateKind::kList;
    if (a->empty()) r.fail(r.at(node), fmt::format("'{}' must not be empty", path));
    std::map<std::string, std::size_t> seen;
    for (std::size_t i = 0; i < a->size(); ++i) {
      const toml::node& e = *a->get(i);
      const std::string epath = element(path, i);
      if (!e.is_array()) {
        r.fail(r.at(e), fmt::format("'{}' must be a state (an array of {}; initial_states is a list of "
                                    "states such as [[0.1, 0.2]]), got {}",
                                    epath, counted(problem.nx(), "number", "numbers"), type_name(e)));
      }
      Vector x = parse_state(r, e, epath, problem);
      if (auto [it, inserted] = seen.try_emplace(detail::canonical_vector(x), i); !inserted) {
        r.fail(r.at(e), fmt::format("'{}' repeats {}", epath, element(path, it->second)));
      }
      check_model_at(r, r.at(e), fmt::format("'{}'", epath), problem, x);
      out.states.push_back(std::move(x));
    }
    return out;
  }
  const auto [key, value] = r.expect_table_of_one(node, path, "states", "grid", "samples");
  if (key == "grid") {
    parse_grid(r, *value, child(path, "grid"), problem, out);
  } else {
    parse_samples(r, *value, child(path, "samples"), problem, base_seed, out);
  }
  std::map<std::string, std::size_t> seen;
  for (std::size_t i = 0; i < out.states.size(); ++i) {
    if (auto [it, inserted] = seen.try_emplace(detail::canonical_vector(out.states[i]), i); !inserted) {
      r.fail(out.location, fmt::format("'{}' generates the same initial state twice (states {} and {})", path,
                                       it->second, i));
    }
    check_model_at(r, out.location, fmt::format("'{}' state {}", path, i), problem, out.states[i]);
  }
  return out;
}

}  // namespace tcbench::detail
