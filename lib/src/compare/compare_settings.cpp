#include "compare/compare_settings.hpp"

#include <cmath>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "io/toml_reader.hpp"
#include "tcbench/error.hpp"
#include "tcbench/io/file_text.hpp"
#include "tcbench/io/toml_error.hpp"

namespace tcbench {
namespace {

// compare.toml through the typed TOML reader the suites use: the same positions and messages.
class SettingsParser {
 public:
  explicit SettingsParser(std::string source) : r_(std::move(source)) {}

  CompareSettings parse(const std::string& text, CompareSettings s) const {
    const toml::table root = r_.parse(text);
    r_.check_keys(root, "", {"threshold", "alpha", "metric", "results", "override"});
    if (const toml::node* n = root.get("threshold")) s.defaults.threshold = threshold(*n, "threshold");
    if (const toml::node* n = root.get("alpha")) s.defaults.alpha = alpha(*n, "alpha");
    if (const toml::node* n = root.get("metric")) {
      const std::string metric = r_.expect_string(*n, "metric");
      try {
        s.metric = parse_time_metric(metric);
      } catch (const Error& e) {
        r_.fail(r_.at(*n), e.what());
      }
    }
    if (const toml::node* n = root.get("results")) parse_results(r_.expect_table(*n, "results"), s);
    if (const toml::node* n = root.get("override")) {
      const toml::array& list = r_.expect_array_of_tables(*n, "override");
      for (std::size_t i = 0; i < list.size(); ++i) {
        s.overrides.push_back(parse_override(*list.get(i)->as_table(), detail::element("override", i)));
      }
    }
    return s;
  }

 private:
  void parse_results(const toml::table& t, CompareSettings& s) const {
    r_.check_keys(t, "results", {"rtol", "atol", "gate_timings"});
    if (const toml::node* v = t.get("rtol")) s.rtol = tolerance(*v, "results.rtol");
    if (const toml::node* v = t.get("atol")) s.atol = tolerance(*v, "results.atol");
    if (const toml::node* v = t.get("gate_timings"))
      s.gate_timings = r_.expect_bool(*v, "results.gate_timings");
  }

  [[nodiscard]] GateOverride parse_override(const toml::table& t, const std::string& path) const {
    r_.check_keys(t, path, {"pattern", "threshold", "alpha"});
    GateOverride o;
    const toml::node& pattern = r_.require(t, path, "pattern");
    o.pattern = r_.expect_string(pattern, detail::child(path, "pattern"));
    if (o.pattern.empty()) r_.fail(r_.at(pattern), fmt::format("'{}.pattern' must not be empty", path));
    if (const toml::node* v = t.get("threshold")) o.threshold = threshold(*v, path + ".threshold");
    if (const toml::node* v = t.get("alpha")) o.alpha = alpha(*v, path + ".alpha");
    if (!o.threshold && !o.alpha)
      r_.fail(r_.at(t), fmt::format("'{}' sets neither 'threshold' nor 'alpha'", path));
    return o;
  }

  [[nodiscard]] double threshold(const toml::node& n, const std::string& name) const {
    const double v = r_.expect_number(n, name);
    if (v < 0.0 || v >= 10.0) {
      r_.fail(r_.at(n),
              fmt::format("'{}' = {} must lie in [0, 10) (a relative slowdown, 0.05 = 5%)", name, v));
    }
    return v;
  }
  [[nodiscard]] double alpha(const toml::node& n, const std::string& name) const {
    const double v = r_.expect_number(n, name);
    if (!(v > 0.0 && v < 1.0)) r_.fail(r_.at(n), fmt::format("'{}' = {} must lie in (0, 1)", name, v));
    return v;
  }
  [[nodiscard]] double tolerance(const toml::node& n, const std::string& name) const {
    const double v = r_.expect_number(n, name);
    if (v < 0.0) r_.fail(r_.at(n), fmt::format("'{}' = {} must not be negative", name, v));
    return v;
  }

  detail::TomlReader r_;
};

}  // namespace

bool glob_match(const std::string& pattern, const std::string& name) {
  // Iterative matcher with one backtrack point for the last '*': linear in practice, no recursion.
  std::size_t p = 0, n = 0, star = std::string::npos, resume = 0;
  while (n < name.size()) {
    if (p < pattern.size() && (pattern[p] == '?' || pattern[p] == name[n])) {
      ++p;
      ++n;
    } else if (p < pattern.size() && pattern[p] == '*') {
      star = p++;
      resume = n;
    } else if (star != std::string::npos) {
      p = star + 1;
      n = ++resume;
    } else {
      return false;
    }
  }
  while (p < pattern.size() && pattern[p] == '*') ++p;
  return p == pattern.size();
}

GateRule CompareSettings::rule_for(const std::string& name) const {
  GateRule rule = defaults;
  for (const GateOverride& o : overrides) {
    if (!glob_match(o.pattern, name)) continue;
    if (o.threshold) rule.threshold = *o.threshold;
    if (o.alpha) rule.alpha = *o.alpha;
    break;
  }
  return rule;
}

CompareSettings parse_compare_settings(const std::string& text, const std::string& source_name,
                                       CompareSettings base) {
  return SettingsParser(source_name).parse(text, std::move(base));
}

CompareSettings read_compare_settings(const std::string& path, CompareSettings base) {
  const auto text = read_file_text(path);
  if (!text) throw TomlError(SourceLocation{path, 1, 1}, "cannot read file");
  return parse_compare_settings(*text, path, std::move(base));
}

}  // namespace tcbench
