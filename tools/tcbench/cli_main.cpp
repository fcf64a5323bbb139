// tcbench::main (tcbench/cli/main.hpp): the command line of tcbench, which benchmarks terminal-cost
// strategies for nonlinear MPC. One file per verb; this file only dispatches and turns errors into exit
// codes (0 ok, 1 failure, including a file that cannot be written, 2 usage or input error); every error is
// printed as one line.
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <string>

#include "cli_common.hpp"
#include "one_line.hpp"
#include "tcbench/allocation_settings.hpp"
#include "tcbench/cli/main.hpp"
#include "tcbench/error.hpp"
#include "tcbench/io/io_error.hpp"
#include "tcbench/program.hpp"
#include "tcbench/spelling.hpp"
#include "tcbench/sweep/worker.hpp"
#include "tcbench/version.hpp"

namespace {

// CLI11's message, except for a first word that is no verb, where CLI11 would only say that a
// subcommand is required.
std::string parse_error_message(const CLI::ParseError& e, int argc, char** argv,
                                const std::vector<std::pair<std::string, tcbench::cli::Runner>>& verbs) {
  std::vector<std::string> names;
  for (const auto& verb : verbs) names.push_back(verb.first);
  if (argc > 1 && argv[1][0] != '-' && std::find(names.begin(), names.end(), argv[1]) == names.end()) {
    const std::string word = tcbench::one_line(argv[1]);
    if (auto best = tcbench::closest_name(word, names)) {
      return fmt::format("unknown command '{}' (did you mean '{}'?)", word, *best);
    }
    return fmt::format("unknown command '{}' (commands: {})", word, fmt::join(names, ", "));
  }
  return tcbench::one_line(e.what());
}

// Runs `f` and turns what it throws into the exit code and the one line on stderr.
template <class F>
int reporting_errors(const F& f) {
  using namespace tcbench::cli;
  try {
    return f();
  } catch (const UsageError& e) {
    fmt::print(stderr, "{}: {}\n", program_name(), tcbench::one_line(e.what()));
    return kExitUsage;
  } catch (const tcbench::IoError& e) {  // the machine's fault, not the input's
    fmt::print(stderr, "{}: {}\n", program_name(), tcbench::one_line(e.what()));
    return kExitFailure;
  } catch (const tcbench::Error& e) {
    fmt::print(stderr, "{}: {}\n", program_name(), tcbench::one_line(e.what()));
    return kExitUsage;
  } catch (const std::exception& e) {
    fmt::print(stderr, "{}: internal error: {}\n", program_name(), tcbench::one_line(e.what()));
    return kExitFailure;
  }
}

// "tcbench 0.1.0" for the stock program; a program that declared itself (tcbench/program.hpp) adds
// the tcbench it is built on: "my-tcbench 1.2 (tcbench 0.1.0)".
std::string version_text() {
  const tcbench::ProgramInfo program = tcbench::program_info();
  const std::string library = "tcbench " + std::string(tcbench::kVersion);
  if (program == tcbench::ProgramInfo{"tcbench", std::string(tcbench::kVersion)}) return library;
  return fmt::format("{} {} ({})", program.name, program.version, library);
}

}  // namespace

namespace tcbench {

int main(int argc, char** argv) {
  using namespace tcbench::cli;
  set_program_name(argc > 0 ? argv[0] : nullptr);
  // Before anything allocates much (a bad TCBENCH_MALLOC is an input error: one line, status 2).
  if (const int status = reporting_errors([] {
        (void)apply_allocation_settings();
        return kExitOk;
      });
      status != kExitOk) {
    return status;
  }
  // A worker process of a sweep (sweep/worker.hpp), started by `run` as this same executable: after
  // the program's setup, so that it knows the program's systems and strategies.
  if (argc == 2 && argv[1] == kSweepWorkerFlag) return run_sweep_worker();
  // Named as the running program, like every message (a user's program built on tcbench is not "tcbench").
  CLI::App app{fmt::format("{}: terminal-cost strategies for nonlinear MPC, benchmarked", program_name()),
               program_name()};
  app.require_subcommand(1);
  app.set_version_flag("--version", version_text());
  const std::vector<std::pair<std::string, Runner>> verbs = {
      {"list", add_list_command(app)},       {"simulate", add_simulate_command(app)},
      {"horizon", add_horizon_command(app)}, {"train", add_train_command(app)},
      {"run", add_run_command(app)},         {"merge", add_merge_command(app)},
      {"compare", add_compare_command(app)}, {"slurm", add_slurm_command(app)},
  };

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    fmt::print(stderr, "{}: {}\n", program_name(), parse_error_message(e, argc, argv, verbs));
    return kExitUsage;
  }
  return reporting_errors([&] {
    for (const auto& [name, run] : verbs) {
      if (app.got_subcommand(name)) return run();
    }
    return kExitUsage;
  });
}

int main(int argc, char** argv, const std::function<void()>& setup) {
  cli::set_program_name(argc > 0 ? argv[0] : nullptr);  // a failing setup's line names the program too
  const int status = reporting_errors([&] {
    if (setup) setup();
    return cli::kExitOk;
  });
  return status == cli::kExitOk ? tcbench::main(argc, argv) : status;
}

}  // namespace tcbench
