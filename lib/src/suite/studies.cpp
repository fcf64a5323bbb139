// [studies] and its [[studies.curve]] entries.
#include "suite/sections.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "suite/canonical.hpp"

namespace tcbench::detail {
namespace {

void parse_min_horizon(const TomlReader& r, const toml::node& node, MinHorizonStudy& mh) {
  const std::string path = "studies.min_horizon";
  mh.location = r.at(node);
  if (const auto* b = node.as_boolean()) {
    mh.enabled = b->get();
    return;
  }
  if (!node.is_table())
    r.fail(r.at(node), fmt::format("'{}' must be a boolean or a table, got {}", path, type_name(node)));
  const toml::table& t = *node.as_table();
  r.check_keys(t, path, {"enabled", "n_min", "n_max", "verify", "cost_ratio_within"});
  mh.enabled = true;
  if (const auto* n = t.get("enabled")) mh.enabled = r.expect_bool(*n, child(path, "enabled"));
  if (const auto* n = t.get("n_min")) mh.n_min = r.expect_int(*n, child(path, "n_min"), 1, kMaxHorizon);
  if (const auto* n = t.get("n_max")) {
    mh.n_max = r.expect_int(*n, child(path, "n_max"), 1, kMaxHorizon);
    if (mh.n_max < mh.n_min) {
      r.fail(r.at(*n), fmt::format("'{}.n_max' ({}) must be >= n_min ({})", path, mh.n_max, mh.n_min));
    }
  } else if (mh.n_max < mh.n_min) {
    r.fail(r.at(*t.get("n_min")),
           fmt::format("'{}.n_min' ({}) must be <= n_max ({}, the default)", path, mh.n_min, mh.n_max));
  }
  if (const auto* n = t.get("verify")) mh.verify = r.expect_int(*n, child(path, "verify"), 0, 100);
  if (const auto* n = t.get("cost_ratio_within")) {
    mh.cost_ratio_within = r.expect_positive(*n, child(path, "cost_ratio_within"));
  }
}

void parse_profile_list(const TomlReader& r, const toml::node& node, SuiteSpec& spec) {
  const std::string path = "studies.solver_profiles";
  const toml::array& a = r.expect_array(node, path, "solver profile names");
  Names defined;
  for (const auto& p : spec.solver_profiles) defined.push_back(p.name);
  std::vector<std::string> names;
  std::map<std::string, std::string> contents;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const toml::node& e = *a.get(i);
    const std::string epath = element(path, i);
    std::string name = r.expect_string(e, epath);
    const SolverProfile* p = spec.find_solver_profile(name);
    if (p == nullptr) {
      r.fail(r.at(e), fmt::format("unknown solver profile '{}'{}", name, hint(name, defined, "defined")));
    }
    if (std::find(names.begin(), names.end(), name) != names.end()) {
      r.fail(r.at(e), fmt::format("'{}': solver profile '{}' is listed twice", epath, name));
    }
    if (auto [it, inserted] = contents.try_emplace(detail::canonical_solver(p->settings), name); !inserted) {
      r.fail(r.at(e),
             fmt::format("solver profile '{}' has the same settings as '{}': its scenarios would repeat",
                         name, it->second));
    }
    names.push_back(std::move(name));
  }
  spec.studies.solver_profiles = std::move(names);
}

// Tail lengths: an array of integers >= 0, or a range table {from, to, step} of integers.
[[nodiscard]] std::vector<double> parse_tail_values(const TomlReader& r, const toml::node& node,
                                                    const std::string& path) {
  std::vector<double> out;
  if (const toml::array* a = node.as_array()) {
    if (a->empty()) r.fail(r.at(node), fmt::format("'{}' must not be empty", path));
    for (std::size_t i = 0; i < a->size(); ++i)
      out.push_back(static_cast<double>(r.expect_integer(*a->get(i), element(path, i), 0, kMaxHorizon)));
    return out;
  }
  const toml::table& t = r.expect_range_table(node, path, "integers");
  const auto tail = [&](const toml::node& n, const std::string& p) {
    return r.expect_integer(n, p, 0, kMaxHorizon);
  };
  const auto [from, to] = range_ends<std::int64_t>(r, t, path, tail);
  std::int64_t step = 1;
  if (const auto* n = t.get("step")) step = r.expect_integer(*n, child(path, "step"), 1, kMaxHorizon);
  for (std::int64_t m = from; m <= to; m += step) out.push_back(static_cast<double>(m));
  return out;
}

// c values: an array of numbers in [0, 1), or a range table {from, to, step}.
[[nodiscard]] std::vector<double> parse_c_values(const TomlReader& r, const toml::node& node,
                                                 const std::string& path) {
  const auto check_c = [&](const toml::node& n, const std::string& p) {
    const double v = r.expect_number(n, p);
    if (!(v >= 0.0 && v < 1.0)) r.fail(r.at(n), fmt::format("'{}' must lie in [0, 1), got {}", p, v));
    return v;
  };
  if (const toml::array* a = node.as_array()) {
    if (a->empty()) r.fail(r.at(node), fmt::format("'{}' must not be empty", path));
    std::vector<double> out;
    for (std::size_t i = 0; i < a->size(); ++i) out.push_back(check_c(*a->get(i), element(path, i)));
    return out;
  }
  const toml::table& t = r.expect_range_table(node, path, "numbers");
  const auto [from, to] = range_ends<double>(r, t, path, check_c);
  const double step = r.expect_positive(r.require(t, path, "step"), child(path, "step"));
  // The tolerance makes "0.05 to 0.97 step 0.01" include 0.97 despite rounding in (to - from) / step.
  const double intervals = std::floor((to - from) / step + 1e-9);
  if (intervals + 1.0 > static_cast<double>(kMaxRangePoints)) {
    r.fail(r.at(node), fmt::format("'{}' has more than {} points", path, kMaxRangePoints));
  }
  std::vector<double> out;
  const auto n = static_cast<std::size_t>(intervals) + 1;
  for (std::size_t i = 0; i < n; ++i) {
    // Rounded to 12 decimals so that 0.05 + 57 * 0.01 is 0.62, not 0.6200000000000001, in the tables.
    const double c = std::round((from + static_cast<double>(i) * step) * 1e12) / 1e12;
    out.push_back(std::min(c, to));
  }
  return out;
}

// Where a curve's constants come from instead: the certificate of a system's terminal. Giving the
// constants as well would leave it unclear which ones count.
[[nodiscard]] CurveCertificateSource parse_curve_certificate(const TomlReader& r, const toml::node& n,
                                                             const toml::table& t, const std::string& path,
                                                             const Names& constants, const SuiteSpec& spec) {
  const std::string cpath = child(path, "certificate");
  const toml::table& ct = r.expect_table(n, cpath);
  r.check_keys(ct, cpath, {"system", "terminal"});
  CurveCertificateSource src;
  src.system = expect_system_label(r, r.require(ct, cpath, "system"), child(cpath, "system"), spec).label;
  src.terminal =
      expect_terminal_label(r, r.require(ct, cpath, "terminal"), child(cpath, "terminal"), spec).label;
  for (const auto& k : constants) {
    if (const auto* given = t.get(k)) {
      r.fail(r.at(*given), fmt::format("'{}' comes from the certificate; give either 'certificate' or the "
                                       "constants, not both",
                                       child(path, k)));
    }
  }
  return src;
}

// The constants of a curve given in the file: gamma (seed curves) or C and rho, then epsilon and vbar.
void parse_curve_constants(const TomlReader& r, const toml::table& t, const std::string& path, CurveSpec& c) {
  if (c.kind == kSeedHorizonVsC) {
    const toml::node& gamma = r.require(t, path, "gamma");
    c.gamma = r.expect_number(gamma, child(path, "gamma"));
    if (!(c.gamma > 1.0)) r.fail(r.at(gamma), fmt::format("'{}.gamma' must be > 1, got {}", path, c.gamma));
  } else {
    const toml::node& C = r.require(t, path, "C");
    c.C = r.expect_number(C, child(path, "C"));
    if (!(c.C >= 1.0)) r.fail(r.at(C), fmt::format("'{}.C' must be >= 1, got {}", path, c.C));
    const toml::node& rho = r.require(t, path, "rho");
    c.rho = r.expect_number(rho, child(path, "rho"));
    if (!(c.rho > 0.0 && c.rho < 1.0))
      r.fail(r.at(rho), fmt::format("'{}.rho' must lie in (0, 1), got {}", path, c.rho));
  }
  c.epsilon = r.expect_positive(r.require(t, path, "epsilon"), child(path, "epsilon"));
  const toml::node& vbar = r.require(t, path, "vbar");
  c.vbar = r.expect_number(vbar, child(path, "vbar"));
  if (c.vbar < 0.0) r.fail(r.at(vbar), fmt::format("'{}.vbar' must be >= 0, got {}", path, c.vbar));
}

// The readings of a seed curve's horizon bound: A, B or both (the default).
[[nodiscard]] std::vector<horizon::Reading> parse_readings(const TomlReader& r, const toml::table& t,
                                                           const std::string& path) {
  std::string reading = "both";
  if (const auto* n = t.get("reading"))
    reading = r.expect_choice(*n, child(path, "reading"), {"A", "B", "both"});
  std::vector<horizon::Reading> readings;
  if (reading != "B") readings.push_back(horizon::Reading::kA);
  if (reading != "A") readings.push_back(horizon::Reading::kB);
  return readings;
}

[[nodiscard]] CurveSpec parse_curve(const TomlReader& r, const toml::table& t, const std::string& path,
                                    const SuiteSpec& spec) {
  CurveSpec c;
  c.location = r.at(t);
  c.kind = r.expect_choice(r.require(t, path, "kind"), child(path, "kind"),
                           {std::string(kSeedHorizonVsC), std::string(kKaHorizonVsTail)});
  const bool seed = c.kind == kSeedHorizonVsC;
  // The constants of the formula: given in the file, or all taken from a certificate.
  const Names constants = seed ? Names{"gamma", "epsilon", "vbar"} : Names{"C", "rho", "epsilon", "vbar"};
  Names keys{"kind", "label", seed ? "c" : "tail", "certificate"};
  keys.insert(keys.end(), constants.begin(), constants.end());
  if (seed) keys.emplace_back("reading");
  r.check_keys(t, path, keys);
  c.label = c.kind;
  if (const auto* n = t.get("label")) c.label = r.expect_label(*n, child(path, "label"));
  c.x = seed ? parse_c_values(r, r.require(t, path, "c"), child(path, "c"))
             : parse_tail_values(r, r.require(t, path, "tail"), child(path, "tail"));

  if (const auto* n = t.get("certificate")) {
    c.certificate = parse_curve_certificate(r, *n, t, path, constants, spec);
  } else {
    parse_curve_constants(r, t, path, c);
  }
  if (seed) c.readings = parse_readings(r, t, path);

  // Evaluate a curve with given constants now, so that a point outside the formula's domain is a
  // suite error, not a failure half-way through a run.
  if (!c.certificate) {
    try {
      (void)evaluate_curve(c);
    } catch (const Error& e) {
      r.fail(c.location, fmt::format("'{}' cannot be evaluated: {}", path, e.what()));
    }
  }
  return c;
}

}  // namespace

void parse_studies(const TomlReader& r, const toml::table& root,
                   SuiteSpec& spec) {  // after systems and terminals
  const toml::node* node = root.get("studies");
  if (node == nullptr) return;
  const toml::table& t = r.expect_table(*node, "studies");
  r.check_keys(t, "studies", {"closed_loops", "min_horizon", "certificates", "solver_profiles", "curve"});
  StudiesSpec& st = spec.studies;
  if (const auto* n = t.get("closed_loops")) st.closed_loops = r.expect_bool(*n, "studies.closed_loops");
  if (const auto* n = t.get("certificates")) st.certificates = r.expect_bool(*n, "studies.certificates");
  if (const auto* n = t.get("min_horizon")) parse_min_horizon(r, *n, st.min_horizon);
  if (const auto* n = t.get("solver_profiles")) parse_profile_list(r, *n, spec);
  if (const auto* n = t.get("curve")) {
    const toml::array& a = r.expect_array_of_tables(*n, "studies.curve");
    st.curves = parse_labeled<CurveSpec>(
        r, a, "studies.curve", "kind",
        [&](const toml::table& ct, const std::string& path) { return parse_curve(r, ct, path, spec); });
  }
}

}  // namespace tcbench::detail
