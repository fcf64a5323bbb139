#include "io/toml_reader.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <utility>

#include "tcbench/enum_names.hpp"
#include "tcbench/spelling.hpp"

namespace tcbench::detail {
namespace {

std::string in_table(const std::string& path) {
  return path.empty() ? std::string("at the top level") : fmt::format("in [{}]", path);
}

std::string syntax_message(std::string_view description) {
  constexpr std::string_view kPrefix = "Error while";
  if (description.substr(0, kPrefix.size()) == kPrefix) {
    return fmt::format("syntax error while{}", description.substr(kPrefix.size()));
  }
  return fmt::format("syntax error: {}", description);
}

}  // namespace

std::string type_name(const toml::node& n) {
  // In the order of toml::node_type; what messages call each kind of value.
  static constexpr EnumNames<toml::node_type, 10> kNames{
      {"nothing", "table", "array", "string", "integer", "float", "boolean", "date", "time", "date-time"}};
  static_assert(static_cast<std::size_t>(toml::node_type::date_time) == 9);
  return std::string(kNames(n.type()));
}

// " (did you mean 'x'?)" or " (valid: a, b, c)".
std::string hint(std::string_view word, const Names& candidates, std::string_view valid_word) {
  return name_hint(word, candidates, valid_word);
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

bool before(const toml::source_position& a, const toml::source_position& b) {
  return a.line != b.line ? a.line < b.line : a.column < b.column;
}

toml::table TomlReader::parse(std::string_view text) const {
  try {
    return toml::parse(text, std::string_view(source_));
  } catch (const toml::parse_error& e) {
    fail(at(e.source().begin), syntax_message(e.description()));
  }
}

SourceLocation TomlReader::at(const toml::source_position& p) const {
  return {source_, static_cast<int>(p.line), static_cast<int>(p.column)};
}

void TomlReader::fail(const SourceLocation& where, const std::string& message) {
  throw TomlError(where, message);
}

// The position of key `key` itself in table `t` (for unknown-key and no-such-parameter errors).
SourceLocation TomlReader::key_location(const toml::table& t, std::string_view key) const {
  for (auto&& [k, v] : t) {
    if (k.str() == key) return at(k);
  }
  return at(t);
}

void TomlReader::check_keys(const toml::table& t, const std::string& path, const Names& allowed) const {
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

const toml::node& TomlReader::require(const toml::table& t, const std::string& path,
                                      std::string_view key) const {
  if (const toml::node* n = t.get(key)) return *n;
  fail(at(t), fmt::format("missing required key '{}' {}", key, in_table(path)));
}

const toml::table& TomlReader::expect_table(const toml::node& n, const std::string& path) const {
  if (const toml::table* t = n.as_table()) return *t;
  fail(at(n), fmt::format("'{}' must be a table, got {}", path, type_name(n)));
}

// A non-empty array.
const toml::array& TomlReader::expect_array(const toml::node& n, const std::string& path,
                                            std::string_view of_what) const {
  const toml::array* a = n.as_array();
  if (a == nullptr)
    fail(at(n), fmt::format("'{}' must be an array of {}, got {}", path, of_what, type_name(n)));
  if (a->empty()) fail(at(n), fmt::format("'{}' must not be empty", path));
  return *a;
}

// [[name]] entries: a non-empty array of tables.
const toml::array& TomlReader::expect_array_of_tables(const toml::node& n, const std::string& path) const {
  if (n.is_table()) {
    fail(at(n), fmt::format("'{}' must be an array of tables: write [[{}]], not [{}]", path, path, path));
  }
  const toml::array& a = expect_array(n, path, "tables");
  for (std::size_t i = 0; i < a.size(); ++i) (void)expect_table(*a.get(i), element(path, i));
  return a;
}

std::string TomlReader::expect_string(const toml::node& n, const std::string& path) const {
  if (const auto* s = n.as_string()) return s->get();
  fail(at(n), fmt::format("'{}' must be a string, got {}", path, type_name(n)));
}

bool TomlReader::expect_bool(const toml::node& n, const std::string& path) const {
  if (const auto* b = n.as_boolean()) return b->get();
  fail(at(n), fmt::format("'{}' must be a boolean (true or false), got {}", path, type_name(n)));
}

std::int64_t TomlReader::expect_integer(const toml::node& n, const std::string& path, std::int64_t lo,
                                        std::int64_t hi) const {
  const auto* i = n.as_integer();
  if (i == nullptr) fail(at(n), fmt::format("'{}' must be an integer, got {}", path, type_name(n)));
  const std::int64_t v = i->get();
  if (v < lo) fail(at(n), fmt::format("'{}' must be >= {}, got {}", path, lo, v));
  if (v > hi) fail(at(n), fmt::format("'{}' must be <= {}, got {}", path, hi, v));
  return v;
}

int TomlReader::expect_int(const toml::node& n, const std::string& path, std::int64_t lo,
                           std::int64_t hi) const {
  return static_cast<int>(expect_integer(n, path, lo, hi));
}

// A finite number (integers are accepted and converted).
double TomlReader::expect_number(const toml::node& n, const std::string& path) const {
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

double TomlReader::expect_positive(const toml::node& n, const std::string& path) const {
  const double v = expect_number(n, path);
  if (!(v > 0.0)) fail(at(n), fmt::format("'{}' must be positive, got {}", path, v));
  return v;
}

// A string from a fixed set, with a suggestion.
std::string TomlReader::expect_choice(const toml::node& n, const std::string& path,
                                      const Names& choices) const {
  std::string s = expect_string(n, path);
  if (std::find(choices.begin(), choices.end(), s) == choices.end()) {
    fail(at(n), fmt::format("'{}' must be one of {}, got '{}'{}", path, fmt::join(choices, ", "), s,
                            closest_name(s, choices) ? hint(s, choices) : std::string()));
  }
  return s;
}

std::string TomlReader::expect_label(const toml::node& n, const std::string& path) const {
  std::string s = expect_string(n, path);
  if (!is_identifier(s, true)) {
    fail(at(n),
         fmt::format("'{}' must be a non-empty label of the characters [A-Za-z0-9_.-], got '{}'", path, s));
  }
  return s;
}

std::pair<std::string_view, const toml::node*> TomlReader::expect_one_of(const toml::table& t,
                                                                         const std::string& path,
                                                                         std::string_view a,
                                                                         std::string_view b) const {
  const toml::node* na = t.get(a);
  const toml::node* nb = t.get(b);
  if (na != nullptr && nb != nullptr) {
    const toml::node* later = before(na->source().begin, nb->source().begin) ? nb : na;
    fail(at(*later), fmt::format("{} takes either '{}' or '{}', not both", table_name(path), a, b));
  }
  if (na == nullptr && nb == nullptr)
    fail(at(t), fmt::format("missing key '{}' or '{}' in {}", a, b, table_name(path)));
  return na != nullptr ? std::make_pair(a, na) : std::make_pair(b, nb);
}

std::pair<std::string_view, const toml::node*> TomlReader::expect_table_of_one(const toml::node& n,
                                                                               const std::string& path,
                                                                               std::string_view of_what,
                                                                               std::string_view a,
                                                                               std::string_view b) const {
  if (!n.is_table()) {
    fail(at(n), fmt::format("'{}' must be an array of {} or a table with '{}' or '{}', got {}", path, of_what,
                            a, b, type_name(n)));
  }
  const toml::table& t = *n.as_table();
  check_keys(t, path, {std::string(a), std::string(b)});
  return expect_one_of(t, path, a, b);
}

const toml::table& TomlReader::expect_range_table(const toml::node& n, const std::string& path,
                                                  std::string_view of_what) const {
  if (!n.is_table()) {
    fail(at(n), fmt::format("'{}' must be an array of {} or a table {{from, to, step}}, got {}", path,
                            of_what, type_name(n)));
  }
  const toml::table& t = *n.as_table();
  check_keys(t, path, {"from", "to", "step"});
  return t;
}

}  // namespace tcbench::detail
