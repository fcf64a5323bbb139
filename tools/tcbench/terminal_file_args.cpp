#include "terminal_file_args.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <filesystem>

#include "tcbench/io/file_text.hpp"

namespace tcbench::cli {

namespace fs = std::filesystem;

void take_terminal_from_file(ProblemArgs& args, const std::string& path) {
  if (!args.terminal.empty() || !args.strategy_options.empty())
    throw UsageError("--terminal-file gives the strategy and its options: drop --terminal and --set");
  const TerminalFile file = read_terminal_file(path);
  args.terminal = file.strategy;
  for (const auto& [key, value] : file.options) args.strategy_options.push_back(key + "=" + value);
  if (args.system.empty()) args.system = file.system;
  // The parameters it was trained with, under any --param given: load_terminal_file then checks that
  // they agree. Another --system gets none of them (that check names the system instead).
  if (args.system != file.system) return;
  const ParameterOverrides given = args.overrides();
  for (const auto& [name, value] : file.parameters) {
    // fmt's shortest text reads back to the same double: the check compares bit for bit.
    if (!given.contains(name)) args.system_parameters.push_back(fmt::format("{}={}", name, value));
  }
}

TrainedTerminal load_terminal_file(const ProblemArgs& args, const std::string& path, const Problem& problem) {
  const TerminalFile file = read_terminal_file(path);
  check_terminal_file_fits(file, args.system, resolve_parameters(args.system, args.overrides()), problem);
  return restore_trained_terminal(file, problem);
}

void check_writable(const std::string& path, const std::string& flag) {
  const fs::path dir = fs::path(path).parent_path().empty() ? fs::path(".") : fs::path(path).parent_path();
  if (!fs::is_directory(dir)) throw UsageError(fmt::format("{}: no directory {}", flag, dir.string()));
  if (access(dir.c_str(), W_OK) != 0)
    throw UsageError(fmt::format("{}: cannot write into directory {}", flag, dir.string()));
}

void check_can_save(const ProblemArgs& args, const std::string& path) {
  if (!cost_codec(args.terminal)) {
    throw UsageError(
        fmt::format("--save: strategy '{}' registers no cost codec, so its trained costs cannot be saved",
                    args.terminal));
  }
  check_writable(path, "--save");
}

void save_terminal_file(const ProblemArgs& args, const std::string& path, const TrainedTerminal& trained,
                        const Problem& problem) {
  write_file_text(path,
                  terminal_file_text(trained, args.system, resolve_parameters(args.system, args.overrides()),
                                     problem, resolve_strategy_options(args.terminal, args.options())));
}

}  // namespace tcbench::cli
