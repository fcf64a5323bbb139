#pragma once
// The suite parser, one function per part of the file (docs/suite-format.md); suite.cpp calls them
// in this order, each after the parts it refers to. Each reads with positions from the TomlReader
// and throws SuiteError at the first mistake. Private to the library.

#include <fmt/format.h>
#include <map>

#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "io/toml_reader.hpp"
#include "tcbench/problem.hpp"
#include "tcbench/suite/suite.hpp"

namespace tcbench::detail {

/// The largest horizon (and tail length) a suite may name.
inline constexpr std::int64_t kMaxHorizon = 1'000'000;

/// [suite] (required), [reference] and [solver.NAME] profiles ("default" always exists).
void parse_suite_table(const TomlReader& r, const toml::table& root, SuiteSpec& spec);
void parse_reference_table(const TomlReader& r, const toml::table& root, SuiteSpec& spec);
void parse_solver_profiles(const TomlReader& r, const toml::table& root, SuiteSpec& spec);

/// A horizon list: an array of distinct integers, or a table with exactly one of `list` and `range`.
std::vector<int> parse_horizons(const TomlReader& r, const toml::node& node, const std::string& path);

/// [[system]] entries, each with its parameters, initial states and horizons.
void parse_systems(const TomlReader& r, const toml::table& root, SuiteSpec& spec);
/// A system's initial_states: a list of states, a `grid` or seeded `samples`, each inside X.
InitialStateSpec parse_initial_states(const TomlReader& r, const toml::node& node, const std::string& path,
                                      const Problem& problem, std::uint64_t base_seed);

/// [[terminal]] entries, each with its strategy options (the strategy is created to check them), or
/// read from a terminal file; after the systems.
void parse_terminals(const TomlReader& r, const toml::table& root, SuiteSpec& spec, SuiteOrigin origin);
/// A [[terminal]] entry with `file`, the `index`-th: the file read (for an output copy, its copy)
/// and checked against every system it runs on.
TerminalSpec parse_file_terminal(const TomlReader& r, const toml::table& t, const std::string& path,
                                 std::size_t index, const SuiteSpec& spec, SuiteOrigin origin);

/// [studies] with its [[studies.curve]] entries; after systems and terminals.
void parse_studies(const TomlReader& r, const toml::table& root, SuiteSpec& spec);

/// [report]: notes, figures, horizon matches; after systems and terminals. For an output copy the
/// notes are read from notes.md next to the file (the sweep copied them there).
void parse_report_table(const TomlReader& r, const toml::table& root, SuiteSpec& spec, SuiteOrigin origin);

/// Where a library error message points: the value of the first key of `entries` that it quotes as
/// "<word> '<key>'", else `entries` itself, else `fallback`.
SourceLocation locate_message(const TomlReader& r, std::string_view message, const toml::table* entries,
                              const toml::table& fallback, std::string_view word);

/// The entries of [[key]] at the top level: required, a non-empty array of tables.
const toml::array& required_entries(const TomlReader& r, const toml::table& root, std::string_view key);

/// The labels of one kind of entry ([[system]], [[terminal]], [[studies.curve]]), each unique. A
/// label defaults to another key of its entry (`default_key`), which the duplicate message says.
class UniqueLabels {
 public:
  UniqueLabels(std::string path, std::string default_key)
      : path_(std::move(path)), default_key_(std::move(default_key)) {}
  /// Records the label of entry `index` (table `entry`); a label seen before fails at this one.
  void add(const TomlReader& r, const std::string& label, std::size_t index, const toml::table& entry);

 private:
  std::string path_;
  std::string default_key_;
  std::map<std::string, std::pair<std::size_t, SourceLocation>> seen_;
};

/// The values of a table of named settings (a system's params, a strategy's options): every key
/// must be one of `declared`, else the message "OWNER has no WHAT 'key'" with a suggestion.
struct DeclaredKeys {
  std::string owner;  ///< e.g. "system 'orbital'"
  std::string what;   ///< "parameter" or "option"
  Names declared;
  std::string valid_word;          ///< "valid: a, b" or "valid options: a, b" when nothing is close
  std::string none_declared_hint;  ///< said instead of a suggestion when nothing is declared
  void check(const TomlReader& r, const toml::key& key) const;

  /// Reads the table t[key], if given, into `written` and over the defaults in `resolved`, each value
  /// by `convert(node, path)`; returns the table, or nullptr.
  template <class Map, class Convert>
  const toml::table* read(const TomlReader& r, const toml::table& t, const std::string& path,
                          std::string_view key, Map& written, Map& resolved, const Convert& convert) const {
    const toml::node* n = t.get(key);
    if (n == nullptr) return nullptr;
    const std::string table_path = child(path, key);
    const toml::table& table = r.expect_table(*n, table_path);
    for (auto&& [k, value] : table) {
      check(r, k);
      const std::string name(k.str());
      written[name] = convert(value, child(table_path, name));
      resolved[name] = written[name];
    }
    return &table;
  }
};

/// The name (one of `known`, else "unknown KIND 'x'" with a suggestion), the label (the name unless
/// given) and the position of a [[system]] or [[terminal]] entry.
void read_entry_head(const TomlReader& r, const toml::table& t, const std::string& path, const Names& known,
                     std::string_view kind, SuiteEntry& entry);

/// `from` and `to` of a range table, each read by `read(node, path)`, with to >= from.
template <class T, class Read>
std::pair<T, T> range_ends(const TomlReader& r, const toml::table& t, const std::string& path,
                           const Read& read) {
  const T from = read(r.require(t, path, "from"), child(path, "from"));
  const toml::node& to_node = r.require(t, path, "to");
  const T to = read(to_node, child(path, "to"));
  if (to < from) r.fail(r.at(to_node), fmt::format("'{}.to' ({}) must be >= from ({})", path, to, from));
  return {from, to};
}

/// The entries of an array of tables, each parsed by `parse(table, path)` into something with a
/// `label`, the labels unique (UniqueLabels with `default_key`); `then(entry, path)` checks each one
/// further once its label is known to be new, so that the first mistake in the file is reported.
template <class Entry, class Parse, class Then>
std::vector<Entry> parse_labeled(const TomlReader& r, const toml::array& a, const std::string& path,
                                 const std::string& default_key, const Parse& parse, const Then& then) {
  UniqueLabels labels(path, default_key);
  std::vector<Entry> out;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const toml::table& t = *a.get(i)->as_table();
    const std::string entry_path = element(path, i);
    Entry e = parse(t, entry_path);
    labels.add(r, e.label, i, t);
    then(e, entry_path);
    out.push_back(std::move(e));
  }
  return out;
}

template <class Entry, class Parse>
std::vector<Entry> parse_labeled(const TomlReader& r, const toml::array& a, const std::string& path,
                                 const std::string& default_key, const Parse& parse) {
  return parse_labeled<Entry>(r, a, path, default_key, parse, [](const Entry&, const std::string&) {});
}

/// The system or terminal whose label the string at `n` names.
const SystemSpec& expect_system_label(const TomlReader& r, const toml::node& n, const std::string& path,
                                      const SuiteSpec& spec);
const TerminalSpec& expect_terminal_label(const TomlReader& r, const toml::node& n, const std::string& path,
                                          const SuiteSpec& spec);

}  // namespace tcbench::detail
