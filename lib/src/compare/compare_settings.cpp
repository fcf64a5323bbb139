#include "tcbench/compare/compare_settings.hpp"

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <toml++/toml.h>

#include "tcbench/error.hpp"
#include "tcbench/file_text.hpp"
#include "tcbench/sweep/suite.hpp"

namespace tcbench {
namespace {

class SettingsParser {
 public:
  explicit SettingsParser(std::string source) : source_(std::move(source)) {}

  CompareSettings parse(const std::string& text, CompareSettings s) {
    toml::table root;
    try {
      root = toml::parse(text, std::string_view(source_));
    } catch (const toml::parse_error& e) {
      throw SuiteError(at(e.source().begin), fmt::format("syntax error: {}", e.description()));
    }
    check_keys(root, "", {"threshold", "alpha", "metric", "results", "override"});
    if (const toml::node* n = root.get("threshold")) s.defaults.threshold = threshold(*n, "threshold");
    if (const toml::node* n = root.get("alpha")) s.defaults.alpha = alpha(*n, "alpha");
    if (const toml::node* n = root.get("metric")) {
      const auto text_value = n->value<std::string>();
      if (!n->is_string() || !text_value) throw SuiteError(at(*n), "'metric' must be a string");
      try {
        s.metric = parse_time_metric(*text_value);
      } catch (const Error& e) {
        throw SuiteError(at(*n), e.what());
      }
    }
    if (const toml::node* n = root.get("results")) {
      const toml::table* t = n->as_table();
      if (t == nullptr) throw SuiteError(at(*n), "'results' must be a table");
      check_keys(*t, "results.", {"rtol", "atol", "gate_timings"});
      if (const toml::node* v = t->get("rtol")) s.rtol = tolerance(*v, "results.rtol");
      if (const toml::node* v = t->get("atol")) s.atol = tolerance(*v, "results.atol");
      if (const toml::node* v = t->get("gate_timings")) {
        if (!v->is_boolean()) throw SuiteError(at(*v), "'results.gate_timings' must be true or false");
        s.gate_timings = v->value<bool>().value_or(true);
      }
    }
    if (const toml::node* n = root.get("override")) {
      const toml::array* list = n->as_array();
      if (list == nullptr || !list->is_array_of_tables()) {
        throw SuiteError(at(*n), "'override' must be an array of tables ([[override]])");
      }
      for (std::size_t i = 0; i < list->size(); ++i) {
        const toml::table& t = *list->get(i)->as_table();
        const std::string path = fmt::format("override[{}]", i);
        check_keys(t, path + ".", {"pattern", "threshold", "alpha"});
        GateOverride o;
        const toml::node* pattern = t.get("pattern");
        if (pattern == nullptr) throw SuiteError(at(t), fmt::format("'{}' has no 'pattern'", path));
        const auto pattern_text = pattern->value<std::string>();
        if (!pattern->is_string() || !pattern_text || pattern_text->empty()) {
          throw SuiteError(at(*pattern), fmt::format("'{}.pattern' must be a non-empty string", path));
        }
        o.pattern = *pattern_text;
        if (const toml::node* v = t.get("threshold")) o.threshold = threshold(*v, path + ".threshold");
        if (const toml::node* v = t.get("alpha")) o.alpha = alpha(*v, path + ".alpha");
        if (!o.threshold && !o.alpha) {
          throw SuiteError(at(t), fmt::format("'{}' sets neither 'threshold' nor 'alpha'", path));
        }
        s.overrides.push_back(std::move(o));
      }
    }
    return s;
  }

 private:
  [[nodiscard]] SourceLocation at(const toml::source_position& p) const {
    return {source_, static_cast<int>(p.line), static_cast<int>(p.column)};
  }
  [[nodiscard]] SourceLocation at(const toml::node& n) const { return at(n.source().begin); }

  void check_keys(const toml::table& t, const std::string& prefix,
                  const std::set<std::string>& allowed) const {
    for (auto&& [key, value] : t) {
      if (allowed.count(std::string(key.str())) == 0) {
        throw SuiteError(at(key.source().begin), fmt::format("unknown key '{}{}' (valid keys: {})", prefix,
                                                             key.str(), fmt::join(allowed, ", ")));
      }
    }
  }

  [[nodiscard]] double number(const toml::node& n, const std::string& name) const {
    if (!n.is_number()) throw SuiteError(at(n), fmt::format("'{}' must be a number", name));
    const double v = n.value<double>().value_or(std::nan(""));
    if (!std::isfinite(v)) throw SuiteError(at(n), fmt::format("'{}' must be finite", name));
    return v;
  }
  [[nodiscard]] double threshold(const toml::node& n, const std::string& name) const {
    const double v = number(n, name);
    if (v < 0.0 || v >= 10.0) {
      throw SuiteError(
          at(n), fmt::format("'{}' = {} must lie in [0, 10) (a relative slowdown, 0.05 = 5%)", name, v));
    }
    return v;
  }
  [[nodiscard]] double alpha(const toml::node& n, const std::string& name) const {
    const double v = number(n, name);
    if (!(v > 0.0 && v < 1.0)) throw SuiteError(at(n), fmt::format("'{}' = {} must lie in (0, 1)", name, v));
    return v;
  }
  [[nodiscard]] double tolerance(const toml::node& n, const std::string& name) const {
    const double v = number(n, name);
    if (v < 0.0) throw SuiteError(at(n), fmt::format("'{}' = {} must not be negative", name, v));
    return v;
  }

  std::string source_;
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
  if (!text) throw SuiteError(SourceLocation{path, 1, 1}, "cannot read file");
  return parse_compare_settings(*text, path, std::move(base));
}

}  // namespace tcbench
