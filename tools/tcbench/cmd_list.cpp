// tcbench list: the registered systems (with parameters) and terminal strategies (with options).
#include <fmt/format.h>

#include "cli_common.hpp"
#include "tcbench/systems/catalog.hpp"

namespace tcbench::cli {
namespace {

// A declared version enters scenario ids (suite/scenario.hpp), so it is shown; the built-ins have none.
std::string version_note(const std::string& version) {
  return version.empty() ? std::string() : fmt::format(" [version {}]", version);
}

}  // namespace

Runner add_list_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("list", "List the systems and terminal-cost strategies");
  (void)cmd;
  return [] {
    fmt::print("systems:\n");
    for (const auto& s : system_catalog()) {
      fmt::print("  {:<18} {}{}\n", s.name, s.description, version_note(s.version));
      for (const auto& p : s.parameters)
        fmt::print("  {:<18}   {}={} ({})\n", "", p.name, p.default_value, p.meaning);
    }
    fmt::print("terminal strategies:\n");
    for (const auto& s : strategy_catalog()) {
      fmt::print("  {:<18} {}{}\n", s.name, s.description, version_note(s.version));
      for (const auto& o : s.options)
        fmt::print("  {:<18}   {}={} ({})\n", "", o.name, o.default_value, o.meaning);
    }
    return kExitOk;
  };
}

}  // namespace tcbench::cli
