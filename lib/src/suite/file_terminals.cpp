// [[terminal]] entries read from a terminal file (`file = "..."`) instead of trained.
#include <fmt/format.h>

#include <filesystem>
#include <memory>
#include <optional>

#include "suite/sections.hpp"
#include "tcbench/io/terminal_file.hpp"
#include "tcbench/systems/catalog.hpp"

namespace tcbench::detail {
namespace {

// The file `file` names: relative to the suite file, or the output directory's copy.
std::filesystem::path file_path(const TomlReader& r, const std::string& file, std::size_t index,
                                SuiteOrigin origin) {
  const std::filesystem::path dir = std::filesystem::path(r.source()).parent_path();
  return origin == SuiteOrigin::kOutputCopy ? dir / output_copy_terminal_file(index) : dir / file;
}

// Why the file cannot serve `system`, or nothing: another system or parameters, other dimensions,
// or cost numbers the strategy's codec refuses for its problem.
std::optional<std::string> misfit(const TerminalFile& f, const SystemSpec& system) {
  try {
    const Problem problem = make_problem(system.name, system.resolved_params);
    check_terminal_file_fits(f, system.name, system.resolved_params, problem);
    (void)restore_trained_terminal(f, problem);
  } catch (const Error& e) {
    return std::string(e.what());
  }
  return std::nullopt;
}

// The file runs on every system it was trained for, and there must be one.
void check_systems(const TomlReader& r, const toml::node& at, const std::string& path, const TerminalSpec& s,
                   const SuiteSpec& spec) {
  bool runs = false;
  for (std::size_t i = 0; i < spec.systems.size(); ++i) {
    const SystemSpec& system = spec.systems[i];
    if (!s.runs_on(system)) continue;
    runs = true;
    if (const auto why = misfit(*s.file, system))
      r.fail(r.at(at), fmt::format("'{}' cannot run on system[{}] ('{}'): {}", path, i, system.label, *why));
  }
  if (runs) return;
  const SystemSpec& first = spec.systems.front();
  r.fail(r.at(at),
         fmt::format("'{}' runs on no system of the suite (a terminal file runs on the systems it was "
                     "trained for, with the same parameters); system[0] ('{}'): {}",
                     path, first.label, misfit(*s.file, first).value_or("?")));
}

}  // namespace

TerminalSpec parse_file_terminal(const TomlReader& r, const toml::table& t, const std::string& path,
                                 std::size_t index, const SuiteSpec& spec, SuiteOrigin origin) {
  if (const auto* n = t.get("options")) {
    r.fail(r.at(*n), fmt::format("'{}.options': a terminal read from a file has the options it was trained "
                                 "with (the file's strategy.options)",
                                 path));
  }
  r.check_keys(t, path, {"file", "name", "label", "horizons"});
  TerminalSpec s;
  s.location = r.at(t);
  const toml::node& file_node = *t.get("file");
  const std::string file = r.expect_string(file_node, child(path, "file"));
  try {
    s.file =
        std::make_shared<const TerminalFile>(read_terminal_file(file_path(r, file, index, origin).string()));
  } catch (const TerminalFileError& e) {
    r.fail(r.at(file_node), e.what());
  }
  s.name = s.file->strategy;
  if (const auto* n = t.get("name")) {
    if (r.expect_string(*n, child(path, "name")) != s.name)
      r.fail(r.at(*n), fmt::format("'{}.name' must be the file's strategy '{}' (or left out)", path, s.name));
  }
  s.label = s.name;
  if (const auto* n = t.get("label")) s.label = r.expect_label(*n, child(path, "label"));
  s.resolved_options = s.file->options;
  check_systems(r, file_node, child(path, "file"), s, spec);
  if (const auto* n = t.get("horizons")) s.horizons = parse_horizons(r, *n, child(path, "horizons"));
  return s;
}

}  // namespace tcbench::detail
