// [[terminal]] entries.
#include "suite/sections.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <map>

#include "suite/canonical.hpp"
#include "tcbench/terminal/strategy.hpp"

namespace tcbench::detail {
namespace {

// A strategy option as text: strings as written, integers in decimal, floats in shortest round-trip
// form (always with '.' or an exponent), booleans as 1/0, arrays of those joined by ','.
[[nodiscard]] std::string option_text(const TomlReader& r, const toml::node& node, const std::string& path) {
  if (const auto* s = node.as_string()) return s->get();
  if (const auto* i = node.as_integer()) return fmt::format("{}", i->get());
  if (node.is_floating_point()) return float_text(r.expect_number(node, path));
  if (const auto* b = node.as_boolean()) return b->get() ? "1" : "0";
  if (const auto* a = node.as_array()) {
    if (a->empty()) r.fail(r.at(node), fmt::format("'{}' must not be empty", path));
    std::string out;
    for (std::size_t i = 0; i < a->size(); ++i) {
      const toml::node& e = *a->get(i);
      if (e.is_array() || e.is_table()) {
        r.fail(r.at(e), fmt::format("'{}' must be a string, number or boolean, got {}", element(path, i),
                                    type_name(e)));
      }
      if (i > 0) out += ',';
      out += option_text(r, e, element(path, i));
    }
    return out;
  }
  r.fail(r.at(node), fmt::format("'{}' must be a string, number, boolean or an array of those, got {}", path,
                                 type_name(node)));
}

[[nodiscard]] TerminalSpec parse_terminal(const TomlReader& r, const toml::table& t,
                                          const std::string& path) {
  r.check_keys(t, path, {"name", "label", "options", "horizons", "file"});
  TerminalSpec s;
  read_entry_head(r, t, path, strategy_names(), "terminal strategy", s);
  const auto catalog = strategy_catalog();
  const auto info =
      std::find_if(catalog.begin(), catalog.end(), [&](const StrategyInfo& i) { return i.name == s.name; });
  DeclaredKeys keys{
      fmt::format("strategy '{}'", s.name), "option", {}, "valid options", " (it takes no options)"};
  for (const auto& o : info->options) {
    keys.declared.push_back(o.name);
    s.resolved_options[o.name] = o.default_value;
  }
  const toml::table* options =
      keys.read(r, t, path, "options", s.options, s.resolved_options,
                [&](const toml::node& n, const std::string& p) { return option_text(r, n, p); });
  try {
    (void)make_strategy(s.name, s.options);
  } catch (const Error& e) {
    r.fail(locate_message(r, e.what(), options, t, "option"), e.what());
  }
  if (const auto* n = t.get("horizons")) s.horizons = parse_horizons(r, *n, child(path, "horizons"));
  return s;
}

}  // namespace

void parse_terminals(const TomlReader& r, const toml::table& root, SuiteSpec& spec, SuiteOrigin origin) {
  // Two terminals of the same content would repeat each other's scenarios.
  std::map<std::string, std::pair<std::size_t, std::string>> contents;  // content -> (index, label)
  const auto unique_content = [&](const TerminalSpec& s, const std::string& path) {
    const auto [it, inserted] = contents.try_emplace(
        detail::canonical_terminal(s.name, s.resolved_options, s.file.get()), contents.size(), s.label);
    if (inserted) return;
    r.fail(s.location, fmt::format("{} ('{}') has the same strategy and options as terminal[{}] ('{}'): its "
                                   "scenarios would repeat",
                                   path, s.label, it->second.first, it->second.second));
  };
  std::size_t index = 0;
  spec.terminals = parse_labeled<TerminalSpec>(
      r, required_entries(r, root, "terminal"), "terminal", "name",
      [&](const toml::table& t, const std::string& path) {
        const std::size_t i = index++;
        return t.contains("file") ? parse_file_terminal(r, t, path, i, spec, origin)
                                  : parse_terminal(r, t, path);
      },
      unique_content);
}

}  // namespace tcbench::detail
