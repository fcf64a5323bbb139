#include "tcbench/sweep/suite.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <optional>
#include <random>
#include <set>
#include <sstream>
#include <utility>

#include "sweep/canonical.hpp"
#include "tcbench/file_text.hpp"
#include "tcbench/ocp/ipopt_solver.hpp"
#include "tcbench/one_line.hpp"
#include "tcbench/spelling.hpp"
#include "tcbench/sweep/scenario.hpp"

namespace tcbench {

std::string SourceLocation::to_string() const { return fmt::format("{}:{}:{}", file, line, column); }

SuiteError::SuiteError(SourceLocation location, const std::string& message)
    // Messages quote the file's text (toml++'s "saw '...'", key names, strings), which may hold line
    // breaks: escaped, so that every error stays on one line.
    : Error(fmt::format("{}: {}", one_line(location.to_string()), one_line(message))),
      location_(std::move(location)),
      message_(one_line(message)) {}

const SolverProfile* SuiteSpec::find_solver_profile(std::string_view profile_name) const {
  for (const auto& p : solver_profiles) {
    if (p.name == profile_name) return &p;
  }
  return nullptr;
}

const std::vector<int>& TerminalSpec::horizons_on(const SystemSpec& system) const {
  return horizons.empty() ? system.horizons : horizons;
}

bool ReportSpec::shows(const std::string& system, const std::string& terminal, int horizon,
                       std::size_t x0_index) const {
  for (const auto& f : trajectories) {
    if (f.system == system && f.horizon == horizon && f.x0_index == x0_index &&
        std::find(f.terminals.begin(), f.terminals.end(), terminal) != f.terminals.end()) {
      return true;
    }
  }
  return false;
}

CurveTable evaluate_curve(const CurveSpec& curve) { return evaluate_curve(curve, {}); }

CurveTable evaluate_curve(const CurveSpec& curve, const std::map<std::string, double>& constants) {
  const auto constant = [&](const std::string& name, double given) {
    if (!curve.certificate) return given;
    const auto it = constants.find(name);
    if (it == constants.end()) {
      throw Error(fmt::format("curve '{}': the certificate of '{}' on '{}' has no constant '{}'", curve.label,
                              curve.certificate->terminal, curve.certificate->system, name));
    }
    return it->second;
  };
  CurveTable t;
  const double epsilon = constant("epsilon", curve.epsilon);
  const double vbar = constant("vbar", curve.vbar);
  if (curve.kind == "ka_horizon_vs_tail") {
    const double C = constant("C", curve.C);
    const double rho = constant("rho", curve.rho);
    t.header = {"tail", "horizon"};
    for (const double m : curve.x) {
      t.rows.push_back(
          {m, static_cast<double>(horizon::ka_horizon(C, rho, epsilon, vbar, static_cast<int>(m)))});
    }
    return t;
  }
  const double gamma = constant("gamma", curve.gamma);
  t.header = {"c"};
  for (const auto r : curve.readings)
    t.header.push_back(r == horizon::Reading::kA ? "horizon_a" : "horizon_b");
  for (const double c : curve.x) {
    std::vector<double> row{c};
    for (const auto r : curve.readings)
      row.push_back(static_cast<double>(horizon::seed_horizon(gamma, epsilon, vbar, c, r)));
    t.rows.push_back(std::move(row));
  }
  return t;
}

namespace {

constexpr std::string_view kSeedHorizonVsC = "seed_horizon_vs_c";
constexpr std::string_view kKaHorizonVsTail = "ka_horizon_vs_tail";
constexpr std::int64_t kIntMax = std::numeric_limits<int>::max();
constexpr std::int64_t kInt64Max = std::numeric_limits<std::int64_t>::max();
constexpr std::int64_t kMaxHorizon = 1'000'000;

using Names = std::vector<std::string>;

std::string type_name(const toml::node& n) {
  switch (n.type()) {
    case toml::node_type::table:
      return "table";
    case toml::node_type::array:
      return "array";
    case toml::node_type::string:
      return "string";
    case toml::node_type::integer:
      return "integer";
    case toml::node_type::floating_point:
      return "float";
    case toml::node_type::boolean:
      return "boolean";
    case toml::node_type::date:
      return "date";
    case toml::node_type::time:
      return "time";
    case toml::node_type::date_time:
      return "date-time";
    case toml::node_type::none:
      break;
  }
  return "nothing";
}

// " (did you mean 'x'?)" or " (valid: a, b, c)".
std::string hint(std::string_view word, const Names& candidates, std::string_view valid_word = "valid") {
  if (candidates.empty()) return "";
  if (auto best = closest_name(word, candidates)) return fmt::format(" (did you mean '{}'?)", *best);
  return fmt::format(" ({}: {})", valid_word, fmt::join(candidates, ", "));
}

bool is_identifier(std::string_view s, bool allow_dot) {
  if (s.empty()) return false;
  return std::all_of(s.begin(), s.end(), [&](char c) {
    return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' ||
           c == '-' || (allow_dot && c == '.');
  });
}

// Text of a TOML float that always reads back as a floating-point number (contains '.' or 'e'), so
// that consumers that try integer parsing first (Ipopt options) keep it a number.
std::string float_text(double v) {
  std::string s = fmt::format("{}", v);
  if (s.find_first_of(".eE") == std::string::npos) s += ".0";
  return s;
}

std::string child(const std::string& path, std::string_view key) {
  return path.empty() ? std::string(key) : fmt::format("{}.{}", path, key);
}
std::string element(const std::string& path, std::size_t i) { return fmt::format("{}[{}]", path, i); }
std::string table_name(const std::string& path) { return fmt::format("[{}]", path); }
std::string in_table(const std::string& path) {
  return path.empty() ? std::string("at the top level") : fmt::format("in [{}]", path);
}

bool before(const toml::source_position& a, const toml::source_position& b) {
  return a.line != b.line ? a.line < b.line : a.column < b.column;
}

class Parser {
 public:
  explicit Parser(std::string source) : source_(std::move(source)) {}

  SuiteSpec parse(std::string_view text) {
    toml::table root;
    try {
      root = toml::parse(text, std::string_view(source_));
    } catch (const toml::parse_error& e) {
      fail(at(e.source().begin), syntax_message(e.description()));
    }
    check_keys(root, "",
               {"suite", "reference", "solver", "system", "terminal", "horizons", "studies", "report"});
    SuiteSpec spec;
    spec.source = source_;
    parse_suite(root, spec);
    parse_reference(root, spec);
    parse_solvers(root, spec);
    if (const toml::node* h = root.get("horizons")) spec.horizons = parse_horizons(*h, "horizons");
    parse_systems(root, spec);
    parse_terminals(root, spec);
    parse_studies(root, spec);
    parse_report(root, spec);
    check_repeated_scenarios(spec);
    return spec;
  }

 private:
  // ------------------------------------------------------------------------------------------
  // Positions and failures

  [[nodiscard]] SourceLocation at(const toml::source_position& p) const {
    return {source_, static_cast<int>(p.line), static_cast<int>(p.column)};
  }
  [[nodiscard]] SourceLocation at(const toml::node& n) const { return at(n.source().begin); }
  [[nodiscard]] SourceLocation at(const toml::key& k) const { return at(k.source().begin); }

  [[noreturn]] static void fail(const SourceLocation& where, const std::string& message) {
    throw SuiteError(where, message);
  }

  static std::string syntax_message(std::string_view description) {
    constexpr std::string_view kPrefix = "Error while";
    if (description.substr(0, kPrefix.size()) == kPrefix) {
      return fmt::format("syntax error while{}", description.substr(kPrefix.size()));
    }
    return fmt::format("syntax error: {}", description);
  }

  // The position of key `key` itself in table `t` (for unknown-key and no-such-parameter errors).
  [[nodiscard]] SourceLocation key_location(const toml::table& t, std::string_view key) const {
    for (auto&& [k, v] : t) {
      if (k.str() == key) return at(k);
    }
    return at(t);
  }

  // ------------------------------------------------------------------------------------------
  // Generic typed access

  void check_keys(const toml::table& t, const std::string& path, const Names& allowed) const {
    std::optional<std::pair<std::string, toml::source_position>> first;
    for (auto&& [k, v] : t) {
      if (std::find(allowed.begin(), allowed.end(), k.str()) != allowed.end()) continue;
      if (!first || before(k.source().begin, first->second))
        first.emplace(std::string(k.str()), k.source().begin);
    }
    if (first) {
      fail(at(first->second), fmt::format("unknown key '{}' {}{}", first->first, in_table(path),
                                          hint(first->first, allowed, "valid keys")));
    }
  }

  [[nodiscard]] const toml::node& require(const toml::table& t, const std::string& path,
                                          std::string_view key) const {
    if (const toml::node* n = t.get(key)) return *n;
    fail(at(t), fmt::format("missing required key '{}' {}", key, in_table(path)));
  }

  [[nodiscard]] const toml::table& expect_table(const toml::node& n, const std::string& path) const {
    if (const toml::table* t = n.as_table()) return *t;
    fail(at(n), fmt::format("'{}' must be a table, got {}", path, type_name(n)));
  }

  // A non-empty array.
  [[nodiscard]] const toml::array& expect_array(const toml::node& n, const std::string& path,
                                                std::string_view of_what) const {
    const toml::array* a = n.as_array();
    if (a == nullptr)
      fail(at(n), fmt::format("'{}' must be an array of {}, got {}", path, of_what, type_name(n)));
    if (a->empty()) fail(at(n), fmt::format("'{}' must not be empty", path));
    return *a;
  }

  // [[name]] entries: a non-empty array of tables.
  [[nodiscard]] const toml::array& expect_array_of_tables(const toml::node& n,
                                                          const std::string& path) const {
    if (n.is_table()) {
      fail(at(n), fmt::format("'{}' must be an array of tables: write [[{}]], not [{}]", path, path, path));
    }
    const toml::array& a = expect_array(n, path, "tables");
    for (std::size_t i = 0; i < a.size(); ++i) (void)expect_table(*a.get(i), element(path, i));
    return a;
  }

  [[nodiscard]] std::string expect_string(const toml::node& n, const std::string& path) const {
    if (const auto* s = n.as_string()) return s->get();
    fail(at(n), fmt::format("'{}' must be a string, got {}", path, type_name(n)));
  }

  [[nodiscard]] bool expect_bool(const toml::node& n, const std::string& path) const {
    if (const auto* b = n.as_boolean()) return b->get();
    fail(at(n), fmt::format("'{}' must be a boolean (true or false), got {}", path, type_name(n)));
  }

  [[nodiscard]] std::int64_t expect_integer(const toml::node& n, const std::string& path, std::int64_t lo,
                                            std::int64_t hi) const {
    const auto* i = n.as_integer();
    if (i == nullptr) fail(at(n), fmt::format("'{}' must be an integer, got {}", path, type_name(n)));
    const std::int64_t v = i->get();
    if (v < lo) fail(at(n), fmt::format("'{}' must be >= {}, got {}", path, lo, v));
    if (v > hi) fail(at(n), fmt::format("'{}' must be <= {}, got {}", path, hi, v));
    return v;
  }

  [[nodiscard]] int expect_int(const toml::node& n, const std::string& path, std::int64_t lo = -kIntMax - 1,
                               std::int64_t hi = kIntMax) const {
    return static_cast<int>(expect_integer(n, path, lo, hi));
  }

  // A finite number (integers are accepted and converted).
  [[nodiscard]] double expect_number(const toml::node& n, const std::string& path) const {
    double v = 0.0;
    if (const auto* f = n.as_floating_point()) {
      v = f->get();
    } else if (const auto* i = n.as_integer()) {
      v = static_cast<double>(i->get());
    } else {
      fail(at(n), fmt::format("'{}' must be a number, got {}", path, type_name(n)));
    }
    if (!std::isfinite(v)) fail(at(n), fmt::format("'{}' must be finite, got {}", path, v));
    return v;
  }

  [[nodiscard]] double expect_positive(const toml::node& n, const std::string& path) const {
    const double v = expect_number(n, path);
    if (!(v > 0.0)) fail(at(n), fmt::format("'{}' must be positive, got {}", path, v));
    return v;
  }

  // A string from a fixed set, with a suggestion.
  [[nodiscard]] std::string expect_choice(const toml::node& n, const std::string& path,
                                          const Names& choices) const {
    std::string s = expect_string(n, path);
    if (std::find(choices.begin(), choices.end(), s) == choices.end()) {
      fail(at(n), fmt::format("'{}' must be one of {}, got '{}'{}", path, fmt::join(choices, ", "), s,
                              closest_name(s, choices) ? hint(s, choices) : std::string()));
    }
    return s;
  }

  [[nodiscard]] std::string expect_label(const toml::node& n, const std::string& path) const {
    std::string s = expect_string(n, path);
    if (!is_identifier(s, true)) {
      fail(at(n),
           fmt::format("'{}' must be a non-empty label of the characters [A-Za-z0-9_.-], got '{}'", path, s));
    }
    return s;
  }

  // ------------------------------------------------------------------------------------------
  // [suite], [reference], [solver.NAME]

  void parse_suite(const toml::table& root, SuiteSpec& spec) const {
    const toml::node* node = root.get("suite");
    if (node == nullptr) fail(at(root), "missing required table [suite]");
    const toml::table& t = expect_table(*node, "suite");
    check_keys(t, "suite",
               {"name", "description", "steps", "convergence_tol", "warm_start", "on_failure", "seed",
                "max_scenarios", "scenario_time_limit"});
    spec.location = at(t);
    spec.max_scenarios_location = at(t);

    const toml::node& name = require(t, "suite", "name");
    spec.name = expect_string(name, "suite.name");
    if (!is_identifier(spec.name, false)) {
      fail(at(name), fmt::format("'suite.name' must match [A-Za-z0-9_-]+ (it names the output directory "
                                 "reports/<name>/), got '{}'",
                                 spec.name));
    }
    if (const auto* n = t.get("description")) spec.description = expect_string(*n, "suite.description");
    if (const auto* n = t.get("steps")) spec.closed_loop.steps = expect_int(*n, "suite.steps", 1);
    if (const auto* n = t.get("convergence_tol")) {
      spec.closed_loop.convergence_tol = expect_positive(*n, "suite.convergence_tol");
    }
    if (const auto* n = t.get("warm_start"))
      spec.closed_loop.warm_start = expect_bool(*n, "suite.warm_start");
    if (const auto* n = t.get("on_failure")) {
      spec.closed_loop.on_failure = expect_choice(*n, "suite.on_failure", {"shifted_plan", "stop"}) == "stop"
                                        ? FailurePolicy::kStop
                                        : FailurePolicy::kShiftedPlan;
    }
    if (const auto* n = t.get("seed"))
      spec.seed = static_cast<std::uint64_t>(expect_integer(*n, "suite.seed", 0, kInt64Max));
    if (const auto* n = t.get("max_scenarios")) {
      spec.max_scenarios = static_cast<std::size_t>(expect_integer(*n, "suite.max_scenarios", 1, kInt64Max));
      spec.max_scenarios_location = at(*n);
    }
    if (const auto* n = t.get("scenario_time_limit")) {
      spec.closed_loop.time_limit_s = expect_positive(*n, "suite.scenario_time_limit");
    }
    if (auto msg = spec.closed_loop.validate()) fail(at(t), *msg);
  }

  void parse_reference(const toml::table& root, SuiteSpec& spec) const {
    const toml::node* node = root.get("reference");
    if (node == nullptr) return;
    const toml::table& t = expect_table(*node, "reference");
    check_keys(t, "reference", {"horizon"});
    if (const auto* n = t.get("horizon"))
      spec.reference.horizon = expect_int(*n, "reference.horizon", 1, kMaxHorizon);
    if (auto msg = spec.reference.validate()) fail(at(t), *msg);
  }

  void parse_solvers(const toml::table& root, SuiteSpec& spec) const {
    spec.solver_profiles.push_back({"default", SolverSettings{}, at(root)});
    const toml::node* node = root.get("solver");
    if (node == nullptr) return;
    const toml::table& t = expect_table(*node, "solver");
    for (auto&& [key, value] : t) {  // sorted by name
      const std::string name(key.str());
      const std::string path = child("solver", name);
      if (!is_identifier(name, false)) {
        fail(at(key), fmt::format("solver profile name '{}' must match [A-Za-z0-9_-]+", name));
      }
      if (!value.is_table()) {
        fail(at(value),
             fmt::format("'{}' must be a table of solver settings ([solver.{}]), got {}; settings belong "
                         "in a named profile such as [solver.default]",
                         path, name, type_name(value)));
      }
      SolverProfile profile = parse_profile(*value.as_table(), name, path);
      if (name == "default") {
        spec.solver_profiles.front() = std::move(profile);
      } else {
        spec.solver_profiles.push_back(std::move(profile));
      }
    }
  }

  [[nodiscard]] SolverProfile parse_profile(const toml::table& t, const std::string& name,
                                            const std::string& path) const {
    check_keys(t, path,
               {"tol", "acceptable_tol", "max_iter", "max_cpu_time", "mu_strategy", "print_level",
                "warm_start_mu_init", "warm_start_bound_push", "reuse_structure", "min_refinement_steps",
                "mumps_scaling", "ipopt"});
    SolverProfile p{name, SolverSettings{}, at(t)};
    SolverSettings& s = p.settings;
    if (const auto* n = t.get("tol")) s.tol = expect_number(*n, child(path, "tol"));
    if (const auto* n = t.get("acceptable_tol"))
      s.acceptable_tol = expect_number(*n, child(path, "acceptable_tol"));
    if (const auto* n = t.get("max_iter")) s.max_iter = expect_int(*n, child(path, "max_iter"));
    if (const auto* n = t.get("max_cpu_time"))
      s.max_cpu_time = expect_number(*n, child(path, "max_cpu_time"));
    if (const auto* n = t.get("mu_strategy")) {
      s.mu_strategy = expect_choice(*n, child(path, "mu_strategy"), {"monotone", "adaptive"});
    }
    if (const auto* n = t.get("print_level")) s.print_level = expect_int(*n, child(path, "print_level"));
    if (const auto* n = t.get("warm_start_mu_init")) {
      s.warm_start_mu_init = expect_number(*n, child(path, "warm_start_mu_init"));
    }
    if (const auto* n = t.get("warm_start_bound_push")) {
      s.warm_start_bound_push = expect_number(*n, child(path, "warm_start_bound_push"));
    }
    if (const auto* n = t.get("reuse_structure"))
      s.reuse_structure = expect_bool(*n, child(path, "reuse_structure"));
    if (const auto* n = t.get("min_refinement_steps")) {
      s.min_refinement_steps = expect_int(*n, child(path, "min_refinement_steps"));
    }
    if (const auto* n = t.get("mumps_scaling"))
      s.mumps_scaling = expect_bool(*n, child(path, "mumps_scaling"));
    if (const auto* n = t.get("ipopt")) {
      const std::string ipath = child(path, "ipopt");
      const toml::table& ip = expect_table(*n, ipath);
      for (auto&& [key, value] : ip) {
        const std::string k(key.str());
        const std::string vpath = child(ipath, k);
        if (const auto* str = value.as_string()) {
          s.ipopt_options[k] = str->get();
        } else if (const auto* i = value.as_integer()) {
          s.ipopt_options[k] = fmt::format("{}", i->get());
        } else if (value.is_floating_point()) {
          s.ipopt_options[k] = float_text(expect_number(value, vpath));
        } else if (const auto* b = value.as_boolean()) {
          s.ipopt_options[k] = b->get() ? "yes" : "no";
        } else {
          fail(at(value),
               fmt::format("'{}' must be a string, number or boolean, got {}", vpath, type_name(value)));
        }
        if (auto problem = ipopt_option_problem(k, s.ipopt_options[k])) {
          fail(at(value), fmt::format("solver profile '{}': {}", name, *problem));
        }
      }
    }
    if (auto msg = s.validate()) {
      // SolverSettings::validate names the field first ("tol must be positive, ..."): point at it.
      const std::string field = msg->substr(0, msg->find(' '));
      const toml::node* n = t.get(field);
      fail(n != nullptr ? at(*n) : at(t), fmt::format("solver profile '{}': {}", name, *msg));
    }
    return p;
  }

  // ------------------------------------------------------------------------------------------
  // Horizons: an array of integers, or a table with exactly one of `list` and `range`.

  [[nodiscard]] std::vector<int> parse_horizons(const toml::node& node, const std::string& path) const {
    if (node.is_array()) return parse_horizon_list(node, path);
    if (!node.is_table()) {
      fail(at(node),
           fmt::format("'{}' must be an array of horizons or a table with 'list' or 'range', got {}", path,
                       type_name(node)));
    }
    const toml::table& t = *node.as_table();
    check_keys(t, path, {"list", "range"});
    const toml::node* list = t.get("list");
    const toml::node* range = t.get("range");
    if (list != nullptr && range != nullptr) {
      const toml::node* later = before(list->source().begin, range->source().begin) ? range : list;
      fail(at(*later), fmt::format("{} takes either 'list' or 'range', not both", table_name(path)));
    }
    if (list != nullptr) return parse_horizon_list(*list, child(path, "list"));
    if (range == nullptr) fail(at(t), fmt::format("missing key 'list' or 'range' in {}", table_name(path)));

    const std::string rpath = child(path, "range");
    const toml::table& r = expect_table(*range, rpath);
    check_keys(r, rpath, {"from", "to", "step"});
    const toml::node& from_node = require(r, rpath, "from");
    const toml::node& to_node = require(r, rpath, "to");
    const std::int64_t from = expect_integer(from_node, child(rpath, "from"), 1, kMaxHorizon);
    const std::int64_t to = expect_integer(to_node, child(rpath, "to"), 1, kMaxHorizon);
    if (to < from) fail(at(to_node), fmt::format("'{}.to' ({}) must be >= from ({})", rpath, to, from));
    std::int64_t step = 1;
    if (const auto* n = r.get("step")) step = expect_integer(*n, child(rpath, "step"), 1, kMaxHorizon);
    std::vector<int> out;
    for (std::int64_t h = from; h <= to; h += step) out.push_back(static_cast<int>(h));
    return out;
  }

  [[nodiscard]] std::vector<int> parse_horizon_list(const toml::node& node, const std::string& path) const {
    const toml::array& a = expect_array(node, path, "horizons (integers)");
    std::vector<int> out;
    for (std::size_t i = 0; i < a.size(); ++i) {
      const toml::node& e = *a.get(i);
      const int h = static_cast<int>(expect_integer(e, element(path, i), 1, kMaxHorizon));
      const auto dup = std::find(out.begin(), out.end(), h);
      if (dup != out.end()) {
        fail(at(e), fmt::format("'{}': horizon {} is listed twice (also at index {})", element(path, i), h,
                                dup - out.begin()));
      }
      out.push_back(h);
    }
    return out;
  }

  // ------------------------------------------------------------------------------------------
  // [[system]]

  void parse_systems(const toml::table& root, SuiteSpec& spec) const {
    const toml::node* node = root.get("system");
    if (node == nullptr) fail(at(root), "missing required [[system]] entries (at least one)");
    const toml::array& a = expect_array_of_tables(*node, "system");
    std::map<std::string, std::pair<std::size_t, SourceLocation>> labels;
    for (std::size_t i = 0; i < a.size(); ++i) {
      const std::string path = element("system", i);
      const toml::table& t = *a.get(i)->as_table();
      SystemSpec s = parse_system(t, path, spec);
      const toml::node* label_node = t.get("label");
      const SourceLocation where = label_node != nullptr ? at(*label_node) : at(*t.get("name"));
      if (auto [it, inserted] = labels.try_emplace(s.label, i, where); !inserted) {
        fail(where, fmt::format(
                        "duplicate system label '{}' (system[{}] at {} has it too){}", s.label,
                        it->second.first, it->second.second.to_string(),
                        label_node != nullptr ? "" : "; the label defaults to the name: give one a 'label'"));
      }
      spec.systems.push_back(std::move(s));
    }
  }

  [[nodiscard]] SystemSpec parse_system(const toml::table& t, const std::string& path,
                                        const SuiteSpec& spec) const {
    check_keys(t, path, {"name", "label", "params", "initial_states", "horizons"});
    SystemSpec s;
    s.location = at(t);
    const toml::node& name_node = require(t, path, "name");
    s.name = expect_string(name_node, child(path, "name"));
    const SystemInfo* info = nullptr;
    for (const auto& candidate : system_catalog()) {
      if (candidate.name == s.name) info = &candidate;
    }
    if (info == nullptr)
      fail(at(name_node), fmt::format("unknown system '{}'{}", s.name, hint(s.name, system_names())));
    s.label = s.name;
    if (const auto* n = t.get("label")) s.label = expect_label(*n, child(path, "label"));

    Names parameter_names;
    for (const auto& p : info->parameters) {
      parameter_names.push_back(p.name);
      s.resolved_params[p.name] = p.default_value;
    }
    const toml::table* params = nullptr;
    if (const auto* n = t.get("params")) {
      const std::string ppath = child(path, "params");
      params = &expect_table(*n, ppath);
      for (auto&& [key, value] : *params) {
        const std::string k(key.str());
        if (std::find(parameter_names.begin(), parameter_names.end(), k) == parameter_names.end()) {
          fail(at(key),
               fmt::format("system '{}' has no parameter '{}'{}", s.name, k, hint(k, parameter_names)));
        }
        s.params[k] = expect_number(value, child(ppath, k));
        s.resolved_params[k] = s.params[k];
      }
    }

    std::optional<Problem> problem;
    try {
      problem.emplace(make_problem(s.name, s.params));
    } catch (const Error& e) {
      fail(locate_message(e.what(), params, t, "parameter"), e.what());
    }
    s.nx = problem->nx();
    s.nu = problem->nu();

    const toml::node& states = require(t, path, "initial_states");
    s.initial_states = parse_initial_states(states, child(path, "initial_states"), *problem, spec.seed);

    if (const auto* n = t.get("horizons")) {
      s.horizons = parse_horizons(*n, child(path, "horizons"));
      s.own_horizons = true;
    } else if (!spec.horizons.empty()) {
      s.horizons = spec.horizons;
    } else {
      fail(at(t),
           fmt::format("missing key 'horizons' in {} (required when the suite has no [horizons] table)",
                       table_name(path)));
    }
    return s;
  }

  // Where a library error message points: the value of the first key of `entries` that it quotes
  // as "<word> '<key>'", else `entries` itself, else `fallback`.
  [[nodiscard]] SourceLocation locate_message(std::string_view message, const toml::table* entries,
                                              const toml::table& fallback, std::string_view word) const {
    if (entries == nullptr) return at(fallback);
    for (auto&& [key, value] : *entries) {
      if (message.find(fmt::format("{} '{}'", word, key.str())) != std::string_view::npos) return at(value);
    }
    return at(*entries);
  }

  // ------------------------------------------------------------------------------------------
  // Initial states

  [[nodiscard]] InitialStateSpec parse_initial_states(const toml::node& node, const std::string& path,
                                                      const Problem& problem, std::uint64_t base_seed) const {
    InitialStateSpec out;
    out.location = at(node);
    if (const toml::array* a = node.as_array()) {
      out.kind = InitialStateKind::kList;
      if (a->empty()) fail(at(node), fmt::format("'{}' must not be empty", path));
      std::map<std::string, std::size_t> seen;
      for (std::size_t i = 0; i < a->size(); ++i) {
        const toml::node& e = *a->get(i);
        const std::string epath = element(path, i);
        if (!e.is_array()) {
          fail(at(e), fmt::format("'{}' must be a state (an array of {} numbers; initial_states is a list of "
                                  "states such as [[0.1, 0.2]]), got {}",
                                  epath, problem.nx(), type_name(e)));
        }
        Vector x = parse_state(e, epath, problem);
        if (auto [it, inserted] = seen.try_emplace(detail::canonical_vector(x), i); !inserted) {
          fail(at(e), fmt::format("'{}' repeats {}", epath, element(path, it->second)));
        }
        out.states.push_back(std::move(x));
      }
      return out;
    }
    if (!node.is_table()) {
      fail(at(node),
           fmt::format("'{}' must be an array of states or a table with 'grid' or 'samples', got {}", path,
                       type_name(node)));
    }
    const toml::table& t = *node.as_table();
    check_keys(t, path, {"grid", "samples"});
    const toml::node* grid = t.get("grid");
    const toml::node* samples = t.get("samples");
    if (grid != nullptr && samples != nullptr) {
      const toml::node* later = before(grid->source().begin, samples->source().begin) ? samples : grid;
      fail(at(*later), fmt::format("{} takes either 'grid' or 'samples', not both", table_name(path)));
    }
    if (grid == nullptr && samples == nullptr) {
      fail(at(t), fmt::format("missing key 'grid' or 'samples' in {}", table_name(path)));
    }
    if (grid != nullptr) {
      parse_grid(*grid, child(path, "grid"), problem, out);
    } else {
      parse_samples(*samples, child(path, "samples"), problem, base_seed, out);
    }
    std::map<std::string, std::size_t> seen;
    for (std::size_t i = 0; i < out.states.size(); ++i) {
      if (auto [it, inserted] = seen.try_emplace(detail::canonical_vector(out.states[i]), i); !inserted) {
        fail(out.location, fmt::format("'{}' generates the same initial state twice (states {} and {})", path,
                                       it->second, i));
      }
    }
    return out;
  }

  // One state: nx finite numbers inside the state box.
  [[nodiscard]] Vector parse_state(const toml::node& node, const std::string& path,
                                   const Problem& problem) const {
    const int nx = problem.nx();
    const toml::array& a = expect_array(node, path, "numbers");
    if (static_cast<int>(a.size()) != nx) {
      fail(at(node), fmt::format("'{}' has {} entries, but system '{}' has {} states", path, a.size(),
                                 problem.name(), nx));
    }
    const Box& box = problem.system->state_box();
    Vector x(nx);
    for (int i = 0; i < nx; ++i) {
      const toml::node& e = *a.get(static_cast<std::size_t>(i));
      const std::string epath = element(path, static_cast<std::size_t>(i));
      x[i] = expect_number(e, epath);
      if (!(x[i] >= box.lower[i] && x[i] <= box.upper[i])) {
        fail(at(e),
             fmt::format("'{}' = {} is outside the state box X of system '{}' (component {} must lie in "
                         "[{}, {}])",
                         epath, x[i], problem.name(), i, box.lower[i], box.upper[i]));
      }
    }
    return x;
  }

  // lower and upper of a grid or samples table, lower <= upper componentwise.
  void parse_bounds(const toml::table& t, const std::string& path, const Problem& problem,
                    InitialStateSpec& out) const {
    out.lower = parse_state(require(t, path, "lower"), child(path, "lower"), problem);
    const toml::node& upper_node = require(t, path, "upper");
    out.upper = parse_state(upper_node, child(path, "upper"), problem);
    for (int i = 0; i < problem.nx(); ++i) {
      if (out.upper[i] < out.lower[i]) {
        fail(at(*upper_node.as_array()->get(static_cast<std::size_t>(i))),
             fmt::format("'{}.upper[{}]' = {} must be >= lower[{}] = {}", path, i, out.upper[i], i,
                         out.lower[i]));
      }
    }
  }

  void parse_grid(const toml::node& node, const std::string& path, const Problem& problem,
                  InitialStateSpec& out) const {
    const toml::table& t = expect_table(node, path);
    check_keys(t, path, {"lower", "upper", "points"});
    out.kind = InitialStateKind::kGrid;
    parse_bounds(t, path, problem, out);
    const toml::node& points_node = require(t, path, "points");
    const std::string ppath = child(path, "points");
    const toml::array& pts = expect_array(points_node, ppath, "integers");
    const int nx = problem.nx();
    if (static_cast<int>(pts.size()) != nx) {
      fail(at(points_node), fmt::format("'{}' has {} entries, but system '{}' has {} states", ppath,
                                        pts.size(), problem.name(), nx));
    }
    std::size_t total = 1;
    for (int i = 0; i < nx; ++i) {
      const toml::node& e = *pts.get(static_cast<std::size_t>(i));
      const std::string epath = element(ppath, static_cast<std::size_t>(i));
      const int p = expect_int(e, epath, 1, static_cast<std::int64_t>(kMaxInitialStatesPerSystem));
      if (p > 1 && out.lower[i] == out.upper[i]) {
        fail(at(e),
             fmt::format("'{}' = {} would repeat one value: lower[{}] == upper[{}] (use 1)", epath, p, i, i));
      }
      out.points.push_back(p);
      total *= static_cast<std::size_t>(p);
      if (total > kMaxInitialStatesPerSystem) {
        fail(at(points_node), fmt::format("'{}' makes more than {} grid points (the per-system limit)", ppath,
                                          kMaxInitialStatesPerSystem));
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

  void parse_samples(const toml::node& node, const std::string& path, const Problem& problem,
                     std::uint64_t base_seed, InitialStateSpec& out) const {
    const toml::table& t = expect_table(node, path);
    check_keys(t, path, {"lower", "upper", "count", "seed"});
    out.kind = InitialStateKind::kSamples;
    parse_bounds(t, path, problem, out);
    out.count = expect_int(require(t, path, "count"), child(path, "count"), 1,
                           static_cast<std::int64_t>(kMaxInitialStatesPerSystem));
    out.seed = base_seed;
    if (const auto* n = t.get("seed"))
      out.seed = static_cast<std::uint64_t>(expect_integer(*n, child(path, "seed"), 0, kInt64Max));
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

  // ------------------------------------------------------------------------------------------
  // [[terminal]]

  void parse_terminals(const toml::table& root, SuiteSpec& spec) const {
    const toml::node* node = root.get("terminal");
    if (node == nullptr) fail(at(root), "missing required [[terminal]] entries (at least one)");
    const toml::array& a = expect_array_of_tables(*node, "terminal");
    std::map<std::string, std::pair<std::size_t, SourceLocation>> labels;
    std::map<std::string, std::size_t> contents;
    for (std::size_t i = 0; i < a.size(); ++i) {
      const std::string path = element("terminal", i);
      const toml::table& t = *a.get(i)->as_table();
      TerminalSpec s = parse_terminal(t, path);
      const toml::node* label_node = t.get("label");
      const SourceLocation where = label_node != nullptr ? at(*label_node) : at(*t.get("name"));
      if (auto [it, inserted] = labels.try_emplace(s.label, i, where); !inserted) {
        fail(where, fmt::format(
                        "duplicate terminal label '{}' (terminal[{}] at {} has it too){}", s.label,
                        it->second.first, it->second.second.to_string(),
                        label_node != nullptr ? "" : "; the label defaults to the name: give one a 'label'"));
      }
      const std::string content = detail::canonical_terminal(s.name, s.resolved_options);
      if (auto [it, inserted] = contents.try_emplace(content, i); !inserted) {
        fail(s.location,
             fmt::format("{} ('{}') has the same strategy and options as terminal[{}] ('{}'): its "
                         "scenarios would repeat",
                         path, s.label, it->second, spec.terminals[it->second].label));
      }
      spec.terminals.push_back(std::move(s));
    }
  }

  [[nodiscard]] TerminalSpec parse_terminal(const toml::table& t, const std::string& path) const {
    check_keys(t, path, {"name", "label", "options", "horizons"});
    TerminalSpec s;
    s.location = at(t);
    const toml::node& name_node = require(t, path, "name");
    s.name = expect_string(name_node, child(path, "name"));
    const StrategyInfo* info = nullptr;
    for (const auto& candidate : strategy_catalog()) {
      if (candidate.name == s.name) info = &candidate;
    }
    if (info == nullptr) {
      fail(at(name_node),
           fmt::format("unknown terminal strategy '{}'{}", s.name, hint(s.name, strategy_names())));
    }
    s.label = s.name;
    if (const auto* n = t.get("label")) s.label = expect_label(*n, child(path, "label"));

    Names option_names;
    for (const auto& o : info->options) {
      option_names.push_back(o.name);
      s.resolved_options[o.name] = o.default_value;
    }
    const toml::table* options = nullptr;
    if (const auto* n = t.get("options")) {
      const std::string opath = child(path, "options");
      options = &expect_table(*n, opath);
      for (auto&& [key, value] : *options) {
        const std::string k(key.str());
        if (std::find(option_names.begin(), option_names.end(), k) == option_names.end()) {
          fail(at(key), fmt::format("strategy '{}' has no option '{}'{}", s.name, k,
                                    option_names.empty() ? std::string(" (it takes no options)")
                                                         : hint(k, option_names, "valid options")));
        }
        s.options[k] = option_text(value, child(opath, k));
        s.resolved_options[k] = s.options[k];
      }
    }
    try {
      (void)make_strategy(s.name, s.options);
    } catch (const Error& e) {
      fail(locate_message(e.what(), options, t, "option"), e.what());
    }
    if (const auto* n = t.get("horizons")) s.horizons = parse_horizons(*n, child(path, "horizons"));
    return s;
  }

  // A strategy option as text: strings as written, integers in decimal, floats in shortest round-trip
  // form (always with '.' or an exponent), booleans as 1/0, arrays of those joined by ','.
  [[nodiscard]] std::string option_text(const toml::node& node, const std::string& path) const {
    if (const auto* s = node.as_string()) return s->get();
    if (const auto* i = node.as_integer()) return fmt::format("{}", i->get());
    if (node.is_floating_point()) return float_text(expect_number(node, path));
    if (const auto* b = node.as_boolean()) return b->get() ? "1" : "0";
    if (const auto* a = node.as_array()) {
      if (a->empty()) fail(at(node), fmt::format("'{}' must not be empty", path));
      std::string out;
      for (std::size_t i = 0; i < a->size(); ++i) {
        const toml::node& e = *a->get(i);
        if (e.is_array() || e.is_table()) {
          fail(at(e), fmt::format("'{}' must be a string, number or boolean, got {}", element(path, i),
                                  type_name(e)));
        }
        if (i > 0) out += ',';
        out += option_text(e, element(path, i));
      }
      return out;
    }
    fail(at(node), fmt::format("'{}' must be a string, number, boolean or an array of those, got {}", path,
                               type_name(node)));
  }

  // ------------------------------------------------------------------------------------------
  // [studies]

  void parse_studies(const toml::table& root, SuiteSpec& spec) const {  // after systems and terminals
    const toml::node* node = root.get("studies");
    if (node == nullptr) return;
    const toml::table& t = expect_table(*node, "studies");
    check_keys(t, "studies", {"closed_loops", "min_horizon", "certificates", "solver_profiles", "curve"});
    StudiesSpec& st = spec.studies;
    if (const auto* n = t.get("closed_loops")) st.closed_loops = expect_bool(*n, "studies.closed_loops");
    if (const auto* n = t.get("certificates")) st.certificates = expect_bool(*n, "studies.certificates");
    if (const auto* n = t.get("min_horizon")) parse_min_horizon(*n, st.min_horizon);
    if (const auto* n = t.get("solver_profiles")) parse_profile_list(*n, spec);
    if (const auto* n = t.get("curve")) {
      const toml::array& a = expect_array_of_tables(*n, "studies.curve");
      std::map<std::string, std::pair<std::size_t, SourceLocation>> labels;
      for (std::size_t i = 0; i < a.size(); ++i) {
        const toml::table& ct = *a.get(i)->as_table();
        CurveSpec c = parse_curve(ct, element("studies.curve", i), spec);
        const toml::node* label_node = ct.get("label");
        const SourceLocation where = label_node != nullptr ? at(*label_node) : at(ct);
        if (auto [it, inserted] = labels.try_emplace(c.label, i, where); !inserted) {
          fail(where,
               fmt::format(
                   "duplicate curve label '{}' (studies.curve[{}] at {} has it too){}", c.label,
                   it->second.first, it->second.second.to_string(),
                   label_node != nullptr ? "" : "; the label defaults to the kind: give one a 'label'"));
        }
        st.curves.push_back(std::move(c));
      }
    }
  }

  void parse_min_horizon(const toml::node& node, MinHorizonStudy& mh) const {
    const std::string path = "studies.min_horizon";
    mh.location = at(node);
    if (const auto* b = node.as_boolean()) {
      mh.enabled = b->get();
      return;
    }
    if (!node.is_table())
      fail(at(node), fmt::format("'{}' must be a boolean or a table, got {}", path, type_name(node)));
    const toml::table& t = *node.as_table();
    check_keys(t, path, {"enabled", "n_min", "n_max"});
    mh.enabled = true;
    if (const auto* n = t.get("enabled")) mh.enabled = expect_bool(*n, child(path, "enabled"));
    if (const auto* n = t.get("n_min")) mh.n_min = expect_int(*n, child(path, "n_min"), 1, kMaxHorizon);
    if (const auto* n = t.get("n_max")) {
      mh.n_max = expect_int(*n, child(path, "n_max"), 1, kMaxHorizon);
      if (mh.n_max < mh.n_min) {
        fail(at(*n), fmt::format("'{}.n_max' ({}) must be >= n_min ({})", path, mh.n_max, mh.n_min));
      }
    } else if (mh.n_max < mh.n_min) {
      fail(at(*t.get("n_min")),
           fmt::format("'{}.n_min' ({}) must be <= n_max ({}, the default)", path, mh.n_min, mh.n_max));
    }
  }

  void parse_profile_list(const toml::node& node, SuiteSpec& spec) const {
    const std::string path = "studies.solver_profiles";
    const toml::array& a = expect_array(node, path, "solver profile names");
    Names defined;
    for (const auto& p : spec.solver_profiles) defined.push_back(p.name);
    std::vector<std::string> names;
    std::map<std::string, std::string> contents;
    for (std::size_t i = 0; i < a.size(); ++i) {
      const toml::node& e = *a.get(i);
      const std::string epath = element(path, i);
      std::string name = expect_string(e, epath);
      const SolverProfile* p = spec.find_solver_profile(name);
      if (p == nullptr) {
        fail(at(e), fmt::format("unknown solver profile '{}'{}", name, hint(name, defined, "defined")));
      }
      if (std::find(names.begin(), names.end(), name) != names.end()) {
        fail(at(e), fmt::format("'{}': solver profile '{}' is listed twice", epath, name));
      }
      if (auto [it, inserted] = contents.try_emplace(detail::canonical_solver(p->settings), name);
          !inserted) {
        fail(at(e),
             fmt::format("solver profile '{}' has the same settings as '{}': its scenarios would repeat",
                         name, it->second));
      }
      names.push_back(std::move(name));
    }
    spec.studies.solver_profiles = std::move(names);
  }

  [[nodiscard]] CurveSpec parse_curve(const toml::table& t, const std::string& path,
                                      const SuiteSpec& spec) const {
    CurveSpec c;
    c.location = at(t);
    c.kind = expect_choice(require(t, path, "kind"), child(path, "kind"),
                           {std::string(kSeedHorizonVsC), std::string(kKaHorizonVsTail)});
    const bool seed = c.kind == kSeedHorizonVsC;
    // The constants of the formula: given in the file, or all taken from a certificate.
    const Names constants = seed ? Names{"gamma", "epsilon", "vbar"} : Names{"C", "rho", "epsilon", "vbar"};
    Names keys{"kind", "label", seed ? "c" : "tail", "certificate"};
    keys.insert(keys.end(), constants.begin(), constants.end());
    if (seed) keys.emplace_back("reading");
    check_keys(t, path, keys);
    c.label = c.kind;
    if (const auto* n = t.get("label")) c.label = expect_label(*n, child(path, "label"));
    c.x = seed ? parse_c_values(require(t, path, "c"), child(path, "c"))
               : parse_tail_values(require(t, path, "tail"), child(path, "tail"));

    if (const auto* n = t.get("certificate")) {
      const std::string cpath = child(path, "certificate");
      const toml::table& ct = expect_table(*n, cpath);
      check_keys(ct, cpath, {"system", "terminal"});
      CurveCertificateSource src;
      src.system = expect_system_label(require(ct, cpath, "system"), child(cpath, "system"), spec).label;
      src.terminal =
          expect_terminal_label(require(ct, cpath, "terminal"), child(cpath, "terminal"), spec).label;
      for (const auto& k : constants) {
        if (const auto* given = t.get(k)) {
          fail(at(*given), fmt::format("'{}' comes from the certificate; give either 'certificate' or the "
                                       "constants, not both",
                                       child(path, k)));
        }
      }
      c.certificate = std::move(src);
    } else if (seed) {
      const toml::node& gamma = require(t, path, "gamma");
      c.gamma = expect_number(gamma, child(path, "gamma"));
      if (!(c.gamma > 1.0)) fail(at(gamma), fmt::format("'{}.gamma' must be > 1, got {}", path, c.gamma));
    } else {
      const toml::node& C = require(t, path, "C");
      c.C = expect_number(C, child(path, "C"));
      if (!(c.C >= 1.0)) fail(at(C), fmt::format("'{}.C' must be >= 1, got {}", path, c.C));
      const toml::node& rho = require(t, path, "rho");
      c.rho = expect_number(rho, child(path, "rho"));
      if (!(c.rho > 0.0 && c.rho < 1.0))
        fail(at(rho), fmt::format("'{}.rho' must lie in (0, 1), got {}", path, c.rho));
    }
    if (!c.certificate) {
      c.epsilon = expect_positive(require(t, path, "epsilon"), child(path, "epsilon"));
      const toml::node& vbar = require(t, path, "vbar");
      c.vbar = expect_number(vbar, child(path, "vbar"));
      if (c.vbar < 0.0) fail(at(vbar), fmt::format("'{}.vbar' must be >= 0, got {}", path, c.vbar));
    }

    if (seed) {
      std::string reading = "both";
      if (const auto* n = t.get("reading"))
        reading = expect_choice(*n, child(path, "reading"), {"A", "B", "both"});
      if (reading != "B") c.readings.push_back(horizon::Reading::kA);
      if (reading != "A") c.readings.push_back(horizon::Reading::kB);
    }

    // Evaluate a curve with given constants now, so that a point outside the formula's domain is a
    // suite error, not a failure half-way through a run.
    if (!c.certificate) {
      try {
        (void)evaluate_curve(c);
      } catch (const Error& e) {
        fail(c.location, fmt::format("'{}' cannot be evaluated: {}", path, e.what()));
      }
    }
    return c;
  }

  // Tail lengths: an array of integers >= 0, or a range table {from, to, step} of integers.
  [[nodiscard]] std::vector<double> parse_tail_values(const toml::node& node, const std::string& path) const {
    std::vector<double> out;
    if (const toml::array* a = node.as_array()) {
      if (a->empty()) fail(at(node), fmt::format("'{}' must not be empty", path));
      for (std::size_t i = 0; i < a->size(); ++i)
        out.push_back(static_cast<double>(expect_integer(*a->get(i), element(path, i), 0, kMaxHorizon)));
      return out;
    }
    if (!node.is_table()) {
      fail(at(node), fmt::format("'{}' must be an array of integers or a table {{from, to, step}}, got {}",
                                 path, type_name(node)));
    }
    const toml::table& t = *node.as_table();
    check_keys(t, path, {"from", "to", "step"});
    const std::int64_t from = expect_integer(require(t, path, "from"), child(path, "from"), 0, kMaxHorizon);
    const toml::node& to_node = require(t, path, "to");
    const std::int64_t to = expect_integer(to_node, child(path, "to"), 0, kMaxHorizon);
    if (to < from) fail(at(to_node), fmt::format("'{}.to' ({}) must be >= from ({})", path, to, from));
    std::int64_t step = 1;
    if (const auto* n = t.get("step")) step = expect_integer(*n, child(path, "step"), 1, kMaxHorizon);
    for (std::int64_t m = from; m <= to; m += step) out.push_back(static_cast<double>(m));
    return out;
  }

  // c values: an array of numbers in [0, 1), or a range table {from, to, step}.
  [[nodiscard]] std::vector<double> parse_c_values(const toml::node& node, const std::string& path) const {
    const auto check_c = [&](const toml::node& n, const std::string& p) {
      const double v = expect_number(n, p);
      if (!(v >= 0.0 && v < 1.0)) fail(at(n), fmt::format("'{}' must lie in [0, 1), got {}", p, v));
      return v;
    };
    if (const toml::array* a = node.as_array()) {
      if (a->empty()) fail(at(node), fmt::format("'{}' must not be empty", path));
      std::vector<double> out;
      for (std::size_t i = 0; i < a->size(); ++i) out.push_back(check_c(*a->get(i), element(path, i)));
      return out;
    }
    if (!node.is_table()) {
      fail(at(node), fmt::format("'{}' must be an array of numbers or a table {{from, to, step}}, got {}",
                                 path, type_name(node)));
    }
    const toml::table& t = *node.as_table();
    check_keys(t, path, {"from", "to", "step"});
    const double from = check_c(require(t, path, "from"), child(path, "from"));
    const toml::node& to_node = require(t, path, "to");
    const double to = check_c(to_node, child(path, "to"));
    if (to < from) fail(at(to_node), fmt::format("'{}.to' ({}) must be >= from ({})", path, to, from));
    const double step = expect_positive(require(t, path, "step"), child(path, "step"));
    // The tolerance makes "0.05 to 0.97 step 0.01" include 0.97 despite rounding in (to - from) / step.
    const double intervals = std::floor((to - from) / step + 1e-9);
    if (intervals + 1.0 > static_cast<double>(kMaxRangePoints)) {
      fail(at(node), fmt::format("'{}' has more than {} points", path, kMaxRangePoints));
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

  // ------------------------------------------------------------------------------------------
  // [report]

  void parse_report(const toml::table& root, SuiteSpec& spec) const {
    const toml::node* node = root.get("report");
    if (node == nullptr) return;
    const toml::table& t = expect_table(*node, "report");
    check_keys(t, "report", {"notes", "trajectories", "trajectory_files", "horizon_match"});
    if (const auto* n = t.get("trajectory_files")) {
      spec.report.all_trajectory_files =
          expect_choice(*n, "report.trajectory_files", {"all", "figures"}) == "all";
    }
    if (const auto* n = t.get("notes")) {
      spec.report.notes_path = expect_string(*n, "report.notes");
      // Relative to the suite file, so that the suite runs from any working directory.
      const std::filesystem::path file =
          std::filesystem::path(source_).parent_path() / std::filesystem::path(spec.report.notes_path);
      auto text = read_file_text(file);
      if (!text) fail(at(*n), fmt::format("'report.notes': cannot read '{}'", file.string()));
      spec.report.notes_text = std::move(*text);
    }
    if (const auto* n = t.get("horizon_match")) {
      const toml::array& a = expect_array_of_tables(*n, "report.horizon_match");
      for (std::size_t i = 0; i < a.size(); ++i) {
        spec.report.horizon_matches.push_back(
            parse_horizon_match(*a.get(i)->as_table(), element("report.horizon_match", i), spec));
      }
    }
    if (const auto* n = t.get("trajectories")) {
      const toml::array& a = expect_array_of_tables(*n, "report.trajectories");
      std::set<std::string> labels;
      for (std::size_t i = 0; i < a.size(); ++i) {
        const toml::table& ft = *a.get(i)->as_table();
        TrajectoryFigureSpec f = parse_trajectory_figure(ft, element("report.trajectories", i), spec);
        if (!labels.insert(f.label).second) {
          fail(at(*ft.get("label")), fmt::format("duplicate trajectory figure label '{}'", f.label));
        }
        spec.report.trajectories.push_back(std::move(f));
      }
    }
  }

  [[nodiscard]] HorizonMatchSpec parse_horizon_match(const toml::table& t, const std::string& path,
                                                     const SuiteSpec& spec) const {
    check_keys(t, path, {"system", "terminal", "horizon", "terminals"});
    HorizonMatchSpec m;
    m.location = at(t);
    const SystemSpec& sys = expect_system_label(require(t, path, "system"), child(path, "system"), spec);
    m.system = sys.label;
    const toml::node& term_node = require(t, path, "terminal");
    const TerminalSpec& ref = expect_terminal_label(term_node, child(path, "terminal"), spec);
    m.terminal = ref.label;
    const toml::node& h_node = require(t, path, "horizon");
    m.horizon = static_cast<int>(expect_integer(h_node, child(path, "horizon"), 1, kMaxHorizon));
    const auto& hs = ref.horizons_on(sys);
    if (std::find(hs.begin(), hs.end(), m.horizon) == hs.end()) {
      fail(at(h_node), fmt::format("terminal '{}' does not run system '{}' at horizon {}", ref.label,
                                   sys.label, m.horizon));
    }
    if (const auto* n = t.get("terminals")) {
      m.terminals = parse_terminal_labels(*n, child(path, "terminals"), spec);
    } else {
      for (const auto& term : spec.terminals) {
        if (term.label != ref.label) m.terminals.push_back(term.label);
      }
    }
    return m;
  }

  [[nodiscard]] const SystemSpec& expect_system_label(const toml::node& n, const std::string& path,
                                                      const SuiteSpec& spec) const {
    return expect_label(n, path, spec.systems, "system");
  }

  [[nodiscard]] const TerminalSpec& expect_terminal_label(const toml::node& n, const std::string& path,
                                                          const SuiteSpec& spec) const {
    return expect_label(n, path, spec.terminals, "terminal");
  }

  // The entry of `entries` (systems or terminals) whose label the string at `n` names.
  template <typename Entry>
  [[nodiscard]] const Entry& expect_label(const toml::node& n, const std::string& path,
                                          const std::vector<Entry>& entries, std::string_view kind) const {
    const std::string label = expect_string(n, path);
    Names labels;
    for (const auto& e : entries) {
      if (e.label == label) return e;
      labels.push_back(e.label);
    }
    fail(at(n), fmt::format("unknown {} label '{}'{}", kind, label, hint(label, labels)));
  }

  // A non-empty array of distinct terminal labels of the suite.
  [[nodiscard]] Names parse_terminal_labels(const toml::node& node, const std::string& path,
                                            const SuiteSpec& spec) const {
    const toml::array& a = expect_array(node, path, "terminal labels");
    Names out;
    for (std::size_t i = 0; i < a.size(); ++i) {
      const toml::node& e = *a.get(i);
      std::string label = expect_terminal_label(e, element(path, i), spec).label;
      if (std::find(out.begin(), out.end(), label) != out.end())
        fail(at(e), fmt::format("terminal '{}' is listed twice", label));
      out.push_back(std::move(label));
    }
    return out;
  }

  [[nodiscard]] TrajectoryFigureSpec parse_trajectory_figure(const toml::table& t, const std::string& path,
                                                             const SuiteSpec& spec) const {
    check_keys(t, path, {"label", "title", "system", "horizon", "x0_index", "terminals"});
    TrajectoryFigureSpec f;
    f.location = at(t);
    f.label = expect_label(require(t, path, "label"), child(path, "label"));
    if (const auto* n = t.get("title")) f.title = expect_string(*n, child(path, "title"));
    const SystemSpec* sys = &expect_system_label(require(t, path, "system"), child(path, "system"), spec);
    f.system = sys->label;
    const toml::node& h_node = require(t, path, "horizon");
    f.horizon = static_cast<int>(expect_integer(h_node, child(path, "horizon"), 1, kMaxHorizon));
    if (const auto* n = t.get("x0_index")) {
      const auto count = static_cast<std::int64_t>(sys->initial_states.states.size());
      f.x0_index = static_cast<std::size_t>(expect_integer(*n, child(path, "x0_index"), 0, count - 1));
    }
    if (const auto* n = t.get("terminals")) {
      f.terminals = parse_terminal_labels(*n, child(path, "terminals"), spec);
    } else {
      for (const auto& term : spec.terminals) f.terminals.push_back(term.label);
    }
    // Every terminal of the figure must run at this horizon, or its line would silently be missing.
    for (const auto& label : f.terminals) {
      for (const auto& term : spec.terminals) {
        if (term.label != label) continue;
        const auto& hs = term.horizons_on(*sys);
        if (std::find(hs.begin(), hs.end(), f.horizon) == hs.end()) {
          fail(at(h_node), fmt::format("terminal '{}' does not run system '{}' at horizon {}", label,
                                       f.system, f.horizon));
        }
      }
    }
    return f;
  }

  // ------------------------------------------------------------------------------------------
  // Two [[system]] entries with the same problem and parameters may share no (initial state, horizon)
  // pair: such scenarios would have the same content and id.
  void check_repeated_scenarios(const SuiteSpec& spec) const {
    for (std::size_t j = 1; j < spec.systems.size(); ++j) {
      const SystemSpec& b = spec.systems[j];
      const std::string content_b = detail::canonical_system(b.name, b.resolved_params);
      for (std::size_t i = 0; i < j; ++i) {
        const SystemSpec& a = spec.systems[i];
        if (detail::canonical_system(a.name, a.resolved_params) != content_b) continue;
        std::optional<int> common_horizon;
        for (const auto& term : spec.terminals) {
          const auto& hs_a = term.horizons_on(a);
          for (const int h : term.horizons_on(b)) {
            if (std::find(hs_a.begin(), hs_a.end(), h) != hs_a.end()) {
              common_horizon = h;
              break;
            }
          }
          if (common_horizon) break;
        }
        if (!common_horizon) continue;
        std::set<std::string> states_a;
        for (const auto& x : a.initial_states.states) states_a.insert(detail::canonical_vector(x));
        for (const auto& x : b.initial_states.states) {
          const std::string key = detail::canonical_vector(x);
          if (states_a.contains(key)) {
            fail(b.location,
                 fmt::format("system[{}] ('{}') repeats scenarios of system[{}] ('{}'): same problem "
                             "and parameters, and both have initial state [{}] and horizon {}",
                             j, b.label, i, a.label, key, *common_horizon));
          }
        }
      }
    }
  }

  std::string source_;
};

}  // namespace

SuiteSpec parse_suite_string(std::string_view text, std::string source_name) {
  return Parser(std::move(source_name)).parse(text);
}

SuiteSpec parse_suite_file(const std::string& path) {
  // An ifstream opens a directory without complaint and reads nothing from it.
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    throw SuiteError({path, 1, 1}, "cannot open the suite file: it is a directory");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw SuiteError({path, 1, 1}, "cannot open the suite file");
  std::ostringstream buffer;
  buffer << in.rdbuf();
  if (in.bad()) throw SuiteError({path, 1, 1}, "cannot read the suite file");
  return parse_suite_string(buffer.str(), path);
}

}  // namespace tcbench
